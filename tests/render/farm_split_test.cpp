// The render farm's frame splitting (scripts/slurm_array.sh), without Slurm:
// the ranges of all tasks cover every frame exactly once, in order, balanced
// to one frame; a task run by hand (Slurm's variables set, a stand-in binary
// that records its arguments) calls surface and render on its range and
// writes its per-task logs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include "tests/temp_dir.h"

namespace {

namespace fs = std::filesystem;

const std::string kScript = std::string(VSLSPH_SOURCE_DIR) + "/scripts/slurm_array.sh";

std::string run(const std::string& command, int* status) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  *status = ::pclose(pipe);
  return out;
}

TEST(FarmSplit, RangesCoverEveryFrameOnceBalanced) {
  for (int frames : {1, 12, 101}) {
    for (int tasks : {1, 3, 16, 40}) {
      std::vector<int> owner(std::size_t(frames) + 1, -1);
      int next = 1, smallest = 1 << 30, largest = 0;
      for (int k = 0; k < tasks; ++k) {
        int status = 0;
        std::string out = run(kScript + " --split " + std::to_string(k) + " " + std::to_string(tasks) + " " +
                                  std::to_string(frames),
                              &status);
        ASSERT_EQ(status, 0) << out;
        while (!out.empty() && out.back() == '\n') out.pop_back();
        int size = 0;
        if (!out.empty()) {
          int a = 0, b = 0;
          ASSERT_EQ(std::sscanf(out.c_str(), "%d-%d", &a, &b), 2) << out;
          EXPECT_EQ(a, next) << "task " << k << " of " << tasks << ", " << frames << " frames: " << out;
          for (int f = a; f <= b && f <= frames; ++f) {
            EXPECT_EQ(owner[std::size_t(f)], -1) << "frame " << f << " twice";
            owner[std::size_t(f)] = k;
          }
          size = b - a + 1;
          next = b + 1;
        }
        smallest = std::min(smallest, size);
        largest = std::max(largest, size);
      }
      EXPECT_EQ(next, frames + 1) << tasks << " tasks, " << frames << " frames: not every frame assigned";
      EXPECT_LE(largest - smallest, 1) << tasks << " tasks, " << frames << " frames";
    }
  }
  int status = 0;
  run(kScript + " --split 4 4 10", &status);
  EXPECT_NE(status, 0) << "task id beyond the count must be refused";
}

TEST(FarmSplit, ATaskRunsSurfaceAndRenderOnItsRangeWithItsOwnLogs) {
  const fs::path dir = vslsph::test::temp_path("farm");
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A stand-in for vslsph: `check` reports 12 frames, other commands record their arguments.
  const fs::path fake = dir / "fake_vslsph";
  std::ofstream(fake) << "#!/bin/sh\nif [ \"$1\" = check ]; then echo 'time: 0.48 s at 25 fps = 12 frames'; exit 0; fi\n"
                         "echo \"$@\" >> '" << (dir / "calls.txt").string() << "'\necho \"did $1\"\n";
  fs::permissions(fake, fs::perms::owner_all);
  const std::string out_dir = (dir / "out").string();
  int status = 0;
  // Old-style variables (MIN/MAX): ids 10-12, this is id 11, the second of three: frames 5-8.
  const std::string log = run("SLURM_ARRAY_TASK_ID=11 SLURM_ARRAY_TASK_MIN=10 SLURM_ARRAY_TASK_MAX=12 THREADS=2 "
                              "VSLSPH='" + fake.string() + "' " + kScript + " scene.json '" + out_dir + "'",
                              &status);
  ASSERT_EQ(status, 0) << log;
  std::ifstream calls(dir / "calls.txt");
  std::stringstream text;
  text << calls.rdbuf();
  EXPECT_EQ(text.str(), "surface scene.json --out " + out_dir + " --frames 5-8 --mesh --threads 2\n"
                        "render scene.json --out " + out_dir + " --frames 5-8 --threads 2\n");
  EXPECT_TRUE(fs::exists(dir / "out" / "logs" / "surface_task1.log"));
  std::ifstream render_log(dir / "out" / "logs" / "render_task1.log");
  std::string line;
  std::getline(render_log, line);
  EXPECT_EQ(line, "did render");
  // A task with nothing to do (more tasks than frames) exits cleanly without calling vslsph.
  fs::remove(dir / "calls.txt");
  const std::string idle = run("SLURM_ARRAY_TASK_ID=20 SLURM_ARRAY_TASK_COUNT=30 FRAMES=12 VSLSPH='" + fake.string() +
                                   "' " + kScript + " scene.json '" + out_dir + "' render",
                               &status);
  EXPECT_EQ(status, 0) << idle;
  EXPECT_FALSE(fs::exists(dir / "calls.txt")) << idle;
  fs::remove_all(dir);
}

}  // namespace
