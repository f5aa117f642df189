// The run-time guard (sim/guard.h): a crossed bound stops the run with a
// diagnosis, and the frames and checkpoints written before it stay intact.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "sim/guard.h"
#include "sim/io/particle_frame.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {

namespace fs = std::filesystem;

TEST(Guard, DefaultNeighbourBoundIsTenFullNeighbourhoods) {
  // Support 4 r, spacing 2 r: pi 2^2 = 12.6 neighbours in 2D, 4/3 pi 2^3 = 33.5 in 3D.
  EXPECT_EQ(neighbor_bound(GuardDesc{}, 2, 0.04, 0.02), 126);
  EXPECT_EQ(neighbor_bound(GuardDesc{}, 3, 0.04, 0.02), 336);
  GuardDesc given;
  given.max_neighbors = 50;
  EXPECT_EQ(neighbor_bound(given, 3, 0.04, 0.02), 50);
}

TEST(Guard, BoundsAreCheckedOnLoad) {
  const std::string text = R"({"dimension": 2, "particle_radius": 0.01, "domain": {"min": [0, 0], "max": [1, 1]},
      "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}], "time": {"end": 0.1},
      "guard": {"max_density_ratio": 0.9}})";
  try {
    parse_scene(text, "g.json");
    FAIL() << "a density bound below rho0 was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "guard.max_density_ratio") << e.what();
  }
}

// WCSPH with a speed of sound of 1 m/s under a 0.2 m column: hydrostatics
// alone asks for rho / rho0 = (1 + rho g H 7 / (rho c^2))^(1/7) = 1.47, so the
// guard at 1.2 must stop the run; frames at 100 fps come before that.
TEST(Guard, StopsACompressedRunAndKeepsTheEarlierFrames) {
  const fs::path dir = vslsph::test::temp_path("guard");
  fs::remove_all(dir);
  const Scene scene = parse_scene(
      R"({"name": "guard", "dimension": 2, "particle_radius": 0.005, "domain": {"min": [0, 0], "max": [0.4, 0.4]},
      "fluid": [{"box": {"min": [0, 0], "max": [0.1, 0.2]}}], "time": {"end": 1.0, "fps": 100},
      "solver": {"method": "wcsph", "speed_of_sound": 1}, "guard": {"max_density_ratio": 1.2}})",
      "guard.json");
  SimulateOptions options;
  options.out_dir = dir.string();
  std::string what;
  try {
    simulate(scene, options, nullptr);
  } catch (const GuardError& e) {
    what = e.what();
  }
  ASSERT_FALSE(what.empty()) << "the run finished although the column must compress beyond 1.2 rho0";
  EXPECT_NE(what.find("guard.max_density_ratio"), std::string::npos) << what;
  EXPECT_NE(what.find("particle "), std::string::npos) << what;
  EXPECT_NE(what.find("solver wcsph"), std::string::npos) << what;

  // Every frame before the failure is complete and readable; nothing half-written.
  int frames = 0;
  while (fs::exists(frame_path((dir / "particles").string(), "particles", frames + 1, "vdb"))) ++frames;
  ASSERT_GE(frames, 1) << "the guard fired before the first frame: " << what;
  EXPECT_LT(frames, 100) << "the guard fired after the last frame";
  for (int k = 1; k <= frames; ++k) {
    const ParticleFrame frame = read_particle_frame_vdb(frame_path((dir / "particles").string(), "particles", k, "vdb"));
    EXPECT_EQ(frame.position.size(), 10u * 20u) << "frame " << k;
  }
  EXPECT_TRUE(fs::exists(frame_path((dir / "checkpoint").string(), "state", frames, "bin")));
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vslsph
