// Splash (issue 9): the run-up jet of a dam break on the far wall breaks into
// single particles because a particle below rest density has p = max(p, 0) = 0
// and feels no pull from its neighbours, so a thinning sheet spreads
// ballistically until its particles lose every neighbour. A small allowed
// tension ("tension_limit", Pa) holds the sheet together. These tests count
// loose particles (fewer than 3 fluid neighbours within the support h0) after
// the impact on the tiny 2D dam break (400 particles), with and without it.
#include <gtest/gtest.h>

#include <iterator>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>
#include <string>

#include "sim/solvers/wcsph/wcsph.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

struct SplashResult {
  double loose = 0;        // particles with < 3 fluid neighbours within h0, mean over 0.70-0.80 s
  int particles = 0;
  double front_m = 0;      // front at 0.3 s, m: mean x of the 10 foremost particles with >= 3 neighbours
  double energy_j = 0;     // kinetic + potential energy at the end, J/m
  double energy0_j = 0;    // at the start
};

template <int D>
int fluid_neighbours(const World<D>& w, std::size_t i, double radius) {
  int n = 0;
  for (std::size_t j = 0; j < w.fluid.size(); ++j)
    if (j != i && (w.fluid.x[i] - w.fluid.x[j]).norm() < radius) ++n;
  return n;
}

template <int D>
double mechanical_energy(const World<D>& w) {
  double e = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i)
    e += w.fluid.mass[i] * (0.5 * w.fluid.v[i].squaredNorm() - w.gravity.dot(w.fluid.x[i]));
  return e;
}

// The tiny 2D dam break (0.4 m column, 1.6 m tank, r = 1 cm) with `solver_extra`
// added to its WCSPH or VSLSPH block; front at 0.3 s (before the wall), loose
// count over 0.70-0.80 s and energy at 0.8 s (0.35 s after the front reached the far wall).
SplashResult run_dam_break(const std::string& method, const std::string& solver_extra, double stop_offset_s = 0) {
  const std::string text =
      R"({"name": "splash", "dimension": 2, "particle_radius": 0.01, "gravity": [0, -9.81],
          "domain": {"min": [0, 0], "max": [1.6, 0.8]}, "fluid": [{"box": {"min": [0, 0], "max": [0.4, 0.4]}}],
          "time": {"end": 0.8, "fps": 25, "cfl": 0.4, "dt_max": 0.002},
          "solver": {"method": ")" + method + "\"" + solver_extra + R"(},
          "effects": {"viscosity": {"nu": 1e-4}}})";
  const Scene scene = parse_scene(text, "splash.json");
  Simulation<2> sim(scene);
  SplashResult r;
  r.energy0_j = mechanical_energy(sim.world());
  const double h0 = scene.support();
  FrameAccumulator acc;
  // Extra stops every 0.1 s from stop_offset_s move the frame ends, hence the steps, and
  // nothing else: another realisation of the same chaotic splash.
  if (stop_offset_s > 0)
    for (double t = stop_offset_s; t < 0.3; t += 0.1) sim.advance_to(t, &acc);
  sim.advance_to(0.3, &acc);
  std::vector<double> xs;
  for (std::size_t i = 0; i < sim.world().fluid.size(); ++i)
    if (fluid_neighbours(sim.world(), i, h0) >= 3) xs.push_back(sim.world().fluid.x[i][0]);
  // The front: the mean x of the 10 foremost connected particles (one particle alone
  // moves it by a spacing).
  std::sort(xs.begin(), xs.end(), std::greater<double>());
  const std::size_t k = std::min<std::size_t>(10, xs.size());
  for (std::size_t i = 0; i < k; ++i) r.front_m += xs[i] / double(k);
  const World<2>& w = sim.world();
  for (int k = 0; k < 6; ++k) {
    sim.advance_to(0.7 + 0.02 * k, &acc);
    int loose = 0;
    for (std::size_t i = 0; i < w.fluid.size(); ++i) loose += fluid_neighbours(w, i, h0) < 3;
    r.loose += loose / 6.0;
  }
  r.particles = int(w.fluid.size());
  r.energy_j = mechanical_energy(w);
  return r;
}

