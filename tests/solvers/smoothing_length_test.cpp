// Variable h as a policy under any solver (sim/smoothing_length/): the scene
// key, its errors, and what it must keep true under each solver: momentum
// conserved with random h, a resting tank at rest, exact checkpoints.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "sim/solvers/dfsph/dfsph.h"
#include "sim/solvers/iisph/iisph.h"
#include "sim/solvers/pcisph/pcisph.h"
#include "sim/solvers/wcsph/wcsph.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

const char* const kVariable = R"("smoothing_length": {"mode": "variable"})";

std::string solver_json(const std::string& method, const std::string& extra = "") {
  return R"({"method": ")" + method + "\"" + (extra.empty() ? "" : ", " + extra) + "}";
}

// The message of the InputError that simulating `solver` in the test tank raises ("" if none).
std::string refusal(const std::string& solver) {
  try {
    Simulation<2> sim(test::tank_scene_2d(solver, 0.2, 0.1, 0.01, 0.1));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SmoothingLength, FixedIsTheDefaultAndBuildsNothing) {
  for (const std::string& solver : {solver_json("dfsph"), solver_json("dfsph", R"("smoothing_length": {"mode": "fixed"})")}) {
    Simulation<2> sim(test::tank_scene_2d(solver, 0.2, 0.1, 0.01, 0.1));
    EXPECT_EQ(sim.solver().variable_h(), nullptr) << solver;
  }
  Simulation<2> variable(test::tank_scene_2d(solver_json("dfsph", kVariable), 0.2, 0.1, 0.01, 0.1));
  EXPECT_NE(variable.solver().variable_h(), nullptr);
  Simulation<2> vslsph(test::tank_scene_2d(solver_json("vslsph"), 0.2, 0.1, 0.01, 0.1));
  EXPECT_NE(vslsph.solver().variable_h(), nullptr) << "VSLSPH's h is always variable";
}

TEST(SmoothingLength, BadInputNamesTheField) {
  EXPECT_NE(refusal(solver_json("dfsph", R"("smoothing_length": {"mode": "adaptive"})"))
                .find("solver.smoothing_length.mode"),
            std::string::npos);
  // A variable-h key under "fixed" would silently do nothing.
  EXPECT_NE(refusal(solver_json("iisph", R"("smoothing_length": {"mode": "fixed", "h_max_factor": 2})"))
                .find("solver.smoothing_length.h_max_factor"),
            std::string::npos);
  EXPECT_NE(refusal(solver_json("pcisph", R"("smoothing_length": {"mode": "variable", "h_min_factor": 1.2})"))
                .find("solver.smoothing_length.h_min_factor"),
            std::string::npos);
  EXPECT_NE(refusal(solver_json("wcsph", R"("smoothing_length": {"mode": "variable", "h_update": "sideways"})"))
                .find("solver.smoothing_length.h_update"),
            std::string::npos);
  EXPECT_NE(refusal(solver_json("vslsph", kVariable)).find("solver.smoothing_length"), std::string::npos)
      << "VSLSPH takes its h keys in the solver object";
  EXPECT_EQ(refusal(solver_json("dfsph", kVariable)), "");
}

// Whole steps of each solver with the policy on, random h that may fall to 0.7 h0,
// no gravity, no walls: the total momentum changes by round-off only.
template <int D, class S>
void check_momentum(const char* method, const std::string& extra = "") {
  SCOPED_TRACE(method);
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.9, 1.2);
  const nlohmann::json params =
      nlohmann::json::parse(R"({"smoothing_length": {"mode": "variable", "h_min_factor": 0.7})" + extra + "}");
  JsonObject reader(params, "solver", "test");
  Scene scene;  // what the solvers' constructors read: the CFL number, rho0 and r as the cloud's
  scene.time.cfl = 0.4;
  scene.rest_density = w.rest_density;
  scene.particle_radius = w.particle_radius;
  S solver(reader, scene);
  ASSERT_NE(solver.variable_h(), nullptr);
  const Vec<D> p0 = test::total_momentum(w);
  // Round-off is relative to the momentum the steps moved: sum m |v| plus every step's sum m |a| dt.
  double scale = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) scale += w.fluid.mass[i] * w.fluid.v[i].norm();
  const std::vector<Real> h_start = w.fluid.h;
  for (int s = 0; s < 20; ++s) {
    const Real dt = solver.step(w, 1e-3).dt_s;
    for (std::size_t i = 0; i < w.fluid.size(); ++i) scale += w.fluid.mass[i] * w.fluid.a[i].norm() * dt;
  }
  long changed = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) changed += w.fluid.h[i] != h_start[i];
  EXPECT_GT(changed, long(w.fluid.size()) / 2) << method << ": the policy did not set h";
  const Vec<D> dp = test::total_momentum(w) - p0;
  EXPECT_LT(dp.norm(), 1e-13 * scale) << D << "D " << method << ": momentum change " << dp.transpose()
                                      << " of sum m|v| + sum m|a| dt " << scale;
}

TEST(SmoothingLength, StepsConserveMomentum2D) {
  // A soft linear EOS with both signs of pressure, as the VSLSPH momentum test's.
  check_momentum<2, Wcsph<2>>("wcsph", R"(, "eos": "linear", "speed_of_sound": 10, "clamp_negative_pressure": false)");
  // Not PCISPH: the 2D cloud is about twice as dense as rest (300 particles where 156 fit), and
  // PCISPH's prototype-based stiffness diverges on it in the first step with fixed h too
  // (204163 m/s); the 3D cloud (1.4 times rest) it holds.
  check_momentum<2, Iisph<2>>("iisph");
  check_momentum<2, Dfsph<2>>("dfsph");
}

