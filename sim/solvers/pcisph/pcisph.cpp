#include "sim/solvers/pcisph/pcisph.h"

#include <algorithm>

#include "sim/sph_ops.h"

namespace vslsph {

template <int D>
Pcisph<D>::Pcisph(JsonObject& params, const Scene&) : control_(IterationControl::read(params, "", 0.1, 3)) {
  this->variable_h_ = VariableSmoothingLength<D>::read_optional(params);
}

template <int D>
StepReport Pcisph<D>::step(World<D>& w, Real dt_limit_s) {
  if (this->variable_h_) this->variable_h_->update(w);
  update_neighbors(w);
  compute_density(w);
  compute_nonpressure_acceleration(w);
  StepReport report;
  const Real dt = cfl_time_step(w, 0, dt_limit_s);
  report.dt_s = dt;
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const std::size_t n = f.size();
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
  x_pred_.resize(n);
  v_pred_.resize(n);
  a_pressure_.assign(n, Vec<D>::Zero());
  rho_pred_.resize(n);
  std::fill(f.p.begin(), f.p.end(), Real(0));
  if (n == 0) return report;

  const Real rho0 = w.rest_density;
  const Real m = f.mass[0];
  const auto [grad_sum_sq, sum_grad_sq] = prototype_gradient_sums(w.kernel, w.spacing(), f.h0[0]);
  const Real beta = 2 * (dt * m / rho0) * (dt * m / rho0);
  const Real delta = 1 / (beta * (grad_sum_sq + sum_grad_sq));
  const Real inv_rho0_sq = 1 / (rho0 * rho0);

  int it = 0;
  for (;;) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      v_pred_[i] = f.v[i] + dt * (f.a[i] + a_pressure_[i]);
      x_pred_[i] = f.x[i] + dt * v_pred_[i];
    }
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      const Real hi = f.h[i];
      Real rho = f.mass[i] * w.kernel.self_value(hi);
      for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
        const Index j = *jt;
        rho += f.mass[j] * w.kernel.pair_value((x_pred_[i] - x_pred_[j]).norm(), hi, f.h[j]);
      }
      Real vb = 0;
      for (const Index* kt = w.boundary_neighbors.begin(i); kt != w.boundary_neighbors.end(i); ++kt) {
        const Index k = *kt;
        vb += b.volume[k] * w.kernel.pair_value((x_pred_[i] - b.x[k]).norm(), hi, b.h[k]);
      }
      rho_pred_[i] = rho + rho0 * vb;
      f.p[i] = std::max(f.p[i] + delta * (rho_pred_[i] - rho0), Real(0));
    }
    last_error_ = mean_compression_error(rho_pred_, rho0);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      Vec<D> ai = Vec<D>::Zero();
      for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
        const Index j = *jt;
        ai -= (f.mass[j] * (f.p[i] + f.p[j]) * inv_rho0_sq) * fluid_pair_gradient(w, std::size_t(i), jt);
      }
      if (f.p[i] != 0) ai -= (rho0 * f.p[i] * inv_rho0_sq) * boundary_volume_gradient(w, std::size_t(i));
      a_pressure_[i] = ai;
    }
    ++it;
    if (control_.done(it, last_error_)) break;
  }
  report.iterations = it;
  report.hit_iteration_cap = control_.capped(it, last_error_);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) f.a[i] += a_pressure_[i];
  if (this->variable_h_) this->variable_h_->predict_density(w, dt);
  integrate_symplectic_euler(w, dt);
  return report;
}

template class Pcisph<2>;
template class Pcisph<3>;

}  // namespace vslsph
