#pragma once
// Runs the vslsph binary as a child process that a test can signal, kill at a
// random moment, or start under a file-size limit (a stand-in for a full disk
// that needs no root), and checks an output folder after the fact.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "tests/temp_dir.h"

namespace vslsph::test {
namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline fs::path fresh_dir(const std::string& name) {
  const fs::path dir = vslsph::test::temp_path("int") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A started vslsph process; stderr goes to `log`.
struct Child {
  pid_t pid = -1;
  fs::path log;

  /// Exit code, or 128 + signal if a signal ended it.
  int wait() {
    int status = 0;
    ::waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
};

/// Starts `vslsph args...`. With file_size_limit > 0 the child may write no file larger than that many bytes
/// (RLIMIT_FSIZE, SIGXFSZ ignored): each larger write fails as it would on a full disk.
inline Child start(const std::vector<std::string>& args, const fs::path& log, long file_size_limit = 0) {
  Child c;
  c.log = log;
  c.pid = ::fork();
  if (c.pid == 0) {
    if (!std::freopen(log.c_str(), "w", stderr)) ::_exit(126);
    if (!std::freopen("/dev/null", "w", stdout)) ::_exit(126);
    if (file_size_limit > 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{rlim_t(file_size_limit), rlim_t(file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    std::vector<char*> argv;
    static const std::string binary = VSLSPH_BINARY;
    argv.push_back(const_cast<char*>(binary.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return c;
}

/// Runs to the end; returns the exit code.
inline int run(const std::vector<std::string>& args, const fs::path& log, long file_size_limit = 0) {
  return start(args, log, file_size_limit).wait();
}

/// Waits up to timeout for `path` to exist.
inline bool wait_for(const fs::path& path, std::chrono::seconds timeout = std::chrono::seconds(120)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!fs::exists(path)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

/// Files under `dir` whose name holds ".tmp-" (the atomic writers' temporaries).
inline std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path().string());
  return out;
}

/// Every regular file under `dir` that is not a temporary, by path relative to dir.
inline std::vector<fs::path> finished_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string().find(".tmp-") == std::string::npos)
      out.push_back(fs::relative(e.path(), dir));
  std::sort(out.begin(), out.end());
  return out;
}

/// Runs `args` (which write into `out`), SIGKILLs it `kills` times at random moments within
/// [0, full_run_s], each time rerunning the same command, and finally lets it finish. Returns the number of
/// kills that landed before the run had finished.
inline int kill_randomly_then_finish(const std::vector<std::string>& args, const fs::path& out, double full_run_s,
                                     int kills, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> when(0.0, full_run_s);
  int landed = 0;
  for (int k = 0; k < kills; ++k) {
    Child c = start(args, out.parent_path() / ("kill_" + std::to_string(k) + ".log"));
    const auto delay = std::chrono::duration<double>(when(rng));
    const auto deadline = std::chrono::steady_clock::now() + delay;
    int status = 0;
    pid_t done = 0;
    while (std::chrono::steady_clock::now() < deadline && (done = ::waitpid(c.pid, &status, WNOHANG)) == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (done == 0) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      ++landed;
    }
  }
  EXPECT_EQ(run(args, out.parent_path() / "final.log"), 0) << slurp(out.parent_path() / "final.log");
  return landed;
}

// Each finished file of `killed` equals the uninterrupted run's, and no temporary is left.
inline void expect_same_files(const fs::path& straight, const fs::path& killed, const std::string& folder) {
  const std::vector<fs::path> a = finished_files(straight / folder), b = finished_files(killed / folder);
  EXPECT_EQ(a, b) << folder;
  for (const fs::path& f : a) {
    std::string x = slurp(straight / folder / f), y = slurp(killed / folder / f);
    // A .vdb header holds a random UUID (bytes 21-56: after the magic number, the file and library versions
    // and the grid-offsets flag); everything else must match.
    if (f.extension() == ".vdb" && x.size() >= 57 && y.size() >= 57) {
      std::fill(x.begin() + 21, x.begin() + 57, '0');
      std::fill(y.begin() + 21, y.begin() + 57, '0');
    }
    EXPECT_TRUE(x == y) << folder << "/" << f.string();
  }
  EXPECT_TRUE(temporaries(killed).empty()) << temporaries(killed).front();
}

inline double timed_run(const std::vector<std::string>& args, const fs::path& log) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run(args, log), 0) << slurp(log);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// SIGKILLs simulate, surface and render `kills` times each at random moments (each kill followed by a
/// rerun) and checks the outputs against an uninterrupted pipeline's. Also run by the slow set with 20.
inline void survive_random_kills(int kills, unsigned seed) {
  const fs::path root = fresh_dir("kills_" + std::to_string(kills));
  const fs::path scene = root / "kill_tiny_3d.json";
  // 216 particles, 8 frames, rendered at 48x36 with 2 spp.
  std::ofstream(scene) << R"({
    "name": "kill_tiny_3d", "dimension": 3, "particle_radius": 0.01,
    "gravity": [0, -9.81, 0], "domain": {"min": [0, 0, 0], "max": [0.3, 0.2, 0.2]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.12, 0.12, 0.12]}}],
    "time": {"end": 0.32, "fps": 25, "dt_max": 0.002}, "solver": {"method": "vslsph"},
    "render": {"width": 48, "height": 36, "spp": 2}
  })";
  const fs::path straight = root / "straight", killed = root / "killed";
  auto simulate = [&](const fs::path& out) {
    return std::vector<std::string>{"simulate", scene.string(), "--threads", "2", "--keep-checkpoints", "0",
                                    "--out", out.string()};
  };
  auto surface = [&](const fs::path& out) {
    return std::vector<std::string>{"surface", scene.string(), "--threads", "2", "--mesh", "--out", out.string()};
  };
  auto render = [&](const fs::path& out) {
    return std::vector<std::string>{"render", scene.string(), "--threads", "2", "--out", out.string()};
  };
  const double simulate_s = timed_run(simulate(straight), root / "s1.log");
  const double surface_s = timed_run(surface(straight), root / "s2.log");
  const double render_s = timed_run(render(straight), root / "s3.log");

  int landed = kill_randomly_then_finish(simulate(killed), killed, simulate_s, kills, seed);
  std::printf("simulate: %d of %d kills landed before the end (%.2f s run)\n", landed, kills, simulate_s);
  expect_same_files(straight, killed, "particles");
  expect_same_files(straight, killed, "checkpoint");
  landed = kill_randomly_then_finish(surface(killed), killed, surface_s, kills, seed + 1);
  std::printf("surface: %d of %d kills landed before the end (%.2f s run)\n", landed, kills, surface_s);
  expect_same_files(straight, killed, "surface");
  expect_same_files(straight, killed, "mesh");
  landed = kill_randomly_then_finish(render(killed), killed, render_s, kills, seed + 2);
  std::printf("render: %d of %d kills landed before the end (%.2f s run)\n", landed, kills, render_s);
  expect_same_files(straight, killed, "frames");
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}

}  // namespace vslsph::test
