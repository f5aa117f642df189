// VSLSPH's grad-h pressure force ("pressure_force": "grad_h", sim/solvers/vslsph/grad_h.h):
// pair forces are equal and opposite with random h, and in a closed box without
// viscosity it keeps the total energy (kinetic + potential + internal) where the
// averaged-kernel form gains it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sim/solvers/vslsph/grad_h.h"
#include "sim/solvers/vslsph/vslsph.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

template <int D>
void check_grad_h_pair_forces_cancel() {
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.8, 1.4);
  update_neighbors(w);
  GradHTerms terms;
  terms.dh_drho.resize(w.fluid.size());
  // Slopes of the reference reading, some particles clamped (slope 0).
  for (std::size_t i = 0; i < w.fluid.size(); ++i)
    terms.dh_drho[i] = i % 3 == 0 ? 0 : -w.fluid.h0[i] / (D * w.rest_density);
  compute_gather_density(w, &terms);
  bool omega_varies = false;
  for (Real o : terms.omega) omega_varies = omega_varies || std::abs(o - 1) > 1e-3;
  EXPECT_TRUE(omega_varies) << "Omega is 1 everywhere: the test would not exercise the grad-h terms";
  for (std::size_t i = 0; i < w.fluid.size(); ++i) w.fluid.p[i] = 1e5 * (w.fluid.rho[i] / w.rest_density - 1);
  std::fill(w.fluid.a.begin(), w.fluid.a.end(), Vec<D>::Zero());
  add_grad_h_pressure_acceleration(w, &terms);
  test::expect_zero_net_force(w);
}

TEST(GradH, PairForcesCancel2D) { check_grad_h_pair_forces_cancel<2>(); }
TEST(GradH, PairForcesCancel3D) { check_grad_h_pair_forces_cancel<3>(); }

// The density pass takes eight list entries at a time where a particle has
// them (sim/simd.h) and the rest one at a time; either way the factor that
// entry (i, j) stores for h_j must be, bit for bit, the one entry (j, i) stores
// for its own h: the force's exact f_ij = -f_ji rests on it. In a cloud where
// some particles have fewer than eight neighbours and some many more, pairs
// of every kind of path mix.
template <int D>
void check_reverse_entries_agree() {
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.8, 1.4);
  update_neighbors(w);
  GradHTerms terms;
  terms.dh_drho.assign(w.fluid.size(), 0);
  compute_gather_density(w, &terms);
  const NeighborLists& lists = w.fluid_neighbors;
  std::size_t few = 0, many = 0, pairs = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const Index count = lists.offset[i + 1] - lists.offset[i];
    few += count < 8 ? 1 : 0;
    many += count >= 16 ? 1 : 0;
    for (Index e = lists.offset[i]; e < lists.offset[i + 1]; ++e) {
      const Index j = lists.index[e];
      Index back = lists.offset[j];
      while (back < lists.offset[j + 1] && lists.index[back] != Index(i)) ++back;
      ASSERT_LT(back, lists.offset[j + 1]) << "the lists are not symmetric at (" << i << ", " << j << ")";
      ASSERT_EQ(w.fluid_other_factor[e], w.fluid_own_factor[back]) << "entry (" << i << ", " << j << ")";
      ASSERT_EQ(fluid_grad_factors(w)[e], fluid_grad_factors(w)[back]) << "entry (" << i << ", " << j << ")";
      ++pairs;
    }
  }
  EXPECT_GT(few, 0u) << "no particle with fewer than 8 neighbours: the one-at-a-time path is not mixed in";
  EXPECT_GT(many, 0u) << "no particle with 16 or more neighbours: the eight-at-a-time path is not exercised";
  EXPECT_GT(pairs, 1000u);
}

TEST(GradH, ReverseEntriesAgreeBitForBit2D) { check_reverse_entries_agree<2>(); }
TEST(GradH, ReverseEntriesAgreeBitForBit3D) { check_reverse_entries_agree<3>(); }