// The tension limit keeps the jet together: with a limit of 1 kPa (2D: N/m; a quarter of
// rho0 g H here) the splash leaves at most 75 % of the loose particles of the same runs
// without it. A count of loose particles in a chaotic splash is one draw from a wide
// spread: moving only the frame ends (extra stops every 0.1 s from offsets of 0.013 to
// 0.089 s, six of them) gave WCSPH with the limit 10.2-21.2 loose particles (mean over
// 0.70-0.80 s) against 27.7-35.7 without, ratios 0.31-0.74, and 22.8 of 28.3 (0.81)
// without extra stops (2026-12-24). So the test compares ensemble means over four realisations,
// each averaged over six instants: measured WCSPH 16.0 of 29.2 (0.55), stretched 24.5
// (0.84); VSLSPH 11.0 of 30.3 (0.36), stretched 20.6 (0.68); and with the code before the
// frame-end split 0.59, 0.86, 0.35 and 0.69. An absolute bound at one instant (22 loose at 0.8 s,
// set when WCSPH left 17) was crossed by changes that left the physics alone (22, then 27
// after the frame-end split of cfl_time_step): it measured the draw, not the limit.
constexpr double kLooseShare = 0.75;
// "tension_form": "stretched" keeps only the tension of a stretched spacing, and part of
// the effect: fewer loose particles than the unlimited runs (no margin asked: its own
// realisations spread from 0.62 to 0.98 of the unlimited count).
constexpr double kRealisations[] = {0, 0.027, 0.058, 0.089};  // stop offsets, s (0: none)

// Means over the realisations of run_dam_break.
SplashResult run_ensemble(const std::string& method, const std::string& solver_extra) {
  SplashResult mean;
  for (double offset : kRealisations) {
    const SplashResult r = run_dam_break(method, solver_extra, offset);
    const double w = 1.0 / double(std::size(kRealisations));
    mean.loose += w * r.loose;
    mean.front_m += w * r.front_m;
    mean.energy_j += w * r.energy_j;
    mean.energy0_j = r.energy0_j;
    mean.particles = r.particles;
  }
  std::printf("%s%s, mean of %zu realisations: %.2f loose, front %.3f m, energy %.1f J/m\n", method.c_str(),
              solver_extra.c_str(), std::size(kRealisations), mean.loose, mean.front_m, mean.energy_j);
  return mean;
}

class Splash2D : public testing::TestWithParam<const char*> {};
TEST_P(Splash2D, TensionLimitKeepsTheRunUpJetTogether) {
  const SplashResult with = run_ensemble(GetParam(), R"(, "tension_limit": 1000)");
  const SplashResult without = run_ensemble(GetParam(), "");
  EXPECT_LE(with.loose, kLooseShare * without.loose) << with.loose << " loose with the limit, " << without.loose
                                                     << " without";
  // Not bought by damping: the front before the wall within 2 cm (one spacing), and
  // the mechanical energy at 0.8 s within 5 % of the clamped runs'.
  EXPECT_NEAR(with.front_m, without.front_m, 0.02);
  EXPECT_NEAR(with.energy_j, without.energy_j, 0.05 * without.energy_j);
  const SplashResult stretched = run_ensemble(GetParam(), R"(, "tension_limit": 1000, "tension_form": "stretched")");
  EXPECT_LT(stretched.loose, without.loose)
      << stretched.loose << " loose with the stretched limit, " << without.loose << " without";
  EXPECT_NEAR(stretched.front_m, without.front_m, 0.02);
  EXPECT_NEAR(stretched.energy_j, without.energy_j, 0.05 * without.energy_j);
}

INSTANTIATE_TEST_SUITE_P(Solvers, Splash2D, testing::Values("wcsph", "vslsph"));

