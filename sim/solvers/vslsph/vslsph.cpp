#include "sim/solvers/vslsph/vslsph.h"

#include <cassert>

#include "sim/sph_ops.h"

namespace vslsph {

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
  this->variable_h_ = VariableSmoothingLength<D>::read(params);
  if (params.has("smoothing_length"))
    params.fail("smoothing_length", "VSLSPH's h is always variable: set h_update, h_density, h_min_factor and "
                                    "h_max_factor in the solver object itself");
  const std::string force = params.choice("pressure_force", "grad_h", {"grad_h", "symmetric", "eq17"});
  force_ = force == "eq17" ? PressureForce::kEq17 : force == "grad_h" ? PressureForce::kGradH : PressureForce::kSymmetric;
  boundary_pressure_ = read_boundary_pressure(params);
  density_ = DensityIntegrator<D>(DensityScheme::read(params, boundary_pressure_ == BoundaryPressure::kAdami));
  if (force_ != PressureForce::kSymmetric && boundary_pressure_ == BoundaryPressure::kAdami)
    params.fail("boundary_pressure", "\"adami\" needs \"pressure_force\": \"symmetric\"");
  // The grad-h form's density is its own gather sum, from which Omega follows.
  if (force_ == PressureForce::kGradH && density_.scheme().continuity)
    params.fail("density", "\"continuity\" needs \"pressure_force\": \"symmetric\" or \"eq17\"");
}

template <int D>
void Vslsph<D>::update_smoothing_lengths(World<D>& w) {
  // The grad-h force needs the slope dh/drho of the rule at each particle (0 where clamped).
  this->variable_h_->update(w, force_ == PressureForce::kGradH ? &grad_h_.dh_drho : nullptr);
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
  else if (this->variable_h_->predicted() && grad_h)
    predict_gather_density(w, grad_h_, report.dt_s, this->variable_h_->predicted_density(f));
  else this->variable_h_->predict_density(w, report.dt_s);
  integrate_symplectic_euler(w, report.dt_s);
  return report;
}

template void add_eq17_pressure_acceleration<2>(World<2>&);
template void add_eq17_pressure_acceleration<3>(World<3>&);
template class Vslsph<2>;
template class Vslsph<3>;

}  // namespace vslsph
