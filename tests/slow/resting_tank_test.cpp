// A tank at rest for 20 s of simulated time, every solver (issue 12, label
// slow): the suite's per-step bounds, plus
//   - no drift: the centre of mass moves less than half a particle radius,
//   - no creeping energy: the mean kinetic energy of the last 5 s is at most
//     that of seconds 5-10 (plus 1e-9 of the releasable potential energy),
//   - volume within 1 %: sum m / rho over the fluid, from kSettle on, against
//     its value at kSettle; and that settled value within 1 % of the rest
//     volume sum m / rho0, the volume the fluid's mass fills at rest density.
// Why the reference is the settled state and not the first step: sum m / rho
// at the first step counts the seeded free-surface layer at its summation
// density, about 0.84 rho0 (its kernels reach out of the fluid), which adds
// 1.8 % to the sum. That layer sinks into the one below within the first
// 1.5 s, for every solver, taking the sum to within 0.1 % of the rest volume;
// from 2 s to 20 s it then stays within 0.02 % of its value at 2 s
// (docs/stability.md). That first closing-up is the seeded lattice settling,
// not a leak; the second check still catches a solver that loses or gains
// volume while settling.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/stability/stability_harness.h"

namespace vslsph {
namespace {

TEST(StabilitySlow, RestingTankFor20Seconds) {
  constexpr Real kEnd = 20;
  constexpr Real kSettle = 2;  // s: the free-surface layer has closed up by 1.5 s for every solver
  for (const char* solver : stability::kSolvers) {
    // 0.2 x 0.1 m of water in a 0.2 x 0.15 m walled tank, r = 5 mm.
    Simulation<2> sim(parse_scene(
        R"({"dimension": 2, "particle_radius": 0.005, "domain": {"min": [0, 0], "max": [0.2, 0.15]},
            "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.1]}}], "time": {"end": 20, "dt_max": 0.005},
            "solver": )" + stability::solver_json(solver) + R"(, "effects": {"viscosity": {"nu": 1e-4}}})",
        "resting.json"));
    const FluidParticles<2>& f = sim.world().fluid;
    auto centre = [&] {
      Vec<2> c = Vec<2>::Zero();
      Real m = 0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        c += f.mass[i] * f.x[i];
        m += f.mass[i];
      }
      return Vec<2>(c / m);
    };
    auto volume = [&] {
      Real v = 0;
      for (std::size_t i = 0; i < f.size(); ++i) v += f.mass[i] / f.rho[i];
      return v;
    };
    const Vec<2> c0 = centre();
    Real v_first = -1, v0 = -1, volume_worst = 0, drift = 0, ke_early = 0, ke_late = 0, t_early = 0, t_late = 0,
         pe_release = 0, rest_volume = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      pe_release += f.mass[i] * 9.81 * f.x[i].y();
      rest_volume += f.mass[i] / sim.world().rest_density;
    }
    const stability::Worst worst = stability::run_case<2>(sim, kEnd, stability::Bounds{}, [&](const Simulation<2>& s) {
      const Real t = s.world().time_s, dt = s.world().last_dt_s;
      if (v_first < 0) v_first = volume();  // densities are those of the first step's positions
      if (t >= kSettle) {
        if (v0 < 0) v0 = volume();
        volume_worst = std::max(volume_worst, std::abs(volume() / v0 - 1));
      }
      drift = std::max(drift, (centre() - c0).norm());
      const Real ke = stability::kinetic_energy(s.world().fluid);
      if (t > 5 && t <= 10) ke_early += ke * dt, t_early += dt;
      if (t > kEnd - 5) ke_late += ke * dt, t_late += dt;
      return std::string();
    });
    ke_early /= t_early;
    ke_late /= t_late;
    std::printf("[stability] resting-20s %-7s centre of mass drift %.3g m  volume: first step %+.3f %%, at %g s %+.3f %% "
                "of the rest volume, then max %.4f %% off  mean KE 5-10 s %.3g J/m, 15-20 s %.3g J/m\n",
                solver, double(drift), double(100 * (v_first / rest_volume - 1)), double(kSettle),
                double(100 * (v0 / rest_volume - 1)), double(100 * volume_worst), double(ke_early), double(ke_late));
    stability::report("resting-20s", solver, worst, {});
    EXPECT_LT(drift, 0.5 * 0.005) << solver;
    EXPECT_LT(volume_worst, 0.01) << solver << ": sum m/rho drifts after settling";
    EXPECT_LT(std::abs(v0 / rest_volume - 1), 0.01) << solver << ": settled sum m/rho against sum m/rho0";
    EXPECT_LE(ke_late, ke_early + 1e-9 * pe_release) << solver << ": kinetic energy creeps up";
  }
}

}  // namespace
}  // namespace vslsph
