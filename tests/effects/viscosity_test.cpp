// Viscosity models on a shear wave v_x = U sin(k y), which decays as
// exp(-nu k^2 t) (tests/effects/shear_wave.h). Standard and Weiler 2018 share
// the Monaghan / Morris Laplacian, whose rate on a cubic lattice at the
// default support h = 2 spacings depends on the wave's orientation to the
// lattice (LatticeAnisotropyShrinksWithTheSupport); on a nearly regular
// lattice each orientation is checked against the same operator's sum over
// the rest lattice, and the orientation average against nu k^2, within 10 %.
// The operator's rate falls as the positions grow disordered: that is
// measured (DISABLED_StandardJitterSweep), not asserted.
// XSPH decays at its effective viscosity nu_eff = epsilon M2 / (2 D dt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "sim/effects/viscosity_standard.h"
#include "sim/effects/viscosity_weiler2018.h"
#include "sim/effects/viscosity_xsph.h"
#include "tests/effects/shear_wave.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

using namespace shear_wave;

/// The Monaghan / Morris operator's decay rate of the wave divided by nu k^2,
/// summed over the unperturbed lattice (rotated by theta) around one particle
/// for support h = `support` spacings.
template <int D>
double lattice_factor(double theta, double support = 2) {
  const Kernel<D> kernel(KernelKind::kCubicSpline);
  const double h = support * kSpacing, eps = 0.01 * kSpacing * kSpacing;
  double sum = 0;
  const int reach = int(support) + 1;
  for (int a = -reach; a <= reach; ++a)
    for (int b = -reach; b <= reach; ++b)
      for (int c = (D == 3 ? -reach : 0); c <= (D == 3 ? reach : 0); ++c) {
        Vec<D> x;
        x[0] = a * kSpacing;
        x[1] = b * kSpacing;
        if constexpr (D == 3) x[2] = c * kSpacing;
        const double r = x.norm();
        if (r <= 0 || r >= h) continue;
        x = rotate<D>(x, theta);
        // (v_i - v_j) x_ij,x gradW_ij,x / (r^2 + eps) for v_x = cos(k y) at y_i = 0.
        sum += std::pow(kSpacing, D) * (1 - std::cos(kK * x[1])) * x[0] * x[0] * kernel.derivative(r, h) / r /
               (r * r + eps);
      }
  return -2 * (D + 2) * sum / kK2;
}

// Positions jittered by up to 5 % of a spacing: at 15 % the orientation average falls to 0.90 nu, at 45 %
// (random within cells) to 0.53 nu in 2D (DISABLED_StandardJitterSweep below; docs/scene-format.md).
constexpr double kJitter = 0.05;

struct Orientations {
  double rate0 = 0, rate45 = 0;  // 1/s
};

/// Rates of `model` along the lattice and at 45 degrees; each against the lattice sum within 10 % (for an
/// implicit model, backward Euler's rate ln(1 + dt lambda) / dt of the lattice sum's lambda).
template <int D, typename Make>
Orientations check_orientations(const char* label, Make make, double nu, double dt, int n, int steps,
                                bool implicit = false) {
  Orientations o;
  for (const double theta : {0.0, kPi / 4}) {
    const Decay d = decay<D>(make(), n, theta, dt, steps, kJitter);
    const double lambda = lattice_factor<D>(theta) * nu * kK2;
    const double expect = implicit ? std::log(1 + dt * lambda) / dt : lambda;
    EXPECT_NEAR(d.rate / expect, 1, 0.1)
        << label << " " << D << "D at " << theta * 180 / kPi << " deg: measured " << d.rate
        << " 1/s, lattice sum " << expect << " 1/s";
    EXPECT_TRUE(d.energy_monotone) << label << " " << D << "D: kinetic energy rose in a step";
    (theta == 0 ? o.rate0 : o.rate45) = d.rate;
    std::printf("%s %dD, lattice at %2.0f deg: decay rate %.4g 1/s = %.3f nu k^2 (lattice sum %.3f)\n", label, D,
                theta * 180 / kPi, d.rate, d.rate / (nu * kK2), lattice_factor<D>(theta));
  }
  const double mean = (1 - kWeight45<D>)*o.rate0 + kWeight45<D> * o.rate45;
  // Against nu k^2, or for an implicit model backward Euler's rate of it, ln(1 + dt nu k^2) / dt.
  const double target = implicit ? std::log(1 + dt * nu * kK2) / dt : nu * kK2;
  EXPECT_NEAR(mean / target, 1, 0.1) << label << " " << D << "D: orientation-averaged rate " << mean
                                     << " 1/s, target " << target << " 1/s, nu k^2 = " << nu * kK2 << " 1/s";
  std::printf("%s %dD: orientation-averaged decay rate %.4g 1/s = %.3f nu k^2 = %.3f of the target\n", label, D,
              mean, mean / (nu * kK2), mean / target);
  return o;
}

