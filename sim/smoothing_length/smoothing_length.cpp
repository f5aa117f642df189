#include "sim/smoothing_length/smoothing_length.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "sim/sph_ops.h"

namespace vslsph {

namespace {

// The rule a (validated) "h_update" names.
HUpdateRule h_update_rule(const std::string& name) {
  if (name == "recurrence") return HUpdateRule::kRecurrence;
  if (name == "incremental") return HUpdateRule::kIncremental;
  return HUpdateRule::kReference;
}

}  // namespace

const char* h_update_rule_name(HUpdateRule rule) {
  switch (rule) {
    case HUpdateRule::kReference: return "reference";
    case HUpdateRule::kRecurrence: return "recurrence";
    default: return "incremental";
  }
}

template <int D>
VariableSmoothingLength<D> VariableSmoothingLength<D>::read(JsonObject& params) {
  VariableSmoothingLength p;
  p.rule_ = h_update_rule(params.choice("h_update", "reference", {"reference", "recurrence", "incremental"}));
  p.predicted_density_ = params.choice("h_density", "predicted", {"predicted", "last"}) == "predicted";
  p.bounds_.min_factor = params.positive("h_min_factor", p.bounds_.min_factor);
  if (p.bounds_.min_factor > 1) params.fail("h_min_factor", "expected a number in (0, 1] (a multiple of the initial h)");
  p.bounds_.max_factor = params.positive("h_max_factor", p.bounds_.max_factor);
  if (p.bounds_.max_factor < 1) params.fail("h_max_factor", "expected a number >= 1 (a multiple of the initial h)");
  return p;
}

template <int D>
std::optional<VariableSmoothingLength<D>> VariableSmoothingLength<D>::read_optional(JsonObject& solver_params) {
  if (!solver_params.has("smoothing_length")) return std::nullopt;
  JsonObject block = solver_params.object("smoothing_length");
  std::optional<VariableSmoothingLength> policy;
  if (block.choice("mode", "fixed", {"fixed", "variable"}) == "variable") policy = read(block);
  block.finish();  // with "fixed", a variable-h key is a mistake worth naming
  return policy;
}

// Carried attributes (sim/particles.h). NaN marks a particle with no value yet
// (the first step, or just emitted): it reads its current density instead.
// The names date from when VSLSPH owned the update; kept, so that checkpoints
// written before resume exactly.
constexpr const char* kPredictedDensity = "vslsph.rho_h";
constexpr const char* kPreviousDensity = "vslsph.rho_prev";
constexpr const char* kClampRun = "vslsph.clamp_run";
constexpr Real kNoValue = std::numeric_limits<Real>::quiet_NaN();

template <int D>
void VariableSmoothingLength<D>::update(World<D>& w, std::vector<Real>* dh_drho_out) {
  FluidParticles<D>& f = w.fluid;
  const std::size_t n = f.size();
  // rho_prev only feeds the incremental rule, rho_h only the predicted reading.
  // (Slots first: adding an attribute may move the others.)
  const bool incremental = rule_ == HUpdateRule::kIncremental;
  const std::size_t prev_slot = incremental ? f.carry(kPreviousDensity, kNoValue) : 0;
  const std::size_t rho_h_slot = predicted_density_ ? f.carry(kPredictedDensity, kNoValue) : 0;
  const std::size_t run_slot = f.carry(kClampRun, 0);
  Real* rho_prev = incremental ? f.carried_values(prev_slot).data() : nullptr;
  const Real* rho_h = predicted_density_ ? f.carried_values(rho_h_slot).data() : nullptr;
  Real* clamp_run = f.carried_values(run_slot).data();
  Real* dh_drho = nullptr;
  if (dh_drho_out) {
    dh_drho_out->resize(n);
    dh_drho = dh_drho_out->data();
  }
  long lower = 0, upper = 0, longest = stats_.longest_run;
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
#pragma omp parallel for schedule(static) reduction(+ : lower, upper) reduction(max : longest)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const Real rho = rho_h && !std::isnan(rho_h[i]) ? rho_h[i] : f.rho[i];
    const Real before = rho_prev && !std::isnan(rho_prev[i]) ? rho_prev[i] : rho;
    const HUpdateInput in{f.h[i], f.h0[i], rho, before};
    const HUpdateResult r = update_smoothing_length(rule_, in, w.rest_density, D, bounds_);
    if (dh_drho) {
      const Real scale = rule_ == HUpdateRule::kReference    ? in.h0 / w.rest_density
                         : rule_ == HUpdateRule::kRecurrence ? in.h / w.rest_density
                                                             : in.h / before;
      dh_drho[i] = r.clamped != 0 ? Real(0) : -scale / Real(D);
    }
    f.h[i] = r.h;
    if (rho_prev) rho_prev[i] = rho;
    if (r.clamped != 0) {
      (r.clamped < 0 ? lower : upper) += 1;
      clamp_run[i] += 1;
      longest = std::max(longest, long(clamp_run[i]));
    } else {
      clamp_run[i] = 0;
    }
  }
  stats_.particle_steps += long(n);
  stats_.at_lower += lower;
  stats_.at_upper += upper;
  stats_.longest_run = longest;
}

template <int D>
Real* VariableSmoothingLength<D>::predicted_density(FluidParticles<D>& f) const {
  return predicted_density_ ? f.carried_values(f.carry(kPredictedDensity, kNoValue)).data() : nullptr;
}

template <int D>
void VariableSmoothingLength<D>::predict_density(World<D>& w, Real dt) {
  FluidParticles<D>& f = w.fluid;
  Real* rho_h = predicted_density(f);
  if (!rho_h) return;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  // Positions have not moved since compute_density: its gradient factors hold.
  assert(!w.fluid_factors_derived && "after compute_density only: read fluid_grad_factors otherwise");
  const PairFactor* fluid_factor = w.fluid_grad_factor.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec<D> vi = f.v[i] + dt * f.a[i];
    const Vec<D> xi = f.x[i];
    Real div = 0;
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      div += f.mass[j] * fluid_factor[e] * (vi - (f.v[j] + dt * f.a[j])).dot(xi - f.x[j]);
    }
    div += w.rest_density * vi.dot(boundary_volume_gradient(w, std::size_t(i)));
    rho_h[i] = f.rho[i] + dt * div;
  }
}

template <int D>
void VariableSmoothingLength<D>::save_state(std::ostream& out) const {
  out.write(reinterpret_cast<const char*>(&stats_), sizeof stats_);
}

template <int D>
void VariableSmoothingLength<D>::load_state(std::istream& in) {
  in.read(reinterpret_cast<char*>(&stats_), sizeof stats_);
  if (!in) throw std::runtime_error("the smoothing-length counters of the checkpoint are truncated");
}

template class VariableSmoothingLength<2>;
template class VariableSmoothingLength<3>;

}  // namespace vslsph
