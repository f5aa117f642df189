#include "sim/solvers/vslsph/vslsph.h"

#include <algorithm>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "sim/io/binary_vector.h"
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
  std::vector<Real> volume(f.size());
  const Real* fluid_factor = w.fluid_grad_factor.data();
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
  eq17_force_ = params.choice("pressure_force", "symmetric", {"symmetric", "eq17"}) == "eq17";
  bounds_.min_factor = params.positive("h_min_factor", bounds_.min_factor);
  if (bounds_.min_factor > 1) params.fail("h_min_factor", "expected a number in (0, 1] (a multiple of the initial h)");
  bounds_.max_factor = params.positive("h_max_factor", bounds_.max_factor);
  if (bounds_.max_factor < 1) params.fail("h_max_factor", "expected a number >= 1 (a multiple of the initial h)");
}

template <int D>
void Vslsph<D>::update_smoothing_lengths(World<D>& w) {
  FluidParticles<D>& f = w.fluid;
  const std::size_t n = f.size();
  if (rho_prev_.size() != n) rho_prev_ = f.rho;  // first step: no earlier density, factor 1
  if (clamp_run_.size() != n) clamp_run_.assign(n, 0);
  const bool use_prediction = predicted_density_ && rho_h_.size() == n;
  long lower = 0, upper = 0, longest = stats_.longest_run;
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
#pragma omp parallel for schedule(static) reduction(+ : lower, upper) reduction(max : longest)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const Real rho = use_prediction ? rho_h_[i] : f.rho[i];
    const HUpdateInput in{f.h[i], f.h0[i], rho, rho_prev_[i]};
    const HUpdateResult r = update_smoothing_length(rule_, in, w.rest_density, D, bounds_);
    f.h[i] = r.h;
    rho_prev_[i] = rho;
    if (r.clamped != 0) {
      (r.clamped < 0 ? lower : upper) += 1;
      longest = std::max(longest, ++clamp_run_[i]);
    } else {
      clamp_run_[i] = 0;
    }
  }
  stats_.particle_steps += long(n);
  stats_.at_lower += lower;
  stats_.at_upper += upper;
  stats_.longest_run = longest;
}

template <int D>
void Vslsph<D>::predict_density(World<D>& w, Real dt) {
  const FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  rho_h_.resize(f.size());
  // Positions have not moved since compute_density: its gradient factors hold.
  const Real* fluid_factor = w.fluid_grad_factor.data();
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
    rho_h_[i] = f.rho[i] + dt * div;
  }
}

template <int D>
StepReport Vslsph<D>::step(World<D>& w, Real dt_limit_s) {
  update_smoothing_lengths(w);
  update_neighbors(w);
  compute_density(w);
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) f.p[i] = eos_.pressure(f.rho[i]);
  compute_nonpressure_acceleration(w);
  if (eq17_force_) add_eq17_pressure_acceleration(w);
  else add_pressure_acceleration(w);
  StepReport report;
  report.dt_s = cfl_time_step(w, eos_.speed_of_sound, dt_limit_s);
  if (predicted_density_) predict_density(w, report.dt_s);
  integrate_symplectic_euler(w, report.dt_s);
  return report;
}

template <int D>
void Vslsph<D>::on_permute(const std::vector<Index>& order) {
  if (rho_h_.size() == order.size()) permute_array(rho_h_, order);
  if (rho_prev_.size() == order.size()) permute_array(rho_prev_, order);
  if (clamp_run_.size() == order.size()) permute_array(clamp_run_, order);
}

template <int D>
void Vslsph<D>::on_compact(const std::vector<char>& keep) {
  if (rho_h_.size() == keep.size()) compact_array(rho_h_, keep);
  if (rho_prev_.size() == keep.size()) compact_array(rho_prev_, keep);
  if (clamp_run_.size() == keep.size()) compact_array(clamp_run_, keep);
}


template <int D>
void Vslsph<D>::save_state(std::ostream& out) const {
  write_vector(out, rho_h_);
  write_vector(out, rho_prev_);
  write_vector(out, clamp_run_);
  out.write(reinterpret_cast<const char*>(&stats_), sizeof stats_);
}

template <int D>
void Vslsph<D>::load_state(std::istream& in) {
  read_vector(in, &rho_h_, "vslsph");
  read_vector(in, &rho_prev_, "vslsph");
  read_vector(in, &clamp_run_, "vslsph");
  in.read(reinterpret_cast<char*>(&stats_), sizeof stats_);
  if (!in) throw std::runtime_error("vslsph checkpoint state is truncated");
}

template void add_eq17_pressure_acceleration<2>(World<2>&);
template void add_eq17_pressure_acceleration<3>(World<3>&);
template class Vslsph<2>;
template class Vslsph<3>;

}  // namespace vslsph
