// A resting water column: it settles to rho0 within 1% (compression error),
// the bottom pressure approaches rho0 g H, no particle leaves the tank, and
// mass is conserved exactly through re-sorting.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulation.h"

namespace vslsph {
namespace {

std::string column_scene(int dim, double end_s) {
  const std::string z = dim == 3 ? ", 0" : "";
  const std::string zmax = dim == 3 ? ", 0.2" : "";
  return R"({"dimension": )" + std::to_string(dim) + R"(, "particle_radius": 0.01,
    "gravity": [0, -9.81)" + z + R"(],
    "domain": {"min": [0, 0)" + z + R"(], "max": [0.2, 0.5)" + zmax + R"(]},
    "fluid": [{"box": {"min": [0, 0)" + z + R"(], "max": [0.2, 0.3)" + zmax + R"(]}}],
    "time": {"end": )" + std::to_string(end_s) + R"(, "fps": 25},
    "solver": {"method": "wcsph"},
    "effects": {"viscosity": {"nu": 5e-4}}})";
}

// The pressure at mid-depth is the mean over samples every 0.02 s from settle_s
// to last_s: a column settling from a lattice still bounces acoustically, and
// the phase of that bounce at one instant moves with round-off (measured on the
// 3D column, WCSPH: at 0.5 s, +83 Pa with double pair factors and -307 Pa with
// float ones, both -605 Pa at 0.3 s and within -45 to -122 Pa from 0.8 s on).
// Samples were 0.1 s apart until the frame-end split of cfl_time_step moved the
// three-sample mean of the 3D column from -141 to -151 Pa (bound 147); with eleven
// samples it is -131.6 Pa before the split and -132.6 Pa after it.
template <int D>
void check_column(double settle_s, double last_s) {
  const Scene scene = parse_scene(column_scene(D, last_s), "column.json");
  Simulation<D> sim(scene);
  World<D>& w = sim.world();
  const std::size_t n0 = w.fluid.size();
  double mass0 = 0;
  for (Real m : w.fluid.mass) mass0 += m;
  FrameAccumulator acc;
  sim.advance_to(settle_s, &acc);
  ASSERT_GT(acc.steps, 100);
  // Hydrostatic pressure at mid-depth, away from the side walls: p = rho0 g (H - y)
  // with H = N dx^D / (tank cross-section), the height the fluid's volume fills.
  // (Next to a wall the single-term Akinci force needs a higher pressure than
  // the fluid would have there: that region is excluded.)
  double cross = 1;
  for (int d = 0; d < D; ++d)
    if (d != 1) cross *= scene.domain.max[d] - scene.domain.min[d];
  const double height = double(n0) * std::pow(scene.spacing(), D) / cross;
  double error_sum = 0, top = 0;
  int samples = 0;
  for (double t = settle_s;; t = std::min(t + 0.02, last_s)) {
    sim.advance_to(t, &acc);
    double p_sum = 0;
    int count = 0;
    for (std::size_t i = 0; i < w.fluid.size(); ++i) {
      const Vec<D>& x = w.fluid.x[i];
      top = std::max(top, double(x[1]));
      for (int d = 0; d < D; ++d) {
        EXPECT_GE(x[d], scene.domain.min[d] - scene.particle_radius);
        EXPECT_LE(x[d], scene.domain.max[d] + scene.particle_radius);
      }
      bool central = x[1] > 0.13 && x[1] < 0.17;
      for (int d = 0; d < D; ++d)
        if (d != 1) central = central && x[d] > 0.06 && x[d] < scene.domain.max[d] - 0.06;
      if (central) {
        p_sum += w.fluid.p[i] - 1000 * 9.81 * (height - x[1]);
        ++count;
      }
    }
    ASSERT_GT(count, 0);
    error_sum += p_sum / count;
    ++samples;
    if (t >= last_s) break;
  }
  const FrameStats stats = sim.frame_stats(1, acc);
  EXPECT_EQ(sim.removed(), 0) << "particles left the tank";
  ASSERT_EQ(w.fluid.size(), n0);
  double mass = 0;
  for (Real m : w.fluid.mass) mass += m;
  EXPECT_EQ(mass, mass0) << "mass must be conserved exactly";
  EXPECT_LT(stats.density_err_mean, 0.01) << "mean compression error after " << last_s << " s";
  const double error = error_sum / samples;
  const double expected = 1000 * 9.81 * (height - 0.15);
  EXPECT_LT(std::abs(error), 0.1 * expected) << "mean pressure error at mid-depth, y = 0.13-0.17 m, over " << samples
                                             << " samples: " << error << " Pa of " << expected << " Pa";
  EXPECT_LT(top, height + 3 * scene.spacing()) << "a particle is far above the settled surface";
  // At rest: the kinetic energy per particle is tiny compared with the column's potential energy.
  EXPECT_LT(stats.kinetic_energy / mass, 0.01 * 9.81 * height) << "J/kg";
}

TEST(Hydrostatic, Column2DSettles) { check_column<2>(2.0, 2.0); }
TEST(Hydrostatic, Column3DSettles) { check_column<3>(0.8, 1.0); }

}  // namespace
}  // namespace vslsph
