#pragma once
// Variable smoothing length as a policy any solver can run (Li et al. 2023,
// Eq. 16, with the safeguards of h_update.h): each step starts by setting
// every fluid particle's support h from its density, before the neighbour
// search, and ends by predicting the density that the next update reads.
// The shared ops (sim/sph_ops.h) already use the pair kernel averaged over h_i
// and h_j, so a solver's pair forces stay equal and opposite with any h.
//
// VSLSPH is the EOS pressure with this policy always on (its keys sit in the
// "solver" object). Any other solver takes it from
//   "solver": {"method": "dfsph", "smoothing_length": {"mode": "variable", ...}}
// with the same keys inside; "mode": "fixed" (the default) keeps h = h0 and
// constructs nothing. The iterative solvers' constants taken from a full
// neighbourhood at h0 (PCISPH's delta, IISPH's a_ii floor, DFSPH's alpha
// floor) stay those of h0: where h > h0 PCISPH's stiffness is lower than the
// particle's own (more iterations, not instability).
//   h_update      "reference" (default) | "recurrence" | "incremental": the reading of Eq. 16
//   h_density     "predicted" (default) | "last": the density Eq. 16 reads. "last" is the
//                 density the step computed, at the step's old positions (Algorithm 2
//                 verbatim); "predicted" advances it to the new positions by the continuity
//                 equation with the step's final velocities, rho_i + dt sum_j m_j
//                 (v_i - v_j) . gradW_ij + dt rho0 v_i . sum_b V_b gradW_ib: with "last" the
//                 h the next pressure sees lags the compression by a step, which pumps
//                 energy into acoustic oscillations (docs/solvers.md)
//   h_min_factor  lower bound of h / h0, default 1.0, in (0, 1] (h_update.h says why 1)
//   h_max_factor  upper bound of h / h0, default 1.5, >= 1

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "sim/json_reader.h"
#include "sim/smoothing_length/h_update.h"
#include "sim/world.h"

namespace vslsph {

const char* h_update_rule_name(HUpdateRule rule);

/// Counts of the h update since the policy was made (diagnostics for tests and docs).
struct HClampStats {
  long particle_steps = 0;  ///< particle updates
  long at_lower = 0;        ///< updates that hit h_min
  long at_upper = 0;        ///< updates that hit h_max
  long longest_run = 0;     ///< most consecutive steps one particle stayed at a clamp
};

template <int D>
class VariableSmoothingLength {
 public:
  VariableSmoothingLength() = default;
  VariableSmoothingLength(HUpdateRule rule, const HBounds& bounds, bool predicted_density)
      : rule_(rule), bounds_(bounds), predicted_density_(predicted_density) {}
  /// Reads h_update, h_density, h_min_factor and h_max_factor from `params`.
  static VariableSmoothingLength read(JsonObject& params);
  /// Reads a non-VSLSPH solver's "smoothing_length" object: nothing for
  /// "mode": "fixed" or no object.
  static std::optional<VariableSmoothingLength> read_optional(JsonObject& solver_params);

  /// Step 1 of Algorithm 2: h_i from the density the last step left (or
  /// predicted). With `dh_drho`, also the rule's slope dh/drho per particle,
  /// m^(D+1)/kg, 0 where a bound clamped (the grad-h force reads it).
  void update(World<D>& world, std::vector<Real>* dh_drho = nullptr);

  /// With h_density "predicted": the next update's density, from the
  /// velocities v + dt a the step is about to integrate and the kernel
  /// factors of the step's compute_density (positions not yet moved).
  /// Call just before integrate_symplectic_euler. Nothing with "last".
  void predict_density(World<D>& world, Real dt);
  /// Where the predicted density is carried (for forms that predict it
  /// themselves, as VSLSPH's grad-h gather), or nullptr with "last".
  Real* predicted_density(FluidParticles<D>& fluid) const;

  HUpdateRule rule() const { return rule_; }
  const HBounds& bounds() const { return bounds_; }
  bool predicted() const { return predicted_density_; }
  const HClampStats& clamp_stats() const { return stats_; }
  /// Reads the step's current density in place of a prediction (a solver that
  /// integrates its density has it at the new positions already).
  void read_current_density() { predicted_density_ = false; }
  /// The counters, for exact checkpoints (the solver's save_state/load_state).
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);

 private:
  HUpdateRule rule_ = HUpdateRule::kReference;
  HBounds bounds_;
  bool predicted_density_ = true;
  HClampStats stats_;
};

}  // namespace vslsph
