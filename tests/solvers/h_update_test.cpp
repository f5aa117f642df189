// Eq. 16 of Li et al. 2023 in its three readings, and the safeguards every
// reading has (sim/smoothing_length/h_update.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/solvers/vslsph/vslsph.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

constexpr HUpdateRule kRules[] = {HUpdateRule::kRecurrence, HUpdateRule::kReference, HUpdateRule::kIncremental};

TEST(HUpdate, MatchesEq16ForKnownDensity) {
  const double rho0 = 1000, h0 = 0.04;
  for (int D : {2, 3}) {
    const HUpdateInput in{0.042, h0, 1030, 1010};
    const HBounds wide{0.1, 10};
    // recurrence: [1 - (rho/rho0 - 1)/D] h_n
    EXPECT_DOUBLE_EQ(update_smoothing_length(HUpdateRule::kRecurrence, in, rho0, D, wide).h,
                     (1 - (1030.0 / rho0 - 1) / D) * 0.042);
    // reference: [1 - (rho/rho0 - 1)/D] h0
    EXPECT_DOUBLE_EQ(update_smoothing_length(HUpdateRule::kReference, in, rho0, D, wide).h,
                     (1 - (1030.0 / rho0 - 1) / D) * h0);
    // incremental (Eq. 15): [1 - (rho/rho_prev - 1)/D] h_n
    EXPECT_DOUBLE_EQ(update_smoothing_length(HUpdateRule::kIncremental, in, rho0, D, wide).h,
                     (1 - (1030.0 / 1010.0 - 1) / D) * 0.042);
    for (HUpdateRule rule : kRules) EXPECT_EQ(update_smoothing_length(rule, in, rho0, D, wide).clamped, 0);
  }
}

TEST(HUpdate, RestDensityKeepsH) {
  const HUpdateInput in{0.04, 0.04, 1000, 1000};
  for (HUpdateRule rule : kRules) EXPECT_DOUBLE_EQ(update_smoothing_length(rule, in, 1000, 3, HBounds{}).h, 0.04);
}

// Safeguard 2: rho' > (1 + D) rho0 makes the factor negative; the clamp keeps
// h at h_min > 0, for every reading, over 1000 updates. Also NaN densities.
TEST(HUpdate, CompressedParticleStaysAtLeastHMin) {
  const double rho0 = 1000, h0 = 0.04;
  for (int D : {2, 3}) {
    for (HUpdateRule rule : kRules) {
      for (const HBounds bounds : {HBounds{}, HBounds{0.85, 1.5}}) {
        HUpdateInput in{h0, h0, rho0, rho0};
        int lower_hits = 0;
        for (int s = 0; s < 1000; ++s) {
          in.rho_prev = in.rho;
          in.rho = (1.5 + D) * rho0 * (1 + 0.001 * s);  // beyond (1 + D) rho0 and rising
          const HUpdateResult r = update_smoothing_length(rule, in, rho0, D, bounds);
          ASSERT_GE(r.h, bounds.min_factor * h0) << h_update_rule_name(rule) << " step " << s;
          ASSERT_GT(r.h, 0);
          lower_hits += r.clamped < 0;
          in.h = r.h;
        }
        if (rule != HUpdateRule::kIncremental) {
          EXPECT_EQ(lower_hits, 1000) << h_update_rule_name(rule);
        }
      }
      const HUpdateResult nan = update_smoothing_length(
          rule, {h0, h0, std::numeric_limits<double>::quiet_NaN(), rho0}, rho0, D, HBounds{0.85, 1.5});
      EXPECT_DOUBLE_EQ(nan.h, 0.85 * h0) << "a NaN density must land on h_min";
      EXPECT_EQ(nan.clamped, -1);
    }
  }
}

// Safeguard 1, upper bound: an isolated particle (density = its own kernel
// term, far below rho0) run through the solver for 1000 steps keeps h <= h_max.
template <int D>
void check_isolated_particle(HUpdateRule rule) {
  World<D> w = test::random_cloud<D>(1, 0.1, 0.01, 1, 1);
  EquationOfState eos;
  eos.kind = EquationOfState::Kind::kLinear;
  eos.speed_of_sound = 10;
  eos.stiffness = 1e5;
  eos.exponent = 1;
  HBounds bounds;  // defaults
  Vslsph<D> solver(eos, rule, bounds);
  double h_max_seen = 0;
  for (int s = 0; s < 1000; ++s) {
    solver.step(w, 1e-4);
    h_max_seen = std::max(h_max_seen, w.fluid.h[0]);
    ASSERT_TRUE(std::isfinite(w.fluid.h[0]));
  }
  EXPECT_LE(h_max_seen, bounds.max_factor * w.fluid.h0[0]) << h_update_rule_name(rule);
  EXPECT_GT(h_max_seen, w.fluid.h0[0]) << "an isolated particle's h should grow";
  if (rule == HUpdateRule::kRecurrence) {
    // The recurrence multiplies h every step: it runs into the clamp.
    EXPECT_DOUBLE_EQ(w.fluid.h[0], bounds.max_factor * w.fluid.h0[0]);
    EXPECT_GT(solver.clamp_stats().at_upper, 900);
  }
}

TEST(HUpdate, IsolatedParticleAtMostHMax2D) {
  for (HUpdateRule rule : kRules) check_isolated_particle<2>(rule);
}
TEST(HUpdate, IsolatedParticleAtMostHMax3D) {
  for (HUpdateRule rule : kRules) check_isolated_particle<3>(rule);
}

TEST(HUpdate, SceneParametersAreChecked) {
  auto make = [](const std::string& solver) {
    return make_solver<2>(test::tank_scene_2d(solver, 0.2, 0.1, 0.01, 0.1));
  };
  EXPECT_EQ(std::string(make(R"({"method": "vslsph"})")->name()), "vslsph");
  EXPECT_THROW(make(R"({"method": "vslsph", "h_update": "sideways"})"), InputError);
  EXPECT_THROW(make(R"({"method": "vslsph", "h_min_factor": 1.2})"), InputError);
  EXPECT_THROW(make(R"({"method": "vslsph", "h_max_factor": 0.9})"), InputError);
  EXPECT_THROW(make(R"({"method": "vslsph", "h_mni_factor": 0.9})"), InputError);
  try {
    make(R"({"method": "vslsph", "h_update": "sideways"})");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.h_update"), std::string::npos) << e.what();
  }
  for (const char* m : {"pcisph", "iisph", "dfsph"}) {
    EXPECT_EQ(std::string(make(std::string(R"({"method": ")") + m + "\"}")->name()), m);
    EXPECT_THROW(make(std::string(R"({"method": ")") + m + R"(", "max_iterations": 0})"), InputError);
  }
}

}  // namespace
}  // namespace vslsph
