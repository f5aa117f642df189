// Pair forces with variable h are equal and opposite (Li et al. 2023, Eq. 17
// with the averaged kernel): a gravity-free cloud of random particles with
// random h and no walls keeps its total momentum to round-off.
#include <gtest/gtest.h>

#include "sim/effects/viscosity_standard.h"
#include "sim/solvers/vslsph/vslsph.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

template <int D>
void check_pair_forces_cancel() {
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.8, 1.4);
  update_neighbors(w);
  compute_density(w);
  // Unclamped linear pressure, so that both signs occur.
  for (std::size_t i = 0; i < w.fluid.size(); ++i) w.fluid.p[i] = 1e5 * (w.fluid.rho[i] / w.rest_density - 1);
  std::fill(w.fluid.a.begin(), w.fluid.a.end(), Vec<D>::Zero());
  add_eq17_pressure_acceleration(w);
  ViscosityStandard<D>(1e-2, 0).add_acceleration(w);
  test::expect_zero_net_force(w);
}

TEST(SolverMomentum, PairForcesCancel2D) { check_pair_forces_cancel<2>(); }
TEST(SolverMomentum, PairForcesCancel3D) { check_pair_forces_cancel<3>(); }

// Whole VSLSPH steps, h updated every step (reference reading with bounds that
// let h fall and rise), no gravity, no walls: momentum changes by round-off only.
// A stiff linear EOS for the whole-step momentum checks below.
EquationOfState linear_eos(Real rest_density) {
  EquationOfState eos;
  eos.kind = EquationOfState::Kind::kLinear;
  eos.speed_of_sound = 10;
  eos.stiffness = rest_density * 100;
  eos.exponent = 1;
  return eos;
}

template <int D>
void check_steps_conserve_momentum(HUpdateRule rule, bool grad_h_force = false) {
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.9, 1.2);
  EquationOfState eos = linear_eos(w.rest_density);
  eos.clamp_negative = false;
  HBounds bounds;
  bounds.min_factor = 0.7;
  Vslsph<D> solver(eos, rule, bounds, /*predicted_density=*/true, grad_h_force);
  const Vec<D> p0 = test::total_momentum(w);
  double scale = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) scale += w.fluid.mass[i] * w.fluid.v[i].norm();
  double h_spread = 0;
  for (int s = 0; s < 20; ++s) {
    solver.step(w, 1e-3);
    const auto [lo, hi] = std::minmax_element(w.fluid.h.begin(), w.fluid.h.end());
    h_spread = std::max(h_spread, *hi / *lo);
  }
  EXPECT_GT(h_spread, 1.05) << "h did not vary: the test would not exercise variable h";
  const Vec<D> dp = test::total_momentum(w) - p0;
  EXPECT_LT(dp.norm(), 1e-13 * scale) << D << "D " << h_update_rule_name(rule) << (grad_h_force ? " grad-h" : "")
                                      << ": momentum change "
                                      << dp.transpose() << " of sum m|v| " << scale;
}

TEST(SolverMomentum, VslsphStepsConserveMomentum2D) { check_steps_conserve_momentum<2>(HUpdateRule::kReference); }
TEST(SolverMomentum, VslsphStepsConserveMomentum3D) { check_steps_conserve_momentum<3>(HUpdateRule::kReference); }
// The grad-h force (sim/solvers/vslsph/grad_h.h), h free to fall below and rise above h0.
TEST(SolverMomentum, VslsphGradHStepsConserveMomentum2D) {
  check_steps_conserve_momentum<2>(HUpdateRule::kReference, true);
}
TEST(SolverMomentum, VslsphGradHStepsConserveMomentum3D) {
  check_steps_conserve_momentum<3>(HUpdateRule::kReference, true);
}
// "tension_form": "stretched" sets each particle's allowed tension from its own nearest
// neighbour, so neighbours differ in it; the pair force (p_i + p_j) stays equal and opposite.
template <int D>
void check_stretched_tension_conserves_momentum() {
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.9, 1.2);
  EquationOfState eos = linear_eos(w.rest_density);
  eos.tension_limit = 2000;
  eos.tension_form = EquationOfState::TensionForm::kStretched;
  eos.rest_spacing = 2 * w.particle_radius;
  HBounds bounds;
  bounds.min_factor = 0.7;
  Vslsph<D> solver(eos, HUpdateRule::kReference, bounds, /*predicted_density=*/true, /*grad_h_force=*/true);
  const Vec<D> p0 = test::total_momentum(w);
  double scale = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) scale += w.fluid.mass[i] * w.fluid.v[i].norm();
  int none = 0, partial = 0, full = 0;  // under-dense particles by the tension they were allowed
  for (int s = 0; s < 20; ++s) {
    solver.step(w, 1e-3);
    for (std::size_t i = 0; i < w.fluid.size(); ++i) {
      if (w.fluid.rho[i] >= w.rest_density) continue;
      const double p = w.fluid.p[i];
      none += p == 0;
      full += p == -eos.tension_limit;
      partial += p < 0 && p > -eos.tension_limit;
    }
  }
  // All three kinds occur, so that neighbours do differ in their allowed tension.
  EXPECT_GT(none, 0);
  EXPECT_GT(partial, 0);
  EXPECT_GT(full, 0);
  const Vec<D> dp = test::total_momentum(w) - p0;
  EXPECT_LT(dp.norm(), 1e-13 * scale) << D << "D stretched tension: momentum change " << dp.transpose()
                                      << " of sum m|v| " << scale;
}

TEST(SolverMomentum, StretchedTensionConservesMomentum2D) { check_stretched_tension_conserves_momentum<2>(); }
TEST(SolverMomentum, StretchedTensionConservesMomentum3D) { check_stretched_tension_conserves_momentum<3>(); }

TEST(SolverMomentum, VslsphIncrementalConservesMomentum2D) {
  check_steps_conserve_momentum<2>(HUpdateRule::kIncremental);
}

}  // namespace
}  // namespace vslsph
