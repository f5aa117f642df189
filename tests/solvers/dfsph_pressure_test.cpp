// DFSPH keeps no pressure of its own; it stores p_i = rho_i^2 k_i summed over
// its two solves (sim/solvers/dfsph/dfsph.cpp), which is what probes read.
// This pins down that the stored p is the pressure the step applied: the
// symmetric pressure force with Akinci's wall term of that p, at the step's
// starting positions, plus gravity, rebuilds the step's velocity change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "sim/simulation.h"
#include "sim/sph_ops.h"
#include "sim/solvers/wcsph/wcsph.h"

namespace vslsph {
namespace {

// A 2D dam break without effects (so that gravity is the only other force),
// stepped past its impact on the far wall, where both solves work hard.
void check_stored_pressure_rebuilds_the_step(bool warm_start) {
  const std::string text = std::string(R"({"dimension": 2, "particle_radius": 0.01, "gravity": [0, -9.81],
      "domain": {"min": [0, 0], "max": [0.8, 0.6]},
      "fluid": [{"box": {"min": [0, 0], "max": [0.3, 0.4]}}],
      "time": {"end": 1.0, "fps": 25, "dt_max": 0.004},
      "solver": {"method": "dfsph", "warm_start": )") +
                           (warm_start ? "true" : "false") + "}}";
  Simulation<2> sim(parse_scene(text, "dfsph_pressure.json"));
  FrameAccumulator acc;
  sim.advance_to(0.45, &acc);
  World<2>& w = sim.world();
  if (warm_start) {
    // The warm start must carry something into this step, or the case repeats the cold one.
    double carried = 0;
    for (const char* name : {"dfsph.warm_divergence", "dfsph.warm_density"})
      for (Real k : w.fluid.carried_values(w.fluid.carry(name, 0))) carried = std::max(carried, double(std::abs(k)));
    ASSERT_GT(carried, 0) << "no warm start carried into the step";
  }
  const VecArray<2> x_before = w.fluid.x;
  const VecArray<2> v_before = w.fluid.v;
  const StepReport report = sim.solver().step(w, w.time.dt_max_s);
  // The step's acceleration (its velocity change over dt) and pressure.
  VecArray<2> applied(w.fluid.size());
  double largest = 0, largest_pressure_part = 0, largest_p = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    applied[i] = (w.fluid.v[i] - v_before[i]) / report.dt_s;
    largest = std::max(largest, double(applied[i].norm()));
    largest_pressure_part = std::max(largest_pressure_part, double((applied[i] - w.gravity).norm()));
    largest_p = std::max(largest_p, double(w.fluid.p[i]));
  }
  // A step whose pressure does little proves little: at the impact it is several g.
  ASSERT_GT(largest_pressure_part, 10) << "m/s^2";
  // Rebuild it from the stored p at the positions the step started from.
  w.fluid.x = x_before;
  update_neighbors(w);
  compute_density(w);
  compute_nonpressure_acceleration(w);  // gravity alone: the scene has no effects
  add_pressure_acceleration(w);
  double worst = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i)
    worst = std::max(worst, double((w.fluid.a[i] - applied[i]).norm()));
  std::printf("warm start %s: %d iterations, dt %.3g s, largest acceleration %.4g m/s^2, largest p %.4g Pa, "
              "worst difference of the rebuilt one %.3g m/s^2\n",
              warm_start ? "on" : "off", report.iterations, report.dt_s, largest, largest_p, worst);
  EXPECT_LT(worst, 1e-5 * largest) << "the stored pressure is not the one the step applied";
}

TEST(DfsphPressure, StoredPressureRebuildsTheStep) { check_stored_pressure_rebuilds_the_step(false); }
TEST(DfsphPressure, StoredPressureRebuildsTheStepWithWarmStart) { check_stored_pressure_rebuilds_the_step(true); }

}  // namespace
}  // namespace vslsph