// The gathered density with h_i == h_j everywhere is the averaged one of compute_density.
TEST(GradH, GatherDensityEqualsAveragedAtUniformH) {
  World<2> w = test::random_cloud<2>(300, 0.25, 0.01, 1.0, 1.0);
  update_neighbors(w);
  compute_density(w);
  const std::vector<Real> averaged = w.fluid.rho;
  const std::vector<PairFactor> factor = w.fluid_grad_factor;
  GradHTerms terms;
  terms.dh_drho.assign(w.fluid.size(), 0);
  compute_gather_density(w, &terms);
  for (std::size_t i = 0; i < w.fluid.size(); ++i) ASSERT_DOUBLE_EQ(w.fluid.rho[i], averaged[i]) << i;
  // Derived from the own-h and other-h factors now (fluid_grad_factors): the same values at uniform h.
  ASSERT_TRUE(w.fluid_factors_derived);
  for (std::size_t e = 0; e < factor.size(); ++e) ASSERT_DOUBLE_EQ(fluid_grad_factors(w)[e], factor[e]) << e;
  for (Real o : terms.omega) ASSERT_EQ(o, 1);
}

// The grad-h pass stores the own-h and other-h factors only; the averaged one
// that the effects read (Eq. 17) is their mean, not a third array (issue 14),
// and it is the kernel's pair derivative to float precision. A later averaged
// pass (compute_density) stores it again and is what fluid_grad_factors reads.
TEST(GradH, AveragedFactorIsDerivedNotStored) {
  World<3> w = test::random_cloud<3>(600, 0.15, 0.01, 0.8, 1.4);
  update_neighbors(w);
  GradHTerms terms;
  terms.dh_drho.assign(w.fluid.size(), 0);
  compute_gather_density(w, &terms);
  EXPECT_TRUE(w.fluid_grad_factor.empty()) << "the averaged factors are stored beside the own-h and other-h ones";
  const NeighborLists& lists = w.fluid_neighbors;
  std::size_t differing_h = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i)
    for (Index e = lists.offset[i]; e < lists.offset[i + 1]; ++e) {
      const Index j = lists.index[e];
      const Real r = (w.fluid.x[i] - w.fluid.x[j]).norm();
      const Real expected = w.kernel.pair_derivative(r, w.fluid.h[i], w.fluid.h[j]) / r;
      ASSERT_NEAR(fluid_grad_factors(w)[e], expected, 1e-6 * std::abs(expected) + 1e-12) << "entry " << e;
      differing_h += w.fluid.h[i] != w.fluid.h[j];
    }
  EXPECT_GT(differing_h, 1000u) << "too few pairs with two different h: the mean is not exercised";
  compute_density(w);
  EXPECT_FALSE(w.fluid_factors_derived);
  for (std::size_t e = 0; e < lists.total(); ++e) ASSERT_EQ(fluid_grad_factors(w)[e], Real(w.fluid_grad_factor[e]));
}

// Total energy of a 2D world per metre of depth, J/m: kinetic + gravity + the
// internal energy of the linear equation of state with negative pressure
// clamped, u(rho) = (k / rho0) [ln(rho / rho0) + rho0 / rho - 1] for rho > rho0
// (the integral of P / rho^2), evaluated with the density the form itself uses.
double total_energy(World<2>& w, const EquationOfState& eos, bool gather) {
  update_neighbors(w);
  if (gather) {
    GradHTerms terms;
    terms.dh_drho.assign(w.fluid.size(), 0);
    compute_gather_density(w, &terms);
  } else {
    compute_density(w);
  }
  double e = 0, u = 0;
  const double rho0 = w.rest_density;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const double m = w.fluid.mass[i];
    e += m * (0.5 * w.fluid.v[i].squaredNorm() - w.gravity.dot(w.fluid.x[i]));
    const double rho = w.fluid.rho[i];
    if (rho > rho0) u += m * eos.stiffness / rho0 * (std::log(rho / rho0) + rho0 / rho - 1);
  }
  return e + u;
}

struct EnergyRun {
  double drift = 0;     // (E_end - E_0) / E_kinetic,0, dimensionless
  double max_gain = 0;  // largest E(t) - E_0 over the run, same scale
  double h_spread = 0;  // largest h / h0 seen
  double max_internal = 0;  // largest internal energy over the run, same scale
};

