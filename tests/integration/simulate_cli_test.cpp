// End to end through the vslsph binary: exit codes, bad input leaving existing
// output intact, and a killed-then-resumed run reaching the same final state.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include "tests/temp_dir.h"

namespace {
namespace fs = std::filesystem;

const std::string kBinary = VSLSPH_BINARY;
const std::string kTiny2D = std::string(VSLSPH_SOURCE_DIR) + "/scenes/tests/dam_break_2d_tiny.json";

int run(const std::string& args) {
  const int status = std::system((kBinary + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path dir = vslsph::test::temp_path("it") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SimulateCli, ExitCodes) {
  EXPECT_EQ(run("--version"), 0);
  EXPECT_EQ(run("--help"), 0);
  EXPECT_EQ(run("simulate"), 2) << "missing scene argument";
  EXPECT_EQ(run("frobnicate"), 2) << "unknown subcommand";
  EXPECT_EQ(run("check " + kTiny2D), 0);
  EXPECT_EQ(run("check /nonexistent.json"), 2);
  EXPECT_EQ(run("simulate " + kTiny2D + " --frames 0-3 --out " + scratch("codes").string()), 2);
  EXPECT_EQ(run("simulate " + kTiny2D + " --frames 3-x --out " + scratch("codes").string()), 2);
}

TEST(SimulateCli, BadSceneLeavesExistingOutputIntact) {
  const fs::path out = scratch("intact");
  ASSERT_EQ(run("simulate " + kTiny2D + " --frames 1-2 --out " + out.string()), 0);
  const std::string stats = slurp(out / "stats.csv");
  const std::string ckpt = slurp(out / "checkpoint" / "state_0002.bin");
  ASSERT_FALSE(stats.empty());
  // The same scene name, broken: an unknown key and a negative radius.
  const fs::path bad = out.parent_path() / "dam_break_2d_tiny_bad.json";
  std::string text = slurp(kTiny2D);
  text.replace(text.find("\"particle_radius\": 0.01"), 23, "\"particle_radius\": -0.01");
  std::ofstream(bad) << text;
  EXPECT_EQ(run("simulate " + bad.string() + " --out " + out.string()), 2);
  EXPECT_EQ(run("simulate " + bad.string() + " --force --out " + out.string()), 2);
  EXPECT_EQ(slurp(out / "stats.csv"), stats);
  EXPECT_EQ(slurp(out / "checkpoint" / "state_0002.bin"), ckpt);
  // A scene edited since the checkpoint is refused without --force.
  std::string edited = slurp(kTiny2D);
  edited.replace(edited.find("\"nu\": 1e-4"), 10, "\"nu\": 2e-4");
  const fs::path changed = out.parent_path() / "changed.json";
  std::ofstream(changed) << edited;
  EXPECT_EQ(run("simulate " + changed.string() + " --frames 1-3 --out " + out.string()), 1);
  EXPECT_EQ(slurp(out / "stats.csv"), stats);
}

TEST(SimulateCli, KilledAndResumedRunMatchesUninterruptedRun) {
  const fs::path a = scratch("straight"), b = scratch("killed");
  ASSERT_EQ(run("simulate " + kTiny2D + " --threads 2 --frames 1-12 --keep-checkpoints 0 --out " + a.string()), 0);

  // Start the same run and kill -9 it once it has finished a few frames.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stderr);
    ::execl(kBinary.c_str(), kBinary.c_str(), "simulate", kTiny2D.c_str(), "--threads", "2", "--frames", "1-12",
            "--keep-checkpoints", "0", "--out", b.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(b / "checkpoint" / "state_0003.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(b / "checkpoint" / "state_0003.bin"));
  EXPECT_FALSE(fs::exists(b / "checkpoint" / "state_0012.bin")) << "the run finished before it was killed";
  // Resume.
  ASSERT_EQ(run("simulate " + kTiny2D + " --threads 2 --frames 1-12 --keep-checkpoints 0 --out " + b.string()), 0);
  EXPECT_EQ(slurp(a / "checkpoint" / "state_0012.bin"), slurp(b / "checkpoint" / "state_0012.bin"))
      << "the resumed run's final state differs from the uninterrupted run's";
  for (int f = 1; f <= 12; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "particles_%04d.vdb", f);
    EXPECT_TRUE(fs::exists(b / "particles" / name)) << name;
  }
  // A third run finds everything complete and changes nothing.
  const std::string before = slurp(b / "stats.csv");
  ASSERT_EQ(run("simulate " + kTiny2D + " --threads 2 --frames 1-12 --out " + b.string()), 0);
  EXPECT_EQ(slurp(b / "stats.csv"), before);
}

}  // namespace