// nu = 5e-3 m^2/s, dt = 2 ms: dt nu k^2 = 0.01 (time error under 1 %), below the explicit limit of 2.5 ms.
constexpr double kNu = 5e-3, kDt = 2e-3;
template <int D>
int steps_to_half_efold() {
  return int(0.5 / (kNu * kK2) / kDt);
}

template <int D>
void check_standard(int n) {
  check_orientations<D>("standard", [] { return std::make_unique<ViscosityStandard<D>>(kNu, 0); }, kNu, kDt, n,
                        steps_to_half_efold<D>());
}
TEST(Viscosity, StandardShearWaveDecaysAtNu2D) { check_standard<2>(60); }
TEST(Viscosity, StandardShearWaveDecaysAtNu3D) { check_standard<3>(32); }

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

template <int D>
std::unique_ptr<Effect<D>> weiler(double nu, double tolerance = 1e-4) {
  return std::make_unique<ViscosityWeiler2018<D>>(nu, 0, tolerance, 200);
}

template <int D>
void check_weiler(int n) {
  // Backward Euler decays at ln(1 + dt lambda) / dt: within 0.5 % of lambda at dt lambda = 0.01.
  check_orientations<D>("weiler2018", [] { return weiler<D>(kNu); }, kNu, kDt, n, steps_to_half_efold<D>(),
                        true);
}
TEST(Viscosity, Weiler2018ShearWaveDecaysAtNu2D) { check_weiler<2>(60); }
TEST(Viscosity, Weiler2018ShearWaveDecaysAtNu3D) { check_weiler<3>(32); }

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

template <int D>
void check_xsph(double epsilon, double dt, int n) {
  const double nu_eff = xsph_effective_viscosity<D>(Kernel<D>(KernelKind::kCubicSpline), 2 * kSpacing, epsilon, dt);
  const int steps = int(0.5 / (nu_eff * kK2) / dt);
  ASSERT_GT(steps, 20);
  const Decay d = decay<D>(std::make_unique<ViscosityXsph<D>>(epsilon, 0), n, 0, dt, steps);
  EXPECT_NEAR(d.rate / (nu_eff * kK2), 1, 0.1)
      << D << "D: measured " << d.rate << " 1/s, nu_eff k^2 = " << nu_eff * kK2 << " 1/s (nu_eff " << nu_eff
      << " m^2/s)";
  std::printf("XSPH %dD: epsilon %.3g, dt %.3g s: nu_eff %.4g m^2/s, decay rate %.4g 1/s = %.3f nu_eff k^2\n", D,
              epsilon, dt, nu_eff, d.rate, d.rate / (nu_eff * kK2));
}

TEST(Viscosity, XsphShearWaveDecaysAtItsEffectiveNu2D) { check_xsph<2>(0.05, 2e-3, 60); }
TEST(Viscosity, XsphShearWaveDecaysAtItsEffectiveNu3D) { check_xsph<3>(0.05, 2e-3, 32); }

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
  Vec<D> sum = Vec<D>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    sum += w.fluid.mass[i] * w.fluid.a[i];
    scale += (w.fluid.mass[i] * w.fluid.a[i]).norm();
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(sum.norm(), 1e-9 * scale) << D << "D: net force " << sum.transpose() << " of total |f| " << scale;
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