TEST(TensionLimit, BoundsTheNegativePressure) {
  const Scene scene = parse_scene(
      R"({"dimension": 2, "particle_radius": 0.01, "domain": {"min": [0, 0], "max": [1, 1]},
          "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}], "time": {"end": 0.1}})",
      "eos.json");
  const nlohmann::json block = nlohmann::json::parse(R"({"speed_of_sound": 20, "eos": "linear", "tension_limit": 500})");
  JsonObject params(block, "solver", "eos.json");
  const EquationOfState eos = EquationOfState::read(params, scene, "tait");
  EXPECT_NEAR(eos.pressure(1000 * (1 + 1e-3)), 400.0, 1e-6);  // k (rho/rho0 - 1), k = rho0 c^2
  EXPECT_NEAR(eos.pressure(1000 * (1 - 1e-6)), -0.4, 1e-6);   // a small tension passes
  EXPECT_DOUBLE_EQ(eos.pressure(500), -500.0);                 // a large one is cut at the limit
}

// A 2D column of height `height_m` at rest (domain 5 x 5 columns), and its EOS read from `solver_block`.
EquationOfState eos_of_column(double height_m, const std::string& solver_block, const std::string& gravity = "[0, -9.81]") {
  const std::string h = std::to_string(height_m), wd = std::to_string(5 * height_m);
  const Scene scene = parse_scene(
      R"({"dimension": 2, "particle_radius": )" + std::to_string(height_m / 20) + R"(, "gravity": )" + gravity +
          R"(, "domain": {"min": [0, 0], "max": [)" + wd + ", " + wd + R"(]},
          "fluid": [{"box": {"min": [0, 0], "max": [)" + h + ", " + h + R"(]}}], "time": {"end": 0.1}})",
      "column.json");
  const nlohmann::json block = nlohmann::json::parse(solver_block);
  JsonObject params(block, "solver", "column.json");
  return EquationOfState::read(params, scene, "linear");
}

TEST(TensionLimit, FractionIsOfRhoGHAndScalesWithTheScene) {
  // rho0 U^2 / 2 with U = sqrt(2 g H): rho0 g H = 1000 x 9.81 x 0.2 = 1962 N/m for a 0.2 m column.
  const EquationOfState small = eos_of_column(0.2, R"({"speed_of_sound": 20, "tension_limit": {"fraction": 0.5}})");
  EXPECT_NEAR(small.tension_limit, 0.5 * 1000 * 9.81 * 0.2, 1e-9);
  EXPECT_NEAR(small.pressure(500), -0.5 * 1000 * 9.81 * 0.2, 1e-9);  // the clamp uses it
  // The same scene four times as large: four times the limit, where a Pa value stays put.
  const EquationOfState large = eos_of_column(0.8, R"({"speed_of_sound": 40, "tension_limit": {"fraction": 0.5}})");
  EXPECT_NEAR(large.tension_limit, 4 * small.tension_limit, 1e-9);
  EXPECT_DOUBLE_EQ(eos_of_column(0.8, R"({"speed_of_sound": 40, "tension_limit": 981})").tension_limit, 981.0);
  // Independent of the speed of sound (a numerical parameter), unlike a fraction of the stiffness.
  EXPECT_DOUBLE_EQ(eos_of_column(0.2, R"({"speed_of_sound": 60, "tension_limit": {"fraction": 0.5}})").tension_limit,
                   small.tension_limit);
  EXPECT_DOUBLE_EQ(eos_of_column(0.2, R"({"tension_limit": {"fraction": 0}})").tension_limit, 0.0);
}

// The message names the field and what was expected.
void expect_input_error(const std::string& solver_block, const std::string& field, const std::string& words,
                        const std::string& gravity = "[0, -9.81]") {
  try {
    eos_of_column(0.2, solver_block, gravity);
    ADD_FAILURE() << solver_block << " was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column.json"), std::string::npos) << e.what();
  }
}

