// Study files (study/study_desc.h): bad input names file and field; axes expand into runs.
#include "study/study_desc.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/json_reader.h"
#include "tests/temp_dir.h"

namespace vslsph::study {
namespace {
namespace fs = std::filesystem;

std::string write_study(const std::string& name, const std::string& text) {
  // One folder per process: CTest runs these tests side by side (and other checkouts' runs share
  // /tmp), and a shared base.json read while another test rewrote it parsed as empty.
  const fs::path dir = vslsph::test::temp_path("study_desc_test");
  fs::create_directories(dir);
  std::ofstream(dir / "base.json") << R"({"name": "base", "dimension": 2, "particle_radius": 0.02,
    "domain": {"min": [0, 0], "max": [1.6, 0.8]}, "fluid": [{"box": {"min": [0, 0], "max": [0.4, 0.4]}}],
    "time": {"end": 0.1}, "solver": {"method": "vslsph", "speed_of_sound": 30, "h_update": "reference"}})";
  std::ofstream(dir / "bad_base.json") << R"({"dimension": 2, "particle_radius": -1, "time": {"end": 1}})";
  const fs::path path = dir / (name + ".json");
  std::ofstream(path) << text;
  return path.string();
}

void expect_input_error(const std::string& text, const std::string& field, const std::string& words) {
  const std::string path = write_study("s", text);
  try {
    expand_runs(load_study(path));
    ADD_FAILURE() << "no error for " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(StudyDesc, UnknownAxisEmptySweepAndBadBaseSceneAreErrorsNamingTheField) {
  expect_input_error(R"({"scene": "base.json", "axes": {"methd": ["wcsph"]}})", "axes.methd", "unknown axis");
  expect_input_error(R"({"scene": "base.json", "axes": {"dt": []}})", "axes.dt", "empty sweep");
  expect_input_error(R"({"scene": "base.json", "axes": {"cfl": 0.4}})", "axes.cfl", "expected an array");
  expect_input_error(R"({"scene": "base.json", "axes": {"cfl": [2]}})", "axes.cfl[0]", "(0, 1]");
  expect_input_error(R"({"scene": "bad_base.json", "axes": {"cfl": [0.4]}})", "scene", "base scene");
  expect_input_error(R"({"scene": "missing.json", "axes": {}})", "scene", "cannot open");
  expect_input_error(R"({"scene": "base.json", "axes": {}, "extra": 1})", "extra", "");
  expect_input_error(R"({"scene": "base.json", "axes": {"method": ["nosuch"]}})", "axes", "unknown solver");
  expect_input_error(R"({"scene": "base.json", "axes": {"method": ["wcsph"], "dt": ["method"]}})", "axes.dt[0]",
                     "at least one method");
}

TEST(StudyDesc, AxesExpandAndAnAxisThatDoesNotApplyIsNotRepeated) {
  const std::string path = write_study("ok", R"({"scene": "base.json", "axes": {
      "method": ["vslsph", "wcsph", "dfsph", {"label": "vsl_eq17", "solver": {"method": "vslsph",
                 "pressure_force": "eq17"}, "dt": 1.5e-3}],
      "dt": ["cfl", 1e-3], "speed_of_sound": [20, 40], "max_error_percent": [0.1, 1]}})");
  const StudyDesc s = load_study(path);
  EXPECT_EQ(s.name, "ok");
  const auto runs = expand_runs(s);
  // EOS methods: 2 dt x 2 c (tolerance does not apply); DFSPH: 2 dt x 2 tolerances (c does not apply).
  ASSERT_EQ(runs.size(), 4u * 4u);
  EXPECT_EQ(runs[0].label, "vslsph_dtcfl_c20");
  EXPECT_EQ(runs[0].scene["solver"]["speed_of_sound"], 20.0);
  EXPECT_EQ(runs[0].scene["solver"]["h_update"], "reference");  // the base block kept for its own method
  EXPECT_FALSE(runs[4].scene["solver"].contains("h_update"));   // WCSPH: EOS keys only
  EXPECT_EQ(runs[4].method, "wcsph");
  EXPECT_EQ(runs[8].label, "dfsph_dtcfl_tol0.1");
  EXPECT_TRUE(std::isnan(runs[8].speed_of_sound));
  const RunSpec& fixed = runs[10];
  EXPECT_EQ(fixed.label, "dfsph_dt0.001_tol0.1");
  EXPECT_EQ(fixed.scene["time"]["dt_max"], 1e-3);
  EXPECT_EQ(fixed.scene["time"]["cfl"], 0.6) << "DFSPH's fixed steps relax the CFL to Dfsph::kMaxCfl";
  EXPECT_EQ(runs[12].scene["solver"]["pressure_force"], "eq17");
}

TEST(StudyDesc, MatchDtGivesTheSpeedOfSoundWhoseCflStepIsTheFixedStep) {
  const std::string path = write_study("m", R"({"scene": "base.json", "axes": {"method": [{"label": "paper",
      "solver": {"method": "vslsph", "speed_of_sound": 30}, "dt": 1.5e-3}], "dt": ["method", "cfl"], "cfl": [0.4],
      "speed_of_sound": ["match_dt"]}})");
  const auto runs = expand_runs(load_study(path));
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].label, "paper_dt0.0015_cfl0.4_cdt");
  EXPECT_NEAR(runs[0].speed_of_sound, 0.4 * 2 * 0.02 / 1.5e-3, 1e-12);  // m/s
  EXPECT_EQ(runs[0].scene["time"]["cfl"], 0.4);
  EXPECT_EQ(runs[1].label, "paper_dtcfl_cfl0.4");  // the CFL step keeps the scene's c
  EXPECT_EQ(runs[1].speed_of_sound, 30);
}

TEST(StudyDesc, TheDefaultSpeedOfSoundIsReported) {
  const std::string path = write_study("d", R"({"scene": "base.json", "axes": {"method": ["wcsph"]},
      "scene_overrides": {"solver": {"speed_of_sound": null}}})");
  const auto runs = expand_runs(load_study(path));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_NEAR(runs[0].speed_of_sound, 10 * std::sqrt(2 * 9.81 * 0.4), 0.05);  // 10 sqrt(2 g H), m/s
}

}  // namespace
}  // namespace vslsph::study

namespace vslsph::study {
namespace {

TEST(StudyDesc, AMethodWithoutItsOwnStepHasOnlyItsCflRun) {
  const std::string path = write_study("own", R"({"scene": "base.json", "axes": {"method": ["wcsph",
      {"label": "dfsph", "solver": {"method": "dfsph"}, "dt": 1.5e-3},
      {"label": "wcsph_soft", "solver": {"method": "wcsph", "speed_of_sound": 30}, "dt": 1e-3}], "dt": ["cfl", "method"]}})");
  const auto runs = expand_runs(load_study(path));
  // wcsph_soft at the CFL step is the same scene as wcsph_dtcfl: not run twice.
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[3].label, "wcsph_soft_dt0.001");
  EXPECT_EQ(runs[0].label, "wcsph_dtcfl");
  EXPECT_EQ(runs[1].label, "dfsph_dtcfl");
  EXPECT_EQ(runs[2].label, "dfsph_dt0.0015");
  EXPECT_EQ(runs[2].scene["time"]["dt_max"], 1.5e-3);
}

}  // namespace
}  // namespace vslsph::study
