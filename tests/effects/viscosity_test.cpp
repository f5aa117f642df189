// Viscosity models on a shear wave v_x = U sin(k y), which decays as
// exp(-nu k^2 t) (tests/effects/shear_wave.h). Standard and Weiler 2018 share
// the Monaghan / Morris Laplacian, whose rate on a cubic lattice at the
// default support h = 2 spacings depends on the wave's orientation to the
// lattice (LatticeAnisotropyShrinksWithTheSupport); on a nearly regular
// lattice each orientation is checked against the same operator's sum over
// the rest lattice, and the orientation average against nu k^2, within 10 %.
// The operator's rate falls as the positions grow disordered: that is
// measured (DISABLED_StandardJitterSweep), not asserted.
// XSPH decays at its effective viscosity nu_eff = epsilon M2 / (2 D dt). The 3D
// versions (32^3 particles, 10-120 s each on the loaded machine) are in tests/slow/viscosity_3d_slow_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "sim/effects/viscosity_standard.h"
#include "sim/effects/viscosity_weiler2018.h"
#include "sim/effects/viscosity_xsph.h"
#include "tests/effects/shear_wave.h"
#include "tests/effects/viscosity_checks.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

using namespace shear_wave;
using namespace viscosity_checks;
TEST(Viscosity, StandardShearWaveDecaysAtNu2D) { check_standard<2>(60); }

// The orientation dependence is the few-neighbour lattice sum: it vanishes as the support grows.
TEST(Viscosity, LatticeAnisotropyShrinksWithTheSupport) {
  for (const double support : {2.0, 3.0, 4.0}) {
    const double a = lattice_factor<2>(0, support), b = lattice_factor<2>(kPi / 4, support);
    const double c = lattice_factor<3>(0, support), d = lattice_factor<3>(kPi / 4, support);
    std::printf("h = %.0f spacings: 2D %.3f (0 deg) %.3f (45 deg), 3D %.3f (0 deg) %.3f (45 deg)\n", support, a, b, c,
                d);
    if (support == 2) {
      EXPECT_LT(a, 0.8);
      EXPECT_GT(b, 1.2);
    }
    if (support == 4) {
      for (double f : {a, b, c, d}) EXPECT_NEAR(f, 1, 0.05);
    }
  }
}

TEST(Viscosity, Weiler2018ShearWaveDecaysAtNu2D) { check_weiler<2>(60); }

// Honey-like nu = 0.1 m^2/s: the explicit limit 0.125 (2r)^2 / nu is 0.125 ms; a step 12 times as long
// (dt nu k^2 = 0.15). The implicit solve stays stable (kinetic energy falls every step) and decays the wave
// within 10 % of backward Euler's rate of nu, ln(1 + dt nu k^2) / dt (itself below nu k^2 by its time error:
// the printed "x nu k^2" figure); the standard model at that step blows up.
TEST(Viscosity, Weiler2018StableAndAccurateTwelveTimesBeyondTheExplicitLimit) {
  const double nu = 0.1, limit = 0.125 * kSpacing * kSpacing / nu, dt = 12 * limit;
  const int steps = int(2.0 / (nu * kK2) / dt);  // to amplitude about e^-2
  ASSERT_GE(steps, 10);
  check_orientations<2>("weiler2018 at 12x the explicit step", [nu] { return weiler<2>(nu); }, nu, dt, 40, steps,
                        true);
  const Decay explicit_run = decay<2>(std::make_unique<ViscosityStandard<2>>(nu, 0), 40, 0, dt, steps, kJitter);
  EXPECT_FALSE(explicit_run.energy_monotone) << "the standard model was stable at 12x its explicit limit";
  std::printf("standard at the same step: amplitude ratio %.3g after %d steps, energy monotone %d\n",
              explicit_run.final_amplitude_ratio, steps, int(explicit_run.energy_monotone));
}

// The warm start (the last step's viscous acceleration, carried with the particles) saves iterations.
TEST(Viscosity, Weiler2018WarmStartSavesIterations) {
  Lattice<2> l = make_lattice<2>(30, 0);
  World<2>& w = l.world;
  auto effect = std::make_unique<ViscosityWeiler2018<2>>(0.1, 0, 1e-4, 200);
  ViscosityWeiler2018<2>* v = effect.get();
  w.effects.push_back(std::move(effect));
  w.last_dt_s = w.time.dt_max_s = 1e-3;
  int first = 0, later = 0;
  for (int s = 0; s < 4; ++s) {
    update_neighbors(w);
    compute_density(w);
    compute_nonpressure_acceleration(w);
    integrate_symplectic_euler(w, 1e-3);
    (s == 0 ? first : later) = v->last_iterations();
    EXPECT_LE(v->last_residual(), 1e-4);
  }
  EXPECT_LT(later, first) << "first solve " << first << " iterations, fourth " << later;
  std::printf("weiler2018 CG iterations: %d cold, %d warm (4th step)\n", first, later);
}

