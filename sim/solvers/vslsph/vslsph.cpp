#include "sim/solvers/vslsph/vslsph.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "sim/sph_ops.h"

namespace vslsph {

bool parse_h_update_rule(const std::string& name, HUpdateRule* out) {
  if (name == "reference") *out = HUpdateRule::kReference;
  else if (name == "recurrence") *out = HUpdateRule::kRecurrence;
  else if (name == "incremental") *out = HUpdateRule::kIncremental;
  else return false;
  return true;
}

const char* h_update_rule_name(HUpdateRule rule) {
  switch (rule) {
    case HUpdateRule::kReference: return "reference";
    case HUpdateRule::kRecurrence: return "recurrence";
    default: return "incremental";
  }
}

template <int D>
void add_eq17_pressure_acceleration(World<D>& w) {
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  std::vector<Real>& volume = w.scratch;
  volume.resize(f.size());
  assert(!w.fluid_factors_derived && "after compute_density only: read fluid_grad_factors otherwise");
  const PairFactor* fluid_factor = w.fluid_grad_factor.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) volume[i] = f.mass[i] / f.rho[i];
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    // Pair force f_ij = -V_i V_j (P_i + P_j) gradW_ij, gradW_ij = F_ij x_ij with the
    // factors F cached by compute_density: every factor is symmetric in (i, j) bit for bit.
    Vec<D> force = Vec<D>::Zero();
    const Vec<D> xi = f.x[i];
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      force -= ((volume[i] * volume[j]) * (f.p[i] + f.p[j]) * fluid_factor[e]) * (xi - f.x[j]);
    }
    Vec<D> ai = force / f.mass[i];
    if (f.p[i] != 0)
      ai -= (w.rest_density * f.p[i] / (f.rho[i] * f.rho[i])) * boundary_volume_gradient(w, std::size_t(i));
    f.a[i] += ai;
  }
}

template <int D>
Vslsph<D>::Vslsph(JsonObject& params, const Scene& scene) : eos_(EquationOfState::read(params, scene, "linear")) {
  const std::string rule = params.choice("h_update", "reference", {"reference", "recurrence", "incremental"});
  parse_h_update_rule(rule, &rule_);
  predicted_density_ = params.choice("h_density", "predicted", {"predicted", "last"}) == "predicted";
  const std::string force = params.choice("pressure_force", "grad_h", {"grad_h", "symmetric", "eq17"});
  force_ = force == "eq17" ? PressureForce::kEq17 : force == "grad_h" ? PressureForce::kGradH : PressureForce::kSymmetric;
  boundary_pressure_ = read_boundary_pressure(params);
  density_ = DensityIntegrator<D>(DensityScheme::read(params, boundary_pressure_ == BoundaryPressure::kAdami));
  if (force_ != PressureForce::kSymmetric && boundary_pressure_ == BoundaryPressure::kAdami)
    params.fail("boundary_pressure", "\"adami\" needs \"pressure_force\": \"symmetric\"");
  // The grad-h form's density is its own gather sum, from which Omega follows.
  if (force_ == PressureForce::kGradH && density_.scheme().continuity)
    params.fail("density", "\"continuity\" needs \"pressure_force\": \"symmetric\" or \"eq17\"");
  bounds_.min_factor = params.positive("h_min_factor", bounds_.min_factor);
  if (bounds_.min_factor > 1) params.fail("h_min_factor", "expected a number in (0, 1] (a multiple of the initial h)");
  bounds_.max_factor = params.positive("h_max_factor", bounds_.max_factor);
  if (bounds_.max_factor < 1) params.fail("h_max_factor", "expected a number >= 1 (a multiple of the initial h)");
}

// Carried attributes (sim/particles.h). NaN marks a particle with no value
// yet (the first step, or just emitted): it reads its current density instead.
constexpr const char* kPredictedDensity = "vslsph.rho_h";
constexpr const char* kPreviousDensity = "vslsph.rho_prev";
constexpr const char* kClampRun = "vslsph.clamp_run";
constexpr Real kNoValue = std::numeric_limits<Real>::quiet_NaN();

template <int D>
void Vslsph<D>::update_smoothing_lengths(World<D>& w) {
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
  long lower = 0, upper = 0, longest = stats_.longest_run;
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
  // The grad-h force needs the slope dh/drho of the rule at each particle (0 where clamped).
  Real* dh_drho = nullptr;
  if (force_ == PressureForce::kGradH) {
    grad_h_.dh_drho.resize(n);
    dh_drho = grad_h_.dh_drho.data();
  }
#pragma omp parallel for schedule(static) reduction(+ : lower, upper) reduction(max : longest)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const Real rho = rho_h && !std::isnan(rho_h[i]) ? rho_h[i] : f.rho[i];
    const Real before = rho_prev && !std::isnan(rho_prev[i]) ? rho_prev[i] : rho;
    const HUpdateInput in{f.h[i], f.h0[i], rho, before};
    const HUpdateResult r = update_smoothing_length(rule_, in, w.rest_density, D, bounds_);
    if (dh_drho) {
      const Real scale = rule_ == HUpdateRule::kReference ? in.h0 / w.rest_density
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
void Vslsph<D>::predict_density(World<D>& w, Real dt) {
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  Real* rho_h = f.carried_values(f.carry(kPredictedDensity, kNoValue)).data();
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
StepReport Vslsph<D>::step(World<D>& w, Real dt_limit_s) {
  update_smoothing_lengths(w);
  update_neighbors(w);
  const bool grad_h = force_ == PressureForce::kGradH;
  w.track_near_spacing = eos_.tension_form == EquationOfState::TensionForm::kStretched;
  density_.save(w);
  if (grad_h) compute_gather_density(w, &grad_h_);
  else compute_density(w);
  density_.restore(w);
  FluidParticles<D>& f = w.fluid;
  compute_pressures(w, eos_);
  compute_nonpressure_acceleration(w);
  if (grad_h) add_grad_h_pressure_acceleration(w, &grad_h_);
  else if (force_ == PressureForce::kEq17) add_eq17_pressure_acceleration(w);
  else if (boundary_pressure_ == BoundaryPressure::kAdami) {
    adami_boundary_term(w, eos_, &boundary_term_);
    add_pressure_acceleration(w, &boundary_term_);
  } else {
    add_pressure_acceleration(w);
  }
  StepReport report;
  report.dt_s = cfl_time_step(w, eos_.speed_of_sound, dt_limit_s);
  if (density_.scheme().continuity) density_.advance(w, report.dt_s, eos_.speed_of_sound);
  else if (predicted_density_ && grad_h)
    predict_gather_density(w, grad_h_, report.dt_s, f.carried_values(f.carry(kPredictedDensity, kNoValue)).data());
  else if (predicted_density_) predict_density(w, report.dt_s);
  integrate_symplectic_euler(w, report.dt_s);
  return report;
}

template <int D>
void Vslsph<D>::save_state(std::ostream& out) const {
  out.write(reinterpret_cast<const char*>(&stats_), sizeof stats_);
}

template <int D>
void Vslsph<D>::load_state(std::istream& in) {
  in.read(reinterpret_cast<char*>(&stats_), sizeof stats_);
  if (!in) throw std::runtime_error("vslsph checkpoint state is truncated");
}

template void add_eq17_pressure_acceleration<2>(World<2>&);
template void add_eq17_pressure_acceleration<3>(World<3>&);
template class Vslsph<2>;
template class Vslsph<3>;

}  // namespace vslsph