// A free 2D blob, no gravity, no walls (so no wall safety net), no viscosity:
// a 0.2 x 0.2 m square (r = 5 mm, 400 particles) set spinning and collapsing,
// v = (-4 x' - 3 y', 3 x' - 4 y') 1/s about its centre, for 0.3 s, c = 20 m/s.
// It is compressed, rebounds, throws off spray (h grows there) and oscillates;
// the only energy exchange is kinetic <-> internal.
EnergyRun free_blob(const std::string& force) {
  const std::string text = R"({"name": "free_blob", "dimension": 2, "particle_radius": 0.005,
    "gravity": [0, 0], "domain": {"min": [-1, -1], "max": [1, 1], "walls": false},
    "fluid": [{"box": {"min": [-0.1, -0.1], "max": [0.1, 0.1]}}],
    "time": {"end": 0.3, "fps": 20, "cfl": 0.4, "dt_max": 0.001},
    "solver": {"method": "vslsph", "speed_of_sound": 20, "pressure_force": ")" + force + R"("}})";
  const Scene scene = parse_scene(text, "free_blob.json");
  Simulation<2> sim(scene);
  World<2>& w = sim.world();
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const Vec<2> x = w.fluid.x[i];
    w.fluid.v[i] = Vec<2>(-4 * x[0] - 3 * x[1], 3 * x[0] - 4 * x[1]);
  }
  const EquationOfState eos = dynamic_cast<Vslsph<2>&>(sim.solver()).eos();
  const bool gather = force == "grad_h";
  const double e0 = total_energy(w, eos, gather);
  double kinetic0 = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) kinetic0 += 0.5 * w.fluid.mass[i] * w.fluid.v[i].squaredNorm();
  EnergyRun run;
  // The largest internal energy, from each step's own densities (the state before its move).
  sim.set_step_observer([&](const World<2>& s, Real) {
    double u = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i)
      if (s.fluid.rho[i] > s.rest_density)
        u += s.fluid.mass[i] * eos.stiffness / s.rest_density *
             (std::log(s.fluid.rho[i] / s.rest_density) + s.rest_density / s.fluid.rho[i] - 1);
    run.max_internal = std::max(run.max_internal, u / kinetic0);
  });
  for (int k = 1; k <= 15; ++k) {
    FrameAccumulator acc;
    sim.advance_to(0.02 * k, &acc);
    const double e = total_energy(w, eos, gather);
    run.max_gain = std::max(run.max_gain, (e - e0) / kinetic0);
    run.drift = (e - e0) / kinetic0;
    for (std::size_t i = 0; i < w.fluid.size(); ++i) run.h_spread = std::max(run.h_spread, double(w.fluid.h[i] / w.fluid.h0[i]));
  }
  EXPECT_EQ(w.fluid.size(), 400u) << "no particle may leave: the energy sum would lose it";
  std::printf("free blob, pressure_force %s: energy drift %+.2e, largest gain %.2e of %.4f J/m kinetic, h/h0 up to %.2f, internal energy up to %.2e\n",
              force.c_str(), run.drift, run.max_gain, kinetic0, run.h_spread, run.max_internal);
  return run;
}

TEST(GradH, FreeBlobKeepsEnergy) {
  const EnergyRun symmetric = free_blob("symmetric");
  const EnergyRun grad_h = free_blob("grad_h");
  EXPECT_GT(grad_h.h_spread, 1.2) << "h hardly varied: the test would not exercise variable h";
  EXPECT_GT(grad_h.max_internal, 0.1) << "the blob was hardly compressed: no pressure work to account for";
  // Measured: the averaged-kernel form gains 12.2 % of the kinetic energy, grad-h 0.10 %.
  EXPECT_LT(grad_h.max_gain, 5e-3);
  EXPECT_LT(grad_h.max_gain, symmetric.max_gain / 10);
}

// Whole grad-h steps conserve momentum: SolverMomentum.VslsphGradHStepsConserveMomentum* (momentum_test.cpp).

}  // namespace
}  // namespace vslsph