TEST(Viscosity, XsphShearWaveDecaysAtItsEffectiveNu2D) { check_xsph<2>(0.05, 2e-3, 60); }

// The effective viscosity of XSPH doubles when the step halves.
TEST(Viscosity, XsphEffectiveNuScalesAsOneOverDt) {
  const Kernel<2> kernel(KernelKind::kCubicSpline);
  const double a = xsph_effective_viscosity<2>(kernel, 0.02, 0.05, 2e-3);
  const double b = xsph_effective_viscosity<2>(kernel, 0.02, 0.05, 1e-3);
  EXPECT_NEAR(b / a, 2, 1e-12);
  EXPECT_GT(a, 0);
}

}  // namespace
}  // namespace vslsph

namespace vslsph {
namespace {

// Random particles with h in [0.8, 1.4] h0 and unequal masses: the implicit operator is pair-symmetric, so
// its converged solution adds no net force (sum_i m_i a_i = sum_i m_i r_i / dt for CG residual r).
template <int D>
void check_weiler_net_force() {
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.8, 1.4);
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 0.1);
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    if (i % 3 == 0) w.fluid.mass[i] *= 1.5;
    for (int d = 0; d < D; ++d) w.fluid.v[i][d] = g(rng);
  }
  update_neighbors(w);
  compute_density(w);
  std::fill(w.fluid.a.begin(), w.fluid.a.end(), Vec<D>::Zero());
  w.last_dt_s = 1e-3;
  ViscosityWeiler2018<D> v(0.05, 0, 1e-12, 1000);
  v.add_acceleration(w);
  EXPECT_LE(v.last_residual(), 1e-12) << v.last_iterations() << " iterations";
  // An iterative solve: exactly opposite pair terms up to the CG residual, not to round-off.
  test::expect_zero_net_force(w, 1e-9);
}
TEST(Viscosity, Weiler2018AddsNoNetForce2D) { check_weiler_net_force<2>(); }
TEST(Viscosity, Weiler2018AddsNoNetForce3D) { check_weiler_net_force<3>(); }

}  // namespace
}  // namespace vslsph

namespace vslsph {
namespace {

// Not in the fast set (docs/scene-format.md quotes it): the standard model's rate against the lattice
// jitter, per orientation. Run: build/tests/effect_tests --gtest_also_run_disabled_tests
// --gtest_filter='*StandardJitterSweep*'
TEST(Viscosity, DISABLED_StandardJitterSweep) {
  const int steps = steps_to_half_efold<2>();
  for (const double jitter : {0.0, 0.05, 0.15, 0.3, 0.45}) {
    const double r0 = decay<2>(std::make_unique<ViscosityStandard<2>>(kNu, 0), 60, 0, kDt, steps, jitter).rate;
    const double r45 =
        decay<2>(std::make_unique<ViscosityStandard<2>>(kNu, 0), 60, kPi / 4, kDt, steps, jitter).rate;
    const double r3 = decay<3>(std::make_unique<ViscosityStandard<3>>(kNu, 0), 32, 0, kDt, steps, jitter).rate;
    const double r3_45 =
        decay<3>(std::make_unique<ViscosityStandard<3>>(kNu, 0), 32, kPi / 4, kDt, steps, jitter).rate;
    std::printf("jitter %.2f spacings: 2D %.3f (0 deg) %.3f (45 deg) mean %.3f; 3D %.3f %.3f mean %.3f (x nu k^2)\n",
                jitter, r0 / (kNu * kK2), r45 / (kNu * kK2), (r0 + r45) / 2 / (kNu * kK2), r3 / (kNu * kK2),
                r3_45 / (kNu * kK2), (0.6 * r3 + 0.4 * r3_45) / (kNu * kK2));
  }
}

}  // namespace
}  // namespace vslsph