TEST(TensionLimit, BadValuesAreErrorsNamingTheField) {
  expect_input_error(R"({"tension_limit": -1})", "solver.tension_limit", ">= 0");
  expect_input_error(R"({"tension_limit": "3000 Pa"})", "solver.tension_limit", "expected a number >= 0 (Pa) or");
  expect_input_error(R"({"tension_limit": [0.5]})", "solver.tension_limit", "got an array");
  expect_input_error(R"({"tension_limit": {}})", "solver.tension_limit.fraction", "missing");
  expect_input_error(R"({"tension_limit": {"fraction": -0.5}})", "solver.tension_limit.fraction", ">= 0");
  expect_input_error(R"({"tension_limit": {"fraction": "half"}})", "solver.tension_limit.fraction", "number");
  expect_input_error(R"({"tension_limit": {"fraction": 0.5, "pa": 3000}})", "solver.tension_limit.pa", "unknown key");
  expect_input_error(R"({"tension_limit": {"fraction": 1e308}})", "solver.tension_limit.fraction", "not a finite");
  // No gravity and nothing moving: no flow speed to take a fraction of.
  expect_input_error(R"({"speed_of_sound": 20, "tension_limit": {"fraction": 0.5}})", "solver.tension_limit.fraction",
                     "give tension_limit in Pa", "[0, 0]");
  expect_input_error(R"({"clamp_negative_pressure": false, "tension_limit": {"fraction": 0.5}})",
                     "solver.tension_limit", "needs \"clamp_negative_pressure\": true");
}

// "tension_form": "stretched" (issue 9, the pouring tank's jet): tension only as far as the
// local spacing (two nearest neighbours) shows the fluid stretched.
TEST(TensionLimit, StretchedFormAllowsTensionOnlyForAStretchedSpacing) {
  const EquationOfState eos =
      eos_of_column(0.2, R"({"speed_of_sound": 20, "tension_limit": 500, "tension_form": "stretched"})");
  ASSERT_EQ(eos.tension_form, EquationOfState::TensionForm::kStretched);
  const double inf = std::numeric_limits<double>::infinity();
  // Half the rest density from a cut-off kernel, the local spacing at the rest spacing or
  // closer: no tension, where the uniform form gives -500 Pa.
  EXPECT_DOUBLE_EQ(eos.pressure(500, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(eos.pressure(500, 0.7), 0.0);
  EXPECT_DOUBLE_EQ(eos.pressure(500), -500.0);
  // Stretched by a quarter: a quarter of the limit (tension_stretch 1: the whole limit at d = 2 s).
  EXPECT_NEAR(eos.pressure(500, 1.25), -125.0, 1e-9);
  // Stretched to twice the spacing or more (no neighbour at all: infinite): the limit.
  EXPECT_DOUBLE_EQ(eos.pressure(500, 2.0), -500.0);
  EXPECT_DOUBLE_EQ(eos.pressure(500, inf), -500.0);
  // Never more tension than the density itself gives, and compression as before.
  EXPECT_NEAR(eos.pressure(1000 * (1 - 1e-6), inf), -0.4, 1e-6);
  EXPECT_NEAR(eos.pressure(1000 * (1 + 1e-3), 1.0), 400.0, 1e-6);
  EXPECT_NEAR(eos.pressure(1000 * (1 + 1e-3), inf), 400.0, 1e-6);
  // tension_stretch sets the ramp's length.
  const EquationOfState short_ramp = eos_of_column(
      0.2, R"({"speed_of_sound": 20, "tension_limit": 500, "tension_form": "stretched", "tension_stretch": 0.1})");
  EXPECT_NEAR(short_ramp.pressure(500, 1.05), -250.0, 1e-9);
  EXPECT_DOUBLE_EQ(short_ramp.pressure(500, 1.1), -500.0);
  // The uniform form ignores the spacing.
  const EquationOfState uniform = eos_of_column(0.2, R"({"speed_of_sound": 20, "tension_limit": 500})");
  EXPECT_DOUBLE_EQ(uniform.pressure(500, 1.0), -500.0);
  expect_input_error(R"({"tension_limit": 500, "tension_form": "surface"})", "solver.tension_form", "stretched");
  expect_input_error(R"({"tension_limit": 500, "tension_stretch": 0.5})", "solver.tension_stretch",
                     "only \"tension_form\": \"stretched\"");
  expect_input_error(R"({"tension_limit": 500, "tension_form": "stretched", "tension_stretch": 0})",
                     "solver.tension_stretch", "> 0");
  expect_input_error(R"({"tension_limit": 500, "tension_form": "stretched", "tension_stretch": -1})",
                     "solver.tension_stretch", ">");
}

struct BarResult {
  double nearest_min = 0;  // m, the closest pair at the end
  double speed_max = 0;    // m/s
};

// A bar 5 particles thick (2D: a strip, 0.1 m x 0.4 m, r = 1 cm) on its lattice at rest
// spacing, no gravity, no walls, for 0.1 s: nothing stretches it, but every particle's kernel
// reaches past its surface, so its summation density is below rest density throughout (as
// the pouring tank's emitted 5 x 5 bar, docs/solvers.md, "tension_form").
BarResult run_bar(const std::string& method, const std::string& solver_extra) {
  const std::string text =
      R"({"name": "bar", "dimension": 2, "particle_radius": 0.01, "gravity": [0, 0],
          "domain": {"min": [-0.5, -0.5], "max": [0.9, 0.6]}, "fluid": [{"box": {"min": [0, 0], "max": [0.4, 0.1]}}],
          "time": {"end": 0.1, "fps": 10, "cfl": 0.4, "dt_max": 0.002},
          "solver": {"method": ")" + method + R"(", "speed_of_sound": 20)" + solver_extra + R"(}})";
  Simulation<2> sim(parse_scene(text, "bar.json"));
  FrameAccumulator acc;
  sim.advance_to(0.1, &acc);
  const World<2>& w = sim.world();
  BarResult r;
  r.nearest_min = 1e9;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    r.speed_max = std::max(r.speed_max, w.fluid.v[i].norm());
    for (std::size_t j = i + 1; j < w.fluid.size(); ++j)
      r.nearest_min = std::min(r.nearest_min, (w.fluid.x[i] - w.fluid.x[j]).norm());
  }
  std::printf("bar %s%s: nearest pair %.4f m, fastest %.3f m/s at 0.1 s\n", method.c_str(), solver_extra.c_str(),
              r.nearest_min, r.speed_max);
  return r;
}

