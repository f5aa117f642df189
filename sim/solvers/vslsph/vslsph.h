#pragma once
// VSLSPH: SPH with a variable smoothing length updated without iteration
// (Li, Li, Meng, Zhu & Zhang 2023, "An efficient non-iterative smoothed
// particle hydrodynamics fluid simulation method with variable smoothing
// length", Algorithm 2). One step:
//   1. h_i from the last density by Eq. 16 (sim/solvers/vslsph/h_update.h);
//   2. neighbours with |x_i - x_j| < max(h_i, h_j);
//   3. density with the averaged kernel (Eq. 2 with W_ij of Eq. 17);
//   4. pressure from the equation of state, P = k (rho/rho0 - 1) by default,
//      and the symmetric pressure force of Eq. 17,
//        f_i = -V_i sum_j V_j (P_i + P_j) gradW_ij,  V = m / rho,
//      gradW_ij the average of gradW(x_ij, h_i) and gradW(x_ij, h_j), so
//      f_ij = -f_ji exactly; walls: Akinci's term -m_i rho0 sum_b V_b P_i/rho_i^2 gradW_ib;
//   5. non-pressure forces of the scene's effects, CFL step, symplectic Euler.
//
// Eq. 18 (viscosity mu V_i sum_j V_j (v_j - v_i) lap W_ij) is not applied by
// the solver: the Laplacian of a bell-shaped kernel is negative near the
// centre, so close pairs would gain relative velocity (anti-viscosity). The
// scene's "effects": {"viscosity": ...} supplies the usual remedy, the
// Brookshaw/Morris form, which is symmetric with the same averaged kernel
// gradient (sim/effects/viscosity_standard.h).
//
// Scene parameters ("solver": {"method": "vslsph", ...}):
//   eos, speed_of_sound | stiffness, exponent, clamp_negative_pressure
//                   as WCSPH (sim/solvers/wcsph/wcsph.h), but eos defaults to "linear" (the paper's)
//   h_update        "reference" (default) | "recurrence" | "incremental": the reading of Eq. 16
//   h_min_factor    lower bound of h / h0, default 0.85 (in (0, 1])
//   h_max_factor    upper bound of h / h0, default 1.5 (>= 1)

#include <vector>

#include "sim/json_reader.h"
#include "sim/solver.h"
#include "sim/solvers/vslsph/h_update.h"
#include "sim/solvers/wcsph/wcsph.h"

namespace vslsph {

/// Parses "recurrence" | "reference" | "incremental"; false for anything else.
bool parse_h_update_rule(const std::string& name, HUpdateRule* out);
const char* h_update_rule_name(HUpdateRule rule);

/// Counts of the h update since the solver was made (diagnostics for tests and docs).
struct HClampStats {
  long particle_steps = 0;   ///< particle updates
  long at_lower = 0;         ///< updates that hit h_min
  long at_upper = 0;         ///< updates that hit h_max
  long longest_run = 0;      ///< most consecutive steps one particle stayed at a clamp
};

/// Adds the Eq. 17 pressure acceleration of world.fluid.p (and the Akinci wall
/// term) to world.fluid.a. Exposed for the momentum-conservation test.
template <int D>
void add_eq17_pressure_acceleration(World<D>& world);

template <int D>
class Vslsph final : public Solver<D> {
 public:
  Vslsph(JsonObject& params, const Scene& scene);
  /// For tests: a solver with explicit settings.
  Vslsph(const EquationOfState& eos, HUpdateRule rule, const HBounds& bounds)
      : eos_(eos), rule_(rule), bounds_(bounds) {}

  const char* name() const override { return "vslsph"; }
  StepReport step(World<D>& world, Real dt_limit_s) override;
  void on_permute(const std::vector<Index>& order) override;
  void on_compact(const std::vector<char>& keep) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

  /// Step 1 of Algorithm 2 alone: h_i from the densities in world.fluid.rho.
  void update_smoothing_lengths(World<D>& world);

  const EquationOfState& eos() const { return eos_; }
  HUpdateRule rule() const { return rule_; }
  const HBounds& bounds() const { return bounds_; }
  const HClampStats& clamp_stats() const { return stats_; }

 private:
  EquationOfState eos_;
  HUpdateRule rule_ = HUpdateRule::kReference;
  HBounds bounds_;
  // Per particle, in storage order: density one step before the last
  // (kIncremental) and the current run of consecutive clamped steps.
  std::vector<Real> rho_prev_;
  std::vector<long> clamp_run_;
  HClampStats stats_;
};

}  // namespace vslsph