namespace vslsph {
namespace {

/// Initial decay rate of v = e_t sin(k n . x) under the standard operator over the particles at `x`
/// (masses `m`, support 2 spacings of `spacing`), as a multiple of nu k^2: the Rayleigh quotient
/// -sum m (L v) . v / (nu k^2 sum m v . v) over the particles `keep` selects, for wavelength 20 spacings.
template <typename Keep>
double rayleigh_quotient(const VecArray<2>& x, const std::vector<Real>& m, double spacing, double theta, Keep keep) {
  World<2> w;
  w.particle_radius = spacing / 2;
  w.fluid.resize(x.size());
  const double k = 2 * kPi / (20 * spacing), nu = 1e-3;
  const Vec<2> n(-std::sin(theta), std::cos(theta)), t(std::cos(theta), std::sin(theta));
  for (std::size_t i = 0; i < x.size(); ++i) {
    w.fluid.x[i] = x[i];
    w.fluid.mass[i] = m[i];
    w.fluid.h[i] = w.fluid.h0[i] = 2 * spacing;
    w.fluid.rho[i] = w.rest_density;
    w.fluid.v[i] = std::sin(k * n.dot(x[i])) * t;
    w.fluid.id[i] = Index(i);
  }
  w.boundary_grid.build(w.boundary.x, w.boundary.h);
  update_neighbors(w);
  compute_density(w);
  std::fill(w.fluid.a.begin(), w.fluid.a.end(), Vec<2>::Zero());
  ViscosityStandard<2>(nu, 0).add_acceleration(w);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!keep(x[i])) continue;
    num += m[i] * w.fluid.a[i].dot(w.fluid.v[i]);
    den += m[i] * w.fluid.v[i].squaredNorm();
  }
  return -num / (nu * k * k * den);
}

// Not in the fast set: how disordered a flowing SPH fluid is, seen by the standard operator. The Rayleigh
// quotient (the initial decay rate of a shear wave, x nu k^2), averaged over wave directions 0, 45, 90 and
// 135 degrees, on jittered lattices (to compare with the measured decay rates) and on the stirred box of
// tests/effects/vorticity_test.cpp after 0.6 s of WCSPH flow. Run: build/tests/effect_tests
// --gtest_also_run_disabled_tests --gtest_filter='*RayleighQuotientOfAFlowingFluid*'
TEST(Viscosity, DISABLED_RayleighQuotientOfAFlowingFluid) {
  auto mean_over_directions = [](const VecArray<2>& x, const std::vector<Real>& m, double spacing, auto keep) {
    double sum = 0;
    for (int a = 0; a < 4; ++a) sum += rayleigh_quotient(x, m, spacing, a * kPi / 4, keep);
    return sum / 4;
  };
  for (const double jitter : {0.0, 0.05, 0.15, 0.3, 0.45}) {
    const Lattice<2> l = make_lattice<2>(60, 0, jitter);
    const double margin = 4 * kSpacing;
    auto keep = [&](const Vec<2>& p) {
      return p[0] > margin && p[1] > margin && p[0] < l.edge - margin && p[1] < l.edge - margin;
    };
    std::printf("lattice, jitter %.2f spacings: %.3f nu k^2\n", jitter,
                mean_over_directions(l.world.fluid.x, l.world.fluid.mass, kSpacing, keep));
  }
  const std::string scene = R"({"name": "stirred", "dimension": 2, "particle_radius": 0.004, "gravity": [0, 0],
    "domain": {"min": [0, 0], "max": [0.2, 0.2]}, "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}],
    "time": {"end": 1.0, "fps": 10, "cfl": 0.4, "dt_max": 0.002},
    "solver": {"method": "wcsph", "speed_of_sound": 4}, "effects": {"viscosity": {"nu": 1e-3}}})";
  Simulation<2> sim(parse_scene(scene, "stirred.json"));
  World<2>& w = sim.world();
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const Vec<2> x = w.fluid.x[i] / 0.2;
    w.fluid.v[i] = 0.2 * Vec<2>(std::sin(kPi * x[0]) * std::cos(kPi * x[1]), -std::cos(kPi * x[0]) * std::sin(kPi * x[1]));
  }
  FrameAccumulator acc;
  const double margin = 4 * w.spacing();
  auto keep = [&](const Vec<2>& p) { return p[0] > margin && p[1] > margin && p[0] < 0.2 - margin && p[1] < 0.2 - margin; };
  for (const double t : {0.0, 0.3, 0.6, 1.0}) {
    if (t > 0) sim.advance_to(t, &acc);
    std::printf("stirred box (WCSPH) at %.1f s: %.3f nu k^2\n", t,
                mean_over_directions(w.fluid.x, w.fluid.mass, w.spacing(), keep));
  }
}

}  // namespace
}  // namespace vslsph
