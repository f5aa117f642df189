// The first step from rest and large dt_max (issue 12). At v = 0 the plain CFL
// bound sees nothing to limit, so an iterative solver took dt_max (or the force
// criterion's 8 ms) from rest; in a 0.3 m column at rest in a 0.1 m shaft IISPH
// and DFSPH then blew up (measured before the fix in docs/stability.md). The
// step now looks ahead on v + a dt with the last step's total acceleration,
// starts at most at time.dt_first and grows at most kStepGrowth per step.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/json_reader.h"
#include "sim/sph_ops.h"
#include "tests/stability/stability_harness.h"

namespace vslsph {
namespace {

// A column of water at rest filling a 0.1 m wide walled shaft, r = 5 mm.
std::string column_json(const std::string& solver, Real dt_max, Real height, Real end_s) {
  return R"({"dimension": 2, "particle_radius": 0.005, "domain": {"min": [0, 0], "max": [0.1, )" +
         std::to_string(height + 0.1) + R"(]}, "fluid": [{"box": {"min": [0, 0], "max": [0.1, )" +
         std::to_string(height) + R"(]}}], "time": {"end": )" + std::to_string(end_s) +
         R"(, "dt_max": )" + std::to_string(dt_max) + R"(}, "solver": )" + stability::solver_json(solver) +
         R"(, "effects": {"viscosity": {"nu": 1e-4}}})";
}

// The mechanism: from rest the first step is the CFL step of the free-fall
// speed from the column's top, sqrt(2 g H), and every later step is at most
// 1.1 times the one before (none here is cut by a frame end: one frame).
TEST(FirstStep, StartsAtTheFreeFallCflStepAndGrowsAtMostTenPercent) {
  for (const char* solver : {"pcisph", "iisph", "dfsph"}) {
    Simulation<2> sim(parse_scene(column_json(solver, 0.02, 0.3, 0.05), "column.json"));
    const Real expected_first = 0.4 * 0.01 / std::sqrt(2 * 9.81 * 0.3);  // 1.65 ms
    Real last = 0;
    for (int k = 0; k < 20; ++k) {
      const StepReport r = sim.step(1.0);
      if (k == 0)
        EXPECT_LE(r.dt_s, expected_first * (1 + 1e-12))
            << solver << ": the first step from rest took " << r.dt_s << " s with dt_max 0.02 s";
      else
        EXPECT_LE(r.dt_s, kStepGrowth * last * (1 + 1e-12)) << solver << ": step " << k << " grew from " << last;
      last = r.dt_s;
    }
    EXPECT_GT(last, expected_first) << solver << ": the step never grew from the first one";
  }
}

// A first step is refused outside [dt_min, dt_max], naming the field.
TEST(FirstStep, DtFirstOutsideItsRangeIsRefused) {
  try {
    parse_scene(R"({"dimension": 2, "particle_radius": 0.005, "domain": {"min": [0, 0], "max": [0.1, 0.4]},
        "fluid": [{"box": {"min": [0, 0], "max": [0.1, 0.3]}}], "time": {"end": 0.1, "dt_max": 0.002, "dt_first": 0.01}})",
                "first.json");
    FAIL() << "dt_first 0.01 s above dt_max 0.002 s was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "time.dt_first") << e.what();
  }
}

// The physics: the column must stay a resting column under the suite's bounds
// with dt_max = 20 ms (4x the default), for every solver.
TEST(Stability, TallColumnAtRestWithLargeDtMax) {
  for (const char* solver : stability::kSolvers) {
    Simulation<2> sim(parse_scene(column_json(solver, 0.02, 0.3, 0.3), "column.json"));
    Real v_max = 0;
    const stability::Worst worst = stability::run_case<2>(sim, 0.3, stability::Bounds{}, [&](const Simulation<2>& s) {
      for (const Vec<2>& v : s.world().fluid.v) v_max = std::max(v_max, v.norm());
      return std::string();
    });
    std::printf("[stability] column at rest, dt_max 20 ms, %s: fastest particle %.3f m/s\n", solver, double(v_max));
    stability::report("column-rest", solver, worst, stability::known_failures());
  }
}

}  // namespace
}  // namespace vslsph
