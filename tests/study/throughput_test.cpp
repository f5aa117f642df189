// vslsph bench (study/throughput.h) on tiny stand-ins for its scenes: the summary's keys follow from its
// runs, the 1 M stand-in is the 131k one at half the radius, and a missing scene fails before any run.
#include "study/throughput.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/json_reader.h"
#include "tests/temp_dir.h"

namespace vslsph::study {
namespace {
namespace fs = std::filesystem;

void write_dam_break(const fs::path& path, double radius_m, const char* method) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << R"({"dimension": 3, "particle_radius": )" << radius_m << R"(,
    "gravity": [0, -9.81, 0], "domain": {"min": [0, 0, 0], "max": [0.6, 0.4, 0.2]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}],
    "time": {"end": 0.1, "fps": 25, "cfl": 0.4, "dt_max": 0.002},
    "solver": {"method": ")" << method << R"(", "speed_of_sound": 20}})";
}

fs::path tiny_scenes(const std::string& name) {
  const fs::path dir = test::temp_path(name);
  fs::remove_all(dir);
  write_dam_break(dir / "dam_break_3d.json", 0.02, "vslsph");
  write_dam_break(dir / "bench" / "dam_break_3d_59k_r025.json", 0.02, "vslsph");
  write_dam_break(dir / "bench" / "dam_break_3d_1m.json", 0.01, "vslsph");
  return dir;
}

const ThroughputRun& run_named(const ThroughputSummary& s, const std::string& name) {
  for (const ThroughputRun& r : s.runs)
    if (r.name == name) return r;
  ADD_FAILURE() << "no run " << name;
  return s.runs.front();
}

TEST(ThroughputBench, SummaryKeysFollowFromTheRunsAndAreWritten) {
  ThroughputOptions o;
  o.scenes_dir = tiny_scenes("throughput_scenes").string();
  o.out_dir = (test::temp_path("throughput_out")).string();
  fs::remove_all(o.out_dir);
  o.window_s = 0.01;
  o.dfsph_window_s = 0.01;
  o.scaling_steps = 3;
  const ThroughputSummary s = run_throughput_bench(o, nullptr);
  ASSERT_EQ(s.runs.size(), 5u);

  const ThroughputRun& vsl = run_named(s, "vslsph_131k");
  const ThroughputRun& wc = run_named(s, "wcsph_131k");
  const ThroughputRun& df = run_named(s, "dfsph_59k");
  const ThroughputRun& small = run_named(s, "vslsph_131k_start");
  const ThroughputRun& big = run_named(s, "vslsph_1m_start");
  EXPECT_EQ(vsl.method, "vslsph");
  EXPECT_EQ(wc.method, "wcsph");
  EXPECT_EQ(df.method, "dfsph");
  // The windows are covered exactly; the scaling runs take their step counts.
  EXPECT_NEAR(vsl.simulated_s, 0.01, 1e-12);
  EXPECT_NEAR(wc.simulated_s, 0.01, 1e-12);
  EXPECT_EQ(small.steps, 3);
  EXPECT_EQ(big.steps, 3);
  EXPECT_EQ(big.fluid_particles, 8 * small.fluid_particles);  // half the radius in 3D
  EXPECT_GT(vsl.neighbors_mean, 10);
  EXPECT_GT(df.iterations_mean, 0);
  EXPECT_EQ(vsl.iterations_mean, 0);

  EXPECT_DOUBLE_EQ(s.vslsph_over_wcsph, vsl.ms_per_step() / wc.ms_per_step());
  EXPECT_DOUBLE_EQ(s.ns_share_vslsph, vsl.ns_s / vsl.wall_s);
  EXPECT_DOUBLE_EQ(s.particle_steps_per_s_vslsph, double(vsl.fluid_particles * vsl.steps) / vsl.wall_s);
  EXPECT_DOUBLE_EQ(s.scaling_1m_over_131k, big.seconds_per_particle_step() / small.seconds_per_particle_step());
  EXPECT_DOUBLE_EQ(s.bytes_per_particle, big.resident_bytes / double(big.fluid_particles));
  EXPECT_DOUBLE_EQ(s.dfsph_ms_per_step_59k, df.ms_per_step());
  EXPECT_GT(s.ns_share_vslsph, 0);
  EXPECT_LT(s.ns_share_vslsph, 1);
  // Particles, lists and boundary take some resident memory (the counter reads /proc).
  EXPECT_GT(big.resident_bytes, 0);

  nlohmann::json j;
  std::ifstream(s.json_path) >> j;
  for (const char* key : {"ns_share_vslsph", "vslsph_over_wcsph", "particle_steps_per_s_vslsph", "bytes_per_particle",
                          "scaling_1m_over_131k", "dfsph_ms_per_step_59k"})
    EXPECT_TRUE(j.contains(key) && j[key].is_number()) << key;
  EXPECT_EQ(j["runs"].size(), 5u);
  EXPECT_EQ(j["targets"]["bytes_per_particle"]["met"].get<bool>(), s.bytes_per_particle <= 400);
  EXPECT_TRUE(fs::exists(s.markdown_path));
}

TEST(ThroughputBench, MissingSceneFailsBeforeAnyRunAndWritesNothing) {
  ThroughputOptions o;
  const fs::path scenes = tiny_scenes("throughput_missing");
  fs::remove(scenes / "bench" / "dam_break_3d_1m.json");
  o.scenes_dir = scenes.string();
  o.out_dir = (test::temp_path("throughput_missing_out")).string();
  fs::remove_all(o.out_dir);
  int runs_started = 0;
  try {
    run_throughput_bench(o, [&](const std::string&) { ++runs_started; });
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dam_break_3d_1m.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(runs_started, 0);
  EXPECT_FALSE(fs::exists(o.out_dir));
}

}  // namespace
}  // namespace vslsph::study
