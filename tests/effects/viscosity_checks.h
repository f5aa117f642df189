#pragma once
// The shear-wave checks of the viscosity models (tests/effects/viscosity_test.cpp, and the 3D ones in
// tests/slow/viscosity_3d_slow_test.cpp): rates per lattice orientation against the operator's lattice sum,
// orientation averages against nu k^2, XSPH against its effective viscosity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "sim/effects/viscosity_standard.h"
#include "sim/effects/viscosity_weiler2018.h"
#include "sim/effects/viscosity_xsph.h"
#include "tests/effects/shear_wave.h"

namespace vslsph::viscosity_checks {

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


}  // namespace vslsph::viscosity_checks