class TensionBar : public testing::TestWithParam<const char*> {};
TEST_P(TensionBar, ABarAtRestSpacingIsNotPulledIn) {
  // 1 kPa (2D: N/m), about a tenth of the bar's cut-off-kernel deficit in the EOS.
  const BarResult stretched = run_bar(GetParam(), R"(, "tension_limit": 1000, "tension_form": "stretched")");
  const BarResult uniform = run_bar(GetParam(), R"(, "tension_limit": 1000)");
  const BarResult clamped = run_bar(GetParam(), "");
  // Stretched form: the bar stays on its lattice (spacing 2 cm) and at rest, as with the clamp.
  EXPECT_GT(stretched.nearest_min, 0.019);
  EXPECT_LT(stretched.speed_max, 0.05);
  EXPECT_NEAR(stretched.nearest_min, clamped.nearest_min, 1e-4);
  // Today's form pulls every particle in at -1 kPa: pairs close up and the bar moves, so the
  // two bounds above can fail.
  EXPECT_LT(uniform.nearest_min, 0.019) << "the uniform limit did not pull the bar in: the test tests nothing";
  EXPECT_GT(uniform.speed_max, 0.05);
}
INSTANTIATE_TEST_SUITE_P(Solvers, TensionBar, testing::Values("wcsph", "vslsph"));

TEST(TensionLimit, NeedsTheClamp) {
  const std::string scene_text = R"({"dimension": 2, "particle_radius": 0.01,
      "domain": {"min": [0, 0], "max": [1, 1]}, "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}],
      "time": {"end": 0.1}, "solver": {"method": "wcsph", "clamp_negative_pressure": false, "tension_limit": 100}})";
  EXPECT_THROW(Simulation<2>(parse_scene(scene_text, "bad.json")), InputError);
}

}  // namespace
}  // namespace vslsph
