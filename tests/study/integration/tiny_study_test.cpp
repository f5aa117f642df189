// scenes/studies/tiny.json end to end through the CLI: every column and plot, a study killed
// mid-way resumes without redoing finished runs, bad input exits with code 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include "tests/temp_dir.h"

namespace {
namespace fs = std::filesystem;

const std::string kSource = VSLSPH_SOURCE_DIR;
const std::string kBinary = VSLSPH_BINARY;
const std::vector<std::string> kRuns = {"wcsph_dtcfl", "wcsph_dt0.0002", "vslsph_dtcfl", "vslsph_dt0.0002"};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run_cli(const std::string& args, const fs::path& log) {
  const int rc = std::system((kBinary + " " + args + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(TinyStudy, EveryColumnAndPlotAndAKilledStudyResumesWithoutRedoingFinishedRuns) {
  const fs::path out = vslsph::test::temp_path("tiny_study");
  fs::remove_all(out);
  const std::string study = kSource + "/scenes/studies/tiny.json";

  // Start the study and kill it (SIGKILL) as soon as its first run is finished.
  const fs::path first_marker = out / "runs" / kRuns[0] / "study_done.json";
  // (Named before the fork: the parent removes it at exit, the child never exits normally.)
  const std::string killed_log = vslsph::test::temp_path("tiny_study_killed.log").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen(killed_log.c_str(), "w", stderr);
    execl(kBinary.c_str(), kBinary.c_str(), "study", study.c_str(), "--out", out.c_str(), "--threads", "1",
          "--no-plots", "--no-figures", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(first_marker) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(first_marker)) << "the first run never finished";
  ASSERT_FALSE(fs::exists(out / "runs" / kRuns[1] / "study_done.json")) << "killed too late to test resuming";
  const auto first_stats_time = fs::last_write_time(out / "runs" / kRuns[0] / "stats.csv");

  const fs::path log = vslsph::test::temp_path("tiny_study.log");
  ASSERT_EQ(run_cli("study " + study + " --out " + out.string() + " --threads 1", log), 0) << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("run 1/4 " + kRuns[0] + ": finished earlier, not run again"), std::string::npos) << text;
  for (std::size_t k = 1; k < kRuns.size(); ++k)
    EXPECT_NE(text.find("run " + std::to_string(k + 1) + "/4 " + kRuns[k] + ": simulating"), std::string::npos)
        << text;
  EXPECT_EQ(fs::last_write_time(out / "runs" / kRuns[0] / "stats.csv"), first_stats_time);
  EXPECT_NE(text.find("4 runs (3 simulated, 1 finished earlier"), std::string::npos) << text;

  // table1.csv: the issue's columns, one row per run, every value present.
  std::ifstream table(out / "table1.csv");
  std::string line;
  ASSERT_TRUE(std::getline(table, line));
  const auto header = split(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < header.size(); ++k) col[header[k]] = k;
  const std::vector<std::string> required = {
      "method", "dt", "cfl", "particles", "ms_per_step", "wall_s", "wall_s_per_sim_s", "ns_ms_per_step", "ns_share",
      "speedup_vs_wcsph", "density_err_mean", "density_err_max", "neighbors_mean", "neighbors_var",
      "iterations_mean", "front_rms", "front_bias", "energy_drift", "stable"};
  for (const auto& c : required) ASSERT_TRUE(col.count(c)) << "no column " << c << " in " << line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(table, line)) rows.push_back(split(line));
  ASSERT_EQ(rows.size(), kRuns.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][col["run"]], kRuns[k]);
    EXPECT_EQ(rows[k][col["stable"]], "true") << rows[k][col["reason"]];
    for (const auto& c : required) EXPECT_FALSE(rows[k][col[c]].empty()) << kRuns[k] << ": empty " << c;
    EXPECT_EQ(rows[k][col["particles"]], "400");
    EXPECT_GT(std::stoi(rows[k][col["front_points"]]), 3);
    // The surge front of a 400-particle dam break is within half a column width of Martin & Moyce.
    EXPECT_LT(std::stod(rows[k][col["front_rms"]]), 0.5) << kRuns[k];
  }
  // The fixed step is the step taken; the fastest stable WCSPH run is the speedup's reference (1).
  // (each frame ends on its frame time, so a few steps per run are shortened: within 1 %)
  EXPECT_NEAR(std::stod(rows[1][col["dt"]]), 2e-4, 2e-6);
  EXPECT_EQ(rows[0][col["iterations_mean"]], "0");
  const double s0 = std::stod(rows[0][col["speedup_vs_wcsph"]]), s1 = std::stod(rows[1][col["speedup_vs_wcsph"]]);
  EXPECT_NEAR(std::max(s0, s1), 1.0, 1e-9);
  EXPECT_NE(slurp(out / "table1.md").find("| " + kRuns[3] + " |"), std::string::npos);
  EXPECT_GT(slurp(out / "series.csv").size(), 100u);

  for (const std::string png : {"neighbors_variance.png", "pareto.png", "front.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png << "\n" << text;
  for (const auto& r : kRuns) {
    EXPECT_TRUE(fs::exists(out / ("neighbors_" + r + ".png"))) << r << "\n" << text;
    EXPECT_TRUE(fs::exists(out / ("density_" + r + ".png"))) << r;
  }

  // Once finished, a third call runs nothing again.
  ASSERT_EQ(run_cli("study " + study + " --out " + out.string() + " --no-plots --no-figures", log), 0);
  EXPECT_NE(slurp(log).find("4 runs (0 simulated, 4 finished earlier"), std::string::npos) << slurp(log);
}

TEST(TinyStudy, BadInputExitsWithCodeTwoNamingTheField) {
  const fs::path dir = vslsph::test::temp_path("tiny_study_bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.json") << R"({"scene": ")" + kSource + R"(/scenes/tests/dam_break_2d_tiny.json",
    "axes": {"resolution": [0.01]}})";
  const fs::path log = dir / "log.txt";
  EXPECT_EQ(run_cli("study " + (dir / "bad.json").string() + " --out " + (dir / "out").string(), log), 2);
  EXPECT_NE(slurp(log).find("axes.resolution: unknown axis"), std::string::npos) << slurp(log);
}

}  // namespace
