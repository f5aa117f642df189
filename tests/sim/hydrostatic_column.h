#pragma once
// The resting column of the wall-pressure tests (issue 17), shared by
// tests/sim/hydrostatic_probes_test.cpp and the slow
// tests/slow/hydrostatic_probes_slow_test.cpp: a 2D column 0.4 m wide and
// 0.3 m deep, r = 1 cm, nu = 1e-3 m^2/s, settled for settle_s and then read by
// probes on the floor and the walls, averaged over every step of the next
// average_s. H = N dx^2 / width, the height the fluid's volume fills (the
// floor carries the column's weight whatever its compression).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/probes/probes.h"
#include "sim/simulation.h"
#include "sim/sph_ops.h"

namespace vslsph {
namespace hydrostatic_column {

struct Reading {
  double floor_error = 0;       // (p - rho0 g H) / (rho0 g H)
  double worst_wall_error = 0;  // largest |p - rho0 g (H - y)| / (rho0 g (H - y)) of the wall sensors
  double worst_wall_y = 0;      // m
  double speed = 0;             // max speed at the end, m/s
  // Row-to-row pattern: the time-mean particle pressure of each particle row
  // (rows 2r apart, strip 0.1 m < x < 0.3 m), and the mean over the interior
  // rows of |p_k - (p_k-1 + p_k+1) / 2|, over rho0 g H.
  double row_alternation = 0;
};

inline Reading read(const std::string& solver_json, double settle_s = 2.0, double average_s = 0.2) {
  const std::string text = R"({"dimension": 2, "particle_radius": 0.01, "gravity": [0, -9.81],
      "domain": {"min": [0, 0], "max": [0.4, 0.5]},
      "fluid": [{"box": {"min": [0, 0], "max": [0.4, 0.3]}}],
      "time": {"end": )" + std::to_string(settle_s + average_s) + R"(, "fps": 10, "dt_max": 0.002}, "solver": )" +
                           solver_json + R"(,
      "effects": {"viscosity": {"nu": 1e-3}}})";
  const Scene scene = parse_scene(text, "column.json");
  Simulation<2> sim(scene);
  World<2>& w = sim.world();
  const double width = 0.4, rg = 1000 * 9.81;
  const double H = double(w.fluid.size()) * scene.spacing() * scene.spacing() / width;
  FrameAccumulator acc;
  sim.advance_to(settle_s, &acc);
  std::vector<PressureProbeDesc> probes;
  // Floor centre; left wall at y = 0.05-0.2 m; right wall at 0.1 m.
  const std::vector<std::vector<Real>> at = {{0.2, 0.0}, {0.0, 0.05}, {0.0, 0.1}, {0.0, 0.15}, {0.0, 0.2}, {0.4, 0.1}};
  for (const auto& x : at) probes.push_back({"p", x, 0, 0});
  std::vector<double> sum(probes.size(), 0);
  const double dx = scene.spacing();
  const int rows = int(std::lround(0.3 / dx));
  std::vector<double> row_p(std::size_t(rows), 0), row_n(std::size_t(rows), 0);
  long samples = 0;
  sim.set_step_observer([&](const World<2>& world, Real) {
    for (std::size_t k = 0; k < probes.size(); ++k) sum[k] += sample_pressure(world, probes[k]).pressure_pa;
    ++samples;
    const FluidParticles<2>& f = world.fluid;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const int k = int(std::floor(f.x[i][1] / dx));
      if (f.x[i][0] < 0.1 || f.x[i][0] > 0.3 || k < 0 || k >= rows) continue;
      row_p[std::size_t(k)] += f.p[i];
      row_n[std::size_t(k)] += 1;
    }
  });
  sim.advance_to(settle_s + average_s, &acc);
  Reading r;
  r.floor_error = (sum[0] / samples - rg * H) / (rg * H);
  for (std::size_t k = 1; k < probes.size(); ++k) {
    const double expected = rg * (H - at[k][1]);
    const double err = std::abs(sum[k] / samples - expected) / expected;
    if (err > r.worst_wall_error) {
      r.worst_wall_error = err;
      r.worst_wall_y = at[k][1];
    }
  }
  r.speed = max_speed(w);
  int interior = 0;
  for (int k = 1; k + 1 < rows - 1; ++k) {  // the top row, short of neighbours, left out
    if (!(row_n[k - 1] > 0 && row_n[k] > 0 && row_n[k + 1] > 0)) continue;
    const double pk = row_p[k] / row_n[k], below = row_p[k - 1] / row_n[k - 1], above = row_p[k + 1] / row_n[k + 1];
    r.row_alternation += std::abs(pk - (below + above) / 2) / (rg * H);
    ++interior;
  }
  if (interior > 0) r.row_alternation /= interior;
  return r;
}

}  // namespace hydrostatic_column
}  // namespace vslsph