TEST(SmoothingLength, StepsConserveMomentum3D) {
  check_momentum<3, Pcisph<3>>("pcisph");
  check_momentum<3, Dfsph<3>>("dfsph");
}

// The resting 2D tank of resting_tank_test.cpp (0.4 x 0.3 m, r = 1 cm, 2 s) under each
// solver with variable h: it comes to rest and the solver's density target still holds on a
// fresh density evaluation. h grows where the seeded surface lacks neighbours, never in the
// bulk; at rest the surface layer has closed up to rho0 and h is back at h0 (as under VSLSPH).
class VariableHTank : public testing::TestWithParam<const char*> {};

struct HSpread {
  long grown = 0, grown_deep = 0;  // particles with h > 1.01 h0, and those in the column's lower half
};

HSpread h_spread(const World<2>& w) {
  HSpread s;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    if (w.fluid.h[i] <= Real(1.01) * w.fluid.h0[i]) continue;
    ++s.grown;
    s.grown_deep += w.fluid.x[i][1] < Real(0.15);
  }
  return s;
}

TEST_P(VariableHTank, ComesToRest) {
  const std::string method = GetParam();
  const Scene scene = test::tank_scene_2d(solver_json(method, kVariable), 0.4, 0.3, 0.01, 2.0);
  Simulation<2> sim(scene);
  FrameAccumulator acc;
  sim.advance_to(0.1, &acc);
  const HSpread early = h_spread(sim.world());
  sim.advance_to(2.0, &acc);
  World<2>& w = sim.world();
  const HSpread late = h_spread(w);
  const Real speed = max_speed(w);
  update_neighbors(w);
  compute_density(w);
  const double error = mean_compression_error(w.fluid.rho, w.rest_density);
  std::cout << "  " << method << " with variable h: max speed " << speed << " m/s, error " << error
            << "; particles with h > 1.01 h0 at 0.1 s " << early.grown << " (" << early.grown_deep
            << " in the lower half), at 2 s " << late.grown << " (" << late.grown_deep << ")\n";
  EXPECT_LT(speed, 0.1) << "the tank did not settle";
  EXPECT_LT(error, method == "wcsph" ? 0.01 : 1e-3);
  EXPECT_GT(early.grown, 10) << "h did not grow at the seeded free surface";
  EXPECT_EQ(early.grown_deep + late.grown_deep, 0) << "h grew inside the resting bulk";
  EXPECT_EQ(late.grown, 0) << "at rest the surface layer is at rho0: h is h0 again";
}

INSTANTIATE_TEST_SUITE_P(EverySolver, VariableHTank, testing::Values("wcsph", "pcisph", "iisph", "dfsph"));

// A checkpoint carries what the policy reads across steps (the predicted density
// and the clamp runs): resumed, a DFSPH run with variable h is the uninterrupted run.
TEST(SmoothingLength, CheckpointResumesExactly) {
  const Scene scene = test::tank_scene_2d(solver_json("dfsph", kVariable), 0.4, 0.3, 0.01, 0.3);
  Simulation<2> whole(scene);
  FrameAccumulator acc;
  whole.advance_to(0.1, &acc);
  std::ostringstream out;
  whole.save_checkpoint(out, 1);
  whole.advance_to(0.2, &acc);
  Simulation<2> resumed(scene);
  std::istringstream in(out.str());
  ASSERT_EQ(resumed.load_checkpoint(in), 1);
  resumed.advance_to(0.2, &acc);
  ASSERT_EQ(resumed.world().fluid.size(), whole.world().fluid.size());
  EXPECT_EQ(resumed.world().fluid.x, whole.world().fluid.x);
  EXPECT_EQ(resumed.world().fluid.v, whole.world().fluid.v);
  EXPECT_EQ(resumed.world().fluid.h, whole.world().fluid.h);
  const HClampStats& a = resumed.solver().variable_h()->clamp_stats();
  const HClampStats& b = whole.solver().variable_h()->clamp_stats();
  EXPECT_EQ(a.particle_steps, b.particle_steps);
  EXPECT_EQ(a.at_lower, b.at_lower);
  EXPECT_EQ(a.at_upper, b.at_upper);
  EXPECT_EQ(a.longest_run, b.longest_run);
}

// A step that hit the iteration cap is taken again from the same state (sim/simulation.cpp): the
// policy's counters go back with it, so each accepted step counts its particles once.
TEST(SmoothingLength, RetriedStepCountsOnce) {
  // At most 2 iterations against a 0.01 % target: the density solve stops at its cap in most steps.
  const Scene scene = test::tank_scene_2d(
      solver_json("dfsph", std::string(kVariable) + R"(, "max_error_percent": 0.01, "max_iterations": 2)"), 0.4, 0.3,
      0.01, 0.1);
  Simulation<2> sim(scene);
  FrameAccumulator acc;
  sim.advance_to(0.1, &acc);
  ASSERT_GT(acc.retries, 0) << "no step was retried: the test would not exercise the retry";
  EXPECT_EQ(sim.solver().variable_h()->clamp_stats().particle_steps,
            long(sim.world().step) * long(sim.world().fluid.size()));
}

}  // namespace
}  // namespace vslsph
