// Each solver holds a resting 2D tank: after settling, the compression error
// mean_i max(rho_i/rho0 - 1, 0) of a fresh density evaluation is below the
// solver's target (iterative solvers) or below 1 % (WCSPH, VSLSPH).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

struct TankResult {
  double error = 0;      // mean compression error after settling
  double max_speed = 0;  // m/s
  double iterations = 0; // mean per step over the last 0.1 s
};

TankResult run_tank(const std::string& solver_json, double end_s) {
  // 20 x 15 particles of radius 1 cm; c = 10 sqrt(2 g H) = 24 m/s for WCSPH/VSLSPH.
  const Scene scene = test::tank_scene_2d(solver_json, 0.4, 0.3, 0.01, end_s);
  Simulation<2> sim(scene);
  FrameAccumulator settle, last;
  sim.advance_to(end_s - 0.1, &settle);
  sim.advance_to(end_s, &last);
  World<2>& w = sim.world();
  update_neighbors(w);
  compute_density(w);
  TankResult r;
  r.error = mean_compression_error(w.fluid.rho, w.rest_density);
  r.max_speed = max_speed(w);
  r.iterations = double(last.iterations) / double(last.steps);
  std::cout << "  " << solver_json << ": error " << r.error << ", max speed " << r.max_speed << " m/s, "
            << r.iterations << " iterations per step\n";
  return r;
}

TEST(RestingTank, WcsphBelowOnePercent) {
  const TankResult r = run_tank(R"({"method": "wcsph"})", 2.0);
  EXPECT_LT(r.error, 0.01);
  EXPECT_GT(r.error, 0) << "a column under gravity is compressed at the bottom";
  EXPECT_LT(r.max_speed, 0.1) << "the tank did not settle";
}

TEST(RestingTank, VslsphBelowOnePercent) {
  const TankResult r = run_tank(R"({"method": "vslsph"})", 2.0);
  EXPECT_LT(r.error, 0.01);
  EXPECT_LT(r.max_speed, 0.1) << "the tank did not settle";
}

// The iterative solvers' default target, 0.1 %, is on the predicted density;
// the check here is on the density actually reached after the step.
TEST(RestingTank, PcisphBelowTarget) {
  const TankResult r = run_tank(R"({"method": "pcisph"})", 2.0);
  EXPECT_LT(r.error, 1e-3) << "mean iterations " << r.iterations;
  EXPECT_LT(r.max_speed, 0.1);
  EXPECT_GE(r.iterations, 3);
}

TEST(RestingTank, IisphBelowTarget) {
  const TankResult r = run_tank(R"({"method": "iisph"})", 2.0);
  EXPECT_LT(r.error, 1e-3) << "mean iterations " << r.iterations;
  EXPECT_LT(r.max_speed, 0.1);
  EXPECT_GE(r.iterations, 2);
}

TEST(RestingTank, DfsphBelowTarget) {
  const TankResult r = run_tank(R"({"method": "dfsph"})", 2.0);
  EXPECT_LT(r.error, 1e-3) << "mean iterations " << r.iterations;
  EXPECT_LT(r.max_speed, 0.1);
  EXPECT_GE(r.iterations, 3) << "density (>= 2) plus divergence (>= 1) iterations";
}

// With the warm start (Bender & Koschier 2017, Sec. 4.4) the tank must come to rest and stay there:
// a re-applied kappa that overshoots is never pulled back by the clamped solver. The largest speed,
// sampled every 0.5 s from 2 to 4 s, stays below 0.1 m/s with a quarter of the last kappa (the
// default); with SPlisHSPlasH's half it reached 0.31 m/s at 4 s (docs/solvers.md).
double largest_late_speed(const std::string& solver_json, double* iterations) {
  const Scene scene = test::tank_scene_2d(solver_json, 0.4, 0.3, 0.01, 4.0);
  Simulation<2> sim(scene);
  FrameAccumulator settle;
  sim.advance_to(2.0, &settle);
  double largest = 0;
  long steps = 0, its = 0;
  for (double t = 2.0; t < 4.0 - 1e-9;) {
    t += 0.5;
    FrameAccumulator acc;
    sim.advance_to(t, &acc);
    largest = std::max(largest, double(max_speed(sim.world())));
    steps += acc.steps;
    its += acc.iterations;
  }
  *iterations = double(its) / double(steps);
  std::cout << "  " << solver_json << ": largest speed over 2-4 s " << largest << " m/s, " << *iterations
            << " iterations per step\n";
  return largest;
}

TEST(RestingTank, DfsphWarmStartComesToRest) {
  double cold = 0, warm = 0;
  EXPECT_LT(largest_late_speed(R"({"method": "dfsph"})", &cold), 0.1);
  EXPECT_LT(largest_late_speed(R"({"method": "dfsph", "warm_start": true})", &warm), 0.1);
  EXPECT_LT(warm, cold) << "the warm start saves no iterations";
}

// A tighter target is honoured too (SPlisHSPlasH's 0.01 %): the error stays below it.
TEST(RestingTank, TargetIsSceneSettable) {
  const TankResult r = run_tank(R"({"method": "dfsph", "max_error_percent": 0.01})", 2.0);
  EXPECT_LT(r.error, 1e-4);
}

}  // namespace
}  // namespace vslsph
