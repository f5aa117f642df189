// Measurement driver for docs/solvers.md, "Hydrostatic column": separates the
// causes of the wall-pressure error of the resting column of
// tests/sim/hydrostatic_column.h (0.4 m wide, 0.3 m deep, nu = 1e-3 m^2/s).
// After settling it averages, over every step of the averaging window:
//   - probes on the floor (x = 0.02-0.2 m), the walls (y = 0.01-0.25 m) and
//     inside the fluid, against rho0 g (H - y), H = N dx^2 / width;
//   - the mean particle pressure, density and kernel-gradient sum
//     C_yy = -sum_j V_j y_ij dW_ij/dy (fluid and wall; 1 for a consistent
//     gradient) per particle row of the strip 0.1 m < x < 0.3 m;
//   - the floor particles' pair forces on the fluid (Adami et al. 2012, Eq. 27
//     wall pressure recomputed, Tait at the default c), against the weight.
// Not a Google Benchmark: a plain main, printing a table.
//
//   wall_pressure_bench [SOLVER_JSON] [SETTLE_S] [AVERAGE_S] [PARTICLE_RADIUS_M]
//
// Defaults: {"method": "wcsph", "boundary_pressure": "adami"}, 2 s, 0.2 s, 0.01 m.
// Brute-force sums: seconds per simulated second at 300 particles.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>
#include "sim/probes/probes.h"
#include "sim/simulation.h"
#include "sim/sph_ops.h"
#include "sim/solvers/wcsph/wcsph.h"
using namespace vslsph;  // a driver, not library code
int main(int argc, char** argv) {
  std::string solver = argc > 1 ? argv[1] : R"({"method": "wcsph", "boundary_pressure": "adami"})";
  double t_settle = argc > 2 ? atof(argv[2]) : 2.0;
  double t_avg = argc > 3 ? atof(argv[3]) : 0.2;
  double r = argc > 4 ? atof(argv[4]) : 0.01;
  char buf[4096];
  snprintf(buf, sizeof buf, R"({"dimension": 2, "particle_radius": %g, "gravity": [0, -9.81],
      "domain": {"min": [0, 0], "max": [0.4, 0.5]},
      "fluid": [{"box": {"min": [0, 0], "max": [0.4, 0.3]}}],
      "time": {"end": %g, "fps": 10, "dt_max": 0.002}, "solver": %s,
      "effects": {"viscosity": {"nu": 1e-3}}})", r, t_settle + t_avg + 0.1, solver.c_str());
  const Scene scene = parse_scene(buf, "column.json");
  Simulation<2> sim(scene);
  World<2>& w = sim.world();
  const double width = 0.4, g = 9.81, rho0 = 1000;
  const double dx = scene.spacing();
  const double N = double(w.fluid.size());
  const double m = w.fluid.mass[0];
  const double H = N * dx * dx / width;
  const double Hm = N * m / (rho0 * width);
  printf("N=%g dx=%g m=%g rho0dx2=%g H_vol=%g H_mass=%g\n", N, dx, m, rho0 * dx * dx, H, Hm);
  FrameAccumulator acc;
  sim.advance_to(t_settle, &acc);
  std::vector<std::pair<std::string, std::vector<Real>>> at = {
      {"floor x=0.2", {0.2, 0.0}}, {"floor x=0.1", {0.1, 0.0}}, {"floor x=0.02", {0.02, 0.0}},
      {"floor x=0.05", {0.05, 0.0}},
      {"wallL y=0.01", {0.0, 0.01}}, {"wallL y=0.03", {0.0, 0.03}},
      {"wallL y=0.05", {0.0, 0.05}}, {"wallL y=0.10", {0.0, 0.1}}, {"wallL y=0.15", {0.0, 0.15}},
      {"wallL y=0.20", {0.0, 0.2}}, {"wallL y=0.25", {0.0, 0.25}}, {"wallR y=0.10", {0.4, 0.1}},
      {"int x=.2 y=.05", {0.2, 0.05}}, {"int x=.2 y=.10", {0.2, 0.1}}, {"int x=.2 y=.15", {0.2, 0.15}},
      {"int x=.2 y=.20", {0.2, 0.2}}, {"int x=.1 y=.05", {0.1, 0.05}}, {"int x=.04 y=.05", {0.04, 0.05}},
      {"int x=.02 y=.05", {0.02, 0.05}}};
  std::vector<PressureProbeDesc> probes;
  for (auto& a : at) probes.push_back({"p", a.second, 0, 0});
  std::vector<double> sum(probes.size(), 0);
  long samples = 0;
  // rows: particle pressure vs row
  std::map<int, double> row_p, row_y, row_n, row_rho, row_c;
  double floor_force = 0, wallL_force = 0;
  double Bst = rho0 * default_speed_of_sound(scene) * default_speed_of_sound(scene) / 7;
  sim.set_step_observer([&](const World<2>& world, Real) {
    for (std::size_t k = 0; k < probes.size(); ++k) sum[k] += sample_pressure(world, probes[k]).pressure_pa;
    ++samples;
    const auto& f = world.fluid;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f.x[i][0] < 0.1 || f.x[i][0] > 0.3) continue;  // central strip
      int k = int(std::floor(f.x[i][1] / dx));
      row_p[k] += f.p[i]; row_y[k] += f.x[i][1]; row_n[k] += 1; row_rho[k] += f.rho[i];
      double cyy = 0;  // -sum_j V_j y_ij dW/dy (fluid + wall): 1 for a consistent gradient
      for (std::size_t j = 0; j < f.size(); ++j) {
        Vec<2> xij = f.x[i] - f.x[j]; double rr = xij.norm();
        if (rr <= 0 || rr >= f.h[i]) continue;
        cyy += -f.mass[j] / f.rho[j] * (-xij[1]) * world.kernel.derivative(rr, f.h[i]) * xij[1] / rr;
      }
      for (std::size_t q = 0; q < world.boundary.size(); ++q) {
        Vec<2> xib = f.x[i] - world.boundary.x[q]; double rr = xib.norm();
        if (rr <= 0 || rr >= f.h[i]) continue;
        cyy += -world.boundary.volume[q] * (-xib[1]) * world.kernel.derivative(rr, f.h[i]) * xib[1] / rr;
      }
      row_c[k] += cyy;
    }
    // Wall force (adami-style pair term) on fluid from floor and left wall particles.
    const auto& b = world.boundary;
    std::vector<double> pb(b.size(), 0);
    for (std::size_t k = 0; k < b.size(); ++k) {
      double num = 0, den = 0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        Vec<2> xbf = b.x[k] - f.x[i];
        double wk = world.kernel.pair_value(xbf.norm(), f.h[i], b.h[k]);
        num += wk * (f.p[i] + f.rho[i] * world.gravity.dot(xbf)); den += wk;
      }
      pb[k] = den > 0 ? std::max(num / den, 0.0) : 0;
    }
    for (std::size_t k = 0; k < b.size(); ++k) {
      double rb = rho0 * std::pow(pb[k] / Bst + 1, 1.0 / 7);
      for (std::size_t i = 0; i < f.size(); ++i) {
        Vec<2> xib = f.x[i] - b.x[k];
        double rr = xib.norm();
        if (rr >= f.h[i] || rr <= 0) continue;
        double dW = world.kernel.pair_derivative(rr, f.h[i], b.h[k]);
        Vec<2> grad = dW / rr * xib;
        Vec<2> F = -f.mass[i] * rho0 * b.volume[k] * (f.p[i] / (f.rho[i] * f.rho[i]) + pb[k] / (rb * rb)) * grad;
        if (b.x[k][1] < 0) floor_force += F[1];
        if (b.x[k][0] < 0 && b.x[k][1] >= 0) wallL_force += F[0];
      }
    }
  });
  sim.advance_to(t_settle + t_avg, &acc);
  printf("samples %ld  max speed %.4f\n", samples, max_speed(w));
  for (std::size_t k = 0; k < probes.size(); ++k) {
    double y = at[k].second[1];
    double p = sum[k] / samples;
    printf("%-16s p=%8.1f  vs rho0 g(H-y)=%8.1f  err %+6.2f %%   (vs H_mass %+6.2f %%)\n", at[k].first.c_str(), p,
           rho0 * g * (H - y), 100 * (p / (rho0 * g * (H - y)) - 1), 100 * (p / (rho0 * g * (Hm - y)) - 1));
  }
  printf("floor force/width = %.1f Pa vs weight/width %.1f (%+.2f %%)\n", floor_force / samples / width,
         N * m * g / width, 100 * (floor_force / samples / (N * m * g) - 1));
  // Left wall particles at y >= 0 (the corner particle excluded).
  printf("left wall force = %.1f N/m, 0.5 rho0 g H^2 = %.1f (%+.2f %%)\n", wallL_force / samples,
         0.5 * rho0 * g * Hm * Hm, 100 * (wallL_force / samples / (0.5 * rho0 * g * Hm * Hm) - 1));
  // rows: particles above per row for weight-based pressure
  double cum_above = 0;
  std::vector<int> keys;
  for (auto& kv : row_n) keys.push_back(kv.first);
  printf("row  y_mean    rho/rho0   p_mean   rho0 g(H-y)  err%%   weight-above p  err%%\n");
  for (int idx = int(keys.size()) - 1; idx >= 0; --idx) {
    int k = keys[idx];
    double n = row_n[k] / samples;  // particles in strip row
    double y = row_y[k] / row_n[k], p = row_p[k] / row_n[k], rr = row_rho[k] / row_n[k] / rho0;
    double pw = g * m * (cum_above + 0.5 * n) / 0.2;
    cum_above += n;
    printf("%3d %8.4f %10.5f %9.1f %9.1f %+7.2f %9.1f %+7.2f %8.4f\n", k, y, rr, p, rho0 * g * (H - y),
           100 * (p / (rho0 * g * (H - y)) - 1), pw, 100 * (p / pw - 1), row_c[k] / row_n[k]);
  }
}
