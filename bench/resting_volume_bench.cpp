// Measurement driver for docs/stability.md, "resting-20s": when and where the
// resting tank of tests/slow/resting_tank_test.cpp (0.2 x 0.1 m of water,
// r = 5 mm, nu = 1e-4 m^2/s) changes its volume sum m / rho. Prints the first
// step's sum and density per 1 cm height layer, then every EVERY_S the sum
// against the first step, the highest particle, the centre of mass, the
// fastest particle and each layer's change of sum m / rho (% of the first
// step's sum), particle count and mean density.
// Not a Google Benchmark: a plain main.
//
//   resting_volume_bench [SOLVER_JSON] [END_S] [EVERY_S]
//
// Defaults: {"method": "pcisph"}, 20 s, 0.5 s. The test gives WCSPH and VSLSPH
// "speed_of_sound": 40.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>
#include "sim/simulation.h"
#include "sim/sph_ops.h"
using namespace vslsph;  // a driver, not library code
int main(int argc, char** argv) {
  std::string solver = argc > 1 ? argv[1] : R"({"method": "pcisph"})";
  double t_end = argc > 2 ? atof(argv[2]) : 20;
  double every = argc > 3 ? atof(argv[3]) : 0.5;
  const std::string fluid_box = R"({"min": [0, 0], "max": [0.2, 0.1]})";
  char buf[4096];
  snprintf(buf, sizeof buf, R"({"dimension": 2, "particle_radius": 0.005, "domain": {"min": [0, 0], "max": [0.2, 0.15]},
            "fluid": [{"box": %s}], "time": {"end": %g, "dt_max": 0.005},
            "solver": %s, "effects": {"viscosity": {"nu": 1e-4}}})", fluid_box.c_str(), t_end, solver.c_str());
  Simulation<2> sim(parse_scene(buf, "resting.json"));
  World<2>& w = sim.world();
  const auto& f = w.fluid;
  const double dx = 0.01;
  bool first = true;
  double v0 = 0;
  std::map<int, double> row0;
  auto rows = [&](std::map<int, double>& vol, std::map<int, double>& n, std::map<int, double>& rho) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      int k = int(std::floor(f.x[i][1] / dx));
      vol[k] += f.mass[i] / f.rho[i]; n[k] += 1; rho[k] += f.rho[i];
    }
  };
  FrameAccumulator acc;
  double next = 0;
  sim.set_step_observer([&](const World<2>& world, Real) {
    if (first) {
      first = false;
      for (std::size_t i = 0; i < f.size(); ++i) v0 += f.mass[i] / f.rho[i];
      std::map<int, double> n, rho;
      rows(row0, n, rho);
      printf("first step: N=%zu V0=%.6g m^2 (N dx^2 = %.6g)  rows:\n", f.size(), v0, f.size() * dx * dx);
      for (auto& kv : row0) printf("  row %d n %.0f vol %.5g rho/rho0 %.4f\n", kv.first, n[kv.first], kv.second, rho[kv.first] / n[kv.first] / 1000);
    }
  });
  while (next <= t_end + 1e-9) {
    sim.advance_to(next, &acc);
    if (!first) {
      double v = 0, ymax = 0, ycm = 0, m = 0;
      for (std::size_t i = 0; i < f.size(); ++i) { v += f.mass[i] / f.rho[i]; ymax = std::max(ymax, double(f.x[i][1])); ycm += f.mass[i]*f.x[i][1]; m += f.mass[i]; }
      std::map<int, double> vol, n, rho;
      rows(vol, n, rho);
      printf("t=%5.2f V/V0-1=%+.4f %%  ymax=%.5f ycm=%.6f vmax=%.4f | row vol change (%% of V0):", next, 100 * (v / v0 - 1), ymax, ycm / m, max_speed(w));
      for (auto& kv : vol) printf(" %d:%+.3f(n%.0f,rho%.4f)", kv.first, 100 * (kv.second - row0[kv.first]) / v0, n[kv.first], rho[kv.first] / n[kv.first] / 1000);
      printf("\n");
      fflush(stdout);
    }
    next += every;
  }
}
