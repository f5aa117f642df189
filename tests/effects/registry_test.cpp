// Only the effects a scene names exist (issue 13): a scene without effects
// builds none, its steps run no effect pass (no time is accounted to one) and
// stats.csv has no effect column; each named effect gets one column
// effect_<key>_s holding the wall time of its passes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "sim/io/stats_csv.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "sim/simulation.h"
#include "sim/solver.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {

std::string tank_2d(const std::string& effects) {
  return R"({"name": "effects_tank", "dimension": 2, "particle_radius": 0.01, "gravity": [0, -9.81],
    "domain": {"min": [0, 0], "max": [0.3, 0.3]},
    "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.15]}}],
    "time": {"end": 0.04, "fps": 50, "dt_max": 0.001}, "solver": {"method": "wcsph"})" +
         (effects.empty() ? std::string() : ", \"effects\": " + effects) + "}";
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(EffectRegistry, SceneWithoutEffectsBuildsNone) {
  const Scene scene = parse_scene(tank_2d(""), "tank.json");
  EXPECT_TRUE(make_effects<2>(scene).empty());
  Simulation<2> sim(scene);
  EXPECT_TRUE(sim.world().effects.empty());
  FrameAccumulator acc;
  sim.advance_to(0.02, &acc);
  ASSERT_GT(acc.steps, 0);
  EXPECT_TRUE(sim.world().effect_s.empty()) << "an effect pass was timed in a scene without effects";
  EXPECT_TRUE(sim.frame_stats(1, acc).effect_s.empty());
  const std::string header = stats_csv_header(effect_keys(sim.world()));
  EXPECT_EQ(header.find("effect_"), std::string::npos) << header;
  EXPECT_EQ(header, stats_csv_header());
}

TEST(EffectRegistry, NamedEffectGetsItsOwnTimedColumn) {
  const Scene scene = parse_scene(tank_2d(R"({"viscosity": {"nu": 1e-4}})"), "tank.json");
  Simulation<2> sim(scene);
  ASSERT_EQ(sim.world().effects.size(), 1u);
  EXPECT_STREQ(sim.world().effects[0]->key(), "viscosity");
  FrameAccumulator acc;
  sim.advance_to(0.02, &acc);
  const FrameStats stats = sim.frame_stats(1, acc);
  ASSERT_EQ(stats.effect_s.size(), 1u);
  EXPECT_GT(stats.effect_s[0], 0) << "the viscosity pass took no measurable time";
  const std::string header = stats_csv_header(effect_keys(sim.world()));
  EXPECT_EQ(header, stats_csv_header() + ",effect_viscosity_s");
  // The row has as many fields as the header.
  const std::string row = stats_csv_row(stats);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
}

// WCSPH (compute_density) and VSLSPH (compute_gather_density).
TEST(EffectRegistry, StageTimesAddUpToTheSteps) {
  for (const std::string method : {"", "vslsph"}) {
    const Scene scene = parse_scene(tank_2d(R"({"viscosity": {"nu": 1e-4}})"), "tank.json");
    Simulation<2> sim(scene, method);
    FrameAccumulator acc;
    sim.advance_to(0.02, &acc);
    const std::vector<StageTime> stages = step_stages(sim);
    double sum = 0, density = 0, remainder = -1;
    bool has_effect = false;
    for (const StageTime& s : stages) {
      EXPECT_GE(s.seconds, 0) << s.name;
      sum += s.seconds;
      has_effect |= s.name == "effect viscosity";
      if (s.name.rfind("density", 0) == 0) density = s.seconds;
      if (s.name.rfind("solver", 0) == 0) remainder = s.seconds;
    }
    EXPECT_TRUE(has_effect);
    // The density passes are their own stage, timed inside the solver's step: the measured parts of the
    // step (neighbour search, density, effects) fit in it with a remainder (pressure, forces, integration).
    EXPECT_GT(density, 0) << method;
    const World<2>& w = sim.world();
    EXPECT_LT(w.neighbor_search_s + w.density_s + w.effect_s[0], sim.step_times().solver_s) << method;
    EXPECT_GT(remainder, 0) << method;
    EXPECT_NEAR(sum, sim.step_times().total(), 1e-9 + 1e-6 * sum);
    // The steps' wall time is part of the frame's wall time.
    EXPECT_LE(sim.step_times().total(), acc.wall_s * (1 + 1e-9));
    const std::string text = format_stage_shares(stages, acc.steps);
    EXPECT_NE(text.find("effect viscosity"), std::string::npos) << text;
  }
}

