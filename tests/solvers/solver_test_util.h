#pragma once
// Shared helpers of the solver tests: small scenes from text and a world of
// random particles without walls.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "sim/scene.h"
#include "sim/simulation.h"
#include "sim/sph_ops.h"

namespace vslsph::test {

/// A 2D tank: fluid block w x hf in a box w x 1.5 hf, particle radius r (m).
inline Scene tank_scene_2d(const std::string& solver_json, double w, double hf, double r, double end_s,
                           double nu = 1e-3) {
  const std::string text = R"({"name": "tank", "dimension": 2, "particle_radius": )" + std::to_string(r) +
                           R"(, "gravity": [0, -9.81], "domain": {"min": [0, 0], "max": [)" + std::to_string(w) + ", " +
                           std::to_string(1.5 * hf) + R"(]}, "fluid": [{"box": {"min": [0, 0], "max": [)" +
                           std::to_string(w) + ", " + std::to_string(hf) + R"(]}}], "time": {"end": )" +
                           std::to_string(end_s) + R"(, "fps": 10, "cfl": 0.4, "dt_max": 0.002}, "solver": )" +
                           solver_json + R"(, "effects": {"viscosity": {"nu": )" + std::to_string(nu) + "}}}";
  return parse_scene(text, "tank.json");
}

inline Scene scene_file(const std::string& relative) {
  return load_scene(std::string(VSLSPH_SOURCE_DIR) + "/" + relative);
}

/// Expects the mass-weighted accelerations in world.fluid.a to sum to zero
/// (equal and opposite pair forces) to `tolerance` (default 1e-13) of their
/// total magnitude.
template <int D>
void expect_zero_net_force(const World<D>& w, double tolerance = 1e-13) {
  Vec<D> sum = Vec<D>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    sum += w.fluid.mass[i] * w.fluid.a[i];
    scale += (w.fluid.mass[i] * w.fluid.a[i]).norm();
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(sum.norm(), tolerance * scale) << D << "D: net force " << sum.transpose() << " of total |f| " << scale;
}

/// Random particles (fixed seed) in a cube of edge `edge` m, spacing-matched
/// masses, h uniform in [h_lo, h_hi] times the support 4 r; no walls, no gravity.
template <int D>
World<D> random_cloud(std::size_t n, double edge, double r, double h_lo, double h_hi, unsigned seed = 7) {
  World<D> w;
  w.rest_density = 1000;
  w.particle_radius = r;
  w.kernel = Kernel<D>(KernelKind::kCubicSpline);
  w.time.cfl = 0.4;
  w.time.dt_min_s = 1e-7;
  w.time.dt_max_s = 1e-3;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  w.fluid.resize(n);
  const double dx = 2 * r;
  double vol = 1;
  for (int d = 0; d < D; ++d) vol *= dx;
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) {
      w.fluid.x[i][d] = edge * u(rng);
      w.fluid.v[i][d] = u(rng) - 0.5;
    }
    w.fluid.mass[i] = w.rest_density * vol;
    w.fluid.h0[i] = 4 * r;
    w.fluid.h[i] = 4 * r * (h_lo + (h_hi - h_lo) * u(rng));
    w.fluid.rho[i] = w.rest_density;
    w.fluid.id[i] = Index(i);
  }
  w.boundary_grid.build(w.boundary.x, w.boundary.h);
  return w;
}

template <int D>
Vec<D> total_momentum(const World<D>& w) {
  Vec<D> p = Vec<D>::Zero();
  for (std::size_t i = 0; i < w.fluid.size(); ++i) p += w.fluid.mass[i] * w.fluid.v[i];
  return p;
}

}  // namespace vslsph::test