// End to end through the simulate stage: the stats.csv header on disk.
TEST(EffectRegistry, StatsCsvColumnsFollowTheScene) {
  namespace fs = std::filesystem;
  const fs::path dir = test::temp_path("effect_registry_test");
  for (const auto& [effects, expect_column] :
       {std::pair<std::string, bool>{"", false}, {R"({"viscosity": {"nu": 1e-4}})", true}}) {
    fs::remove_all(dir);
    SimulateOptions opt;
    opt.out_dir = dir.string();
    opt.last_frame = 1;
    simulate(parse_scene(tank_2d(effects), "tank.json"), opt, nullptr);
    const std::string header = first_line((dir / "stats.csv").string());
    EXPECT_EQ(header.find("effect_viscosity_s") != std::string::npos, expect_column) << header;
    EXPECT_EQ(header.find("effect_") != std::string::npos, expect_column) << header;
  }
  fs::remove_all(dir);
}

// Every effect the registry knows, each alone: built from its scene key, one timed column named after the key,
// and a step that runs; the implicit viscosity and vorticity confinement included.
TEST(EffectRegistry, EachEffectAloneGetsItsColumn) {
  for (const auto& [effects, key] : std::vector<std::pair<std::string, std::string>>{
           {R"({"viscosity": {"model": "weiler2018", "nu": 1e-3, "tolerance": 1e-4, "max_iterations": 50}})",
            "viscosity"},
           {R"({"viscosity": {"model": "xsph"}})", "viscosity"},
           {R"({"vorticity": {"model": "confinement", "epsilon": 0.01}})", "vorticity"},
           {R"({"surface_tension": {"gamma": 0.1}})", "surface_tension"},
           {R"({"surface_tension": {"model": "csf", "sigma": 0.0728}})", "surface_tension"},
           {R"({"drag": {}})", "drag"}}) {
    Simulation<2> sim(parse_scene(tank_2d(effects), "tank.json"));
    ASSERT_EQ(sim.world().effects.size(), 1u) << effects;
    EXPECT_EQ(sim.world().effects[0]->key(), key);
    FrameAccumulator acc;
    sim.advance_to(0.01, &acc);
    EXPECT_EQ(stats_csv_header(effect_keys(sim.world())), stats_csv_header() + ",effect_" + key + "_s");
    ASSERT_EQ(sim.frame_stats(1, acc).effect_s.size(), 1u);
    EXPECT_GT(sim.frame_stats(1, acc).effect_s[0], 0) << effects;
  }
}

// Bad parameters of the new effects name the file, the field and what was expected.
TEST(EffectRegistry, BadParametersNameTheField) {
  for (const auto& [effects, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"viscosity": {"model": "weiler2018", "tolerance": 2}})", "effects.viscosity.tolerance"},
           {R"({"viscosity": {"model": "weiler2018", "max_iterations": 0}})", "effects.viscosity.max_iterations"},
           {R"({"viscosity": {"model": "weiler2018", "epsilon": 0.1}})", "effects.viscosity.epsilon"},
           {R"({"viscosity": {"model": "implicit"}})", "effects.viscosity.model"},
           {R"({"vorticity": {}})", "effects.vorticity.epsilon"},
           {R"({"vorticity": {"epsilon": -1}})", "effects.vorticity.epsilon"},
           {R"({"vorticity": {"model": "micropolar", "epsilon": 1}})", "effects.vorticity.model"},
           {R"({"surface_tension": {"model": "csf"}})", "effects.surface_tension.sigma"},
           {R"({"surface_tension": {"model": "csf", "sigma": 0}})", "effects.surface_tension.sigma"},
           {R"({"surface_tension": {"model": "csf", "sigma": 0.07, "gamma": 0.5}})", "effects.surface_tension.gamma"},
           {R"({"surface_tension": {"model": "brackbill", "sigma": 0.07}})", "effects.surface_tension.model"}}) {
    try {
      Simulation<2> sim(parse_scene(tank_2d(effects), "tank.json"));
      ADD_FAILURE() << effects << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "tank.json");
      EXPECT_EQ(e.field(), field) << e.what();
    }
  }
}

}  // namespace
}  // namespace vslsph
