#include "sim/solvers/iisph/iisph.h"

#include <algorithm>

#include "sim/solvers/wcsph/wcsph.h"
#include "sim/sph_ops.h"

namespace vslsph {

template <int D>
Iisph<D>::Iisph(JsonObject& params, const Scene&) : control_(IterationControl::read(params, "", 0.1, 2)) {
  omega_ = params.positive("omega", 0.3);
  if (omega_ > 1) params.fail("omega", "expected a relaxation factor in (0, 1]");
  warm_start_ = params.positive("warm_start", 0.5, true);
  if (warm_start_ > 1) params.fail("warm_start", "expected a fraction of the last pressure in [0, 1]");
  this->variable_h_ = VariableSmoothingLength<D>::read_optional(params);
}

template <int D>
StepReport Iisph<D>::step(World<D>& w, Real dt_limit_s) {
  if (this->variable_h_) this->variable_h_->update(w);
  update_neighbors(w);
  compute_density(w);
  compute_nonpressure_acceleration(w);
  StepReport report;
  const Real dt = cfl_time_step(w, 0, dt_limit_s);
  report.dt_s = dt;
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const Kernel<D>& kernel = w.kernel;
  const std::size_t n = f.size();
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
  const Real rho0 = w.rest_density;
  const Real dt2 = dt * dt;
  v_adv_.resize(n);
  d_ii_.resize(n);
  s_.resize(n);
  rho_adv_.resize(n);
  a_ii_.resize(n);
  p_next_.resize(n);
  rho_pred_.resize(n);

  // Kernel gradients of the neighbour-list entry jt / kt (positions do not move during the solve).
  auto grad = [&](std::ptrdiff_t i, const Index* jt) { return fluid_pair_gradient(w, std::size_t(i), jt); };
  auto grad_b = [&](std::ptrdiff_t i, const Index* kt) { return boundary_pair_gradient(w, std::size_t(i), kt); };

#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    v_adv_[i] = f.v[i] + dt * f.a[i];
    const Real inv_rho2 = 1 / (f.rho[i] * f.rho[i]);
    Vec<D> dii = Vec<D>::Zero();
    for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt)
      dii -= (f.mass[*jt] * inv_rho2) * grad(i, jt);
    dii -= (rho0 * inv_rho2) * boundary_volume_gradient(w, std::size_t(i));
    d_ii_[i] = dt2 * dii;
    f.p[i] *= warm_start_;  // warm start (Sec. 3.3: 0.5)
  }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    Real div = 0, aii = 0;
    const Real dji_scale = dt2 * f.mass[i] / (f.rho[i] * f.rho[i]);
    for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
      const Index j = *jt;
      const Vec<D> g = grad(i, jt);
      div += f.mass[j] * (v_adv_[i] - v_adv_[j]).dot(g);
      const Vec<D> dji = dji_scale * g;  // -dt^2 m_i/rho_i^2 gradW_ji
      aii += f.mass[j] * (d_ii_[i] - dji).dot(g);
    }
    for (const Index* kt = w.boundary_neighbors.begin(i); kt != w.boundary_neighbors.end(i); ++kt) {
      const Vec<D> g = grad_b(i, kt);
      div += rho0 * b.volume[*kt] * v_adv_[i].dot(g);
      aii += rho0 * b.volume[*kt] * d_ii_[i].dot(g);
    }
    rho_adv_[i] = f.rho[i] + dt * div;
    a_ii_[i] = aii;
  }

  // a_ii of a particle with a full lattice neighbourhood, -dt^2 m^2/rho0^2 (|sum gradW|^2 + sum |gradW|^2):
  // particles whose |a_ii| is below 1e-3 of it (a few distant neighbours) get p = 0.
  const auto [gs, sg] = prototype_gradient_sums(kernel, w.spacing(), n > 0 ? f.h0[0] : Real(1));
  const Real m0 = n > 0 ? f.mass[0] : Real(0);
  const Real a_floor = -Real(1e-3) * dt2 * m0 * m0 / (rho0 * rho0) * (gs + sg);
  int it = 0;
  for (;;) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      Vec<D> s = Vec<D>::Zero();
      for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
        const Index j = *jt;
        s -= (f.mass[j] * f.p[j] / (f.rho[j] * f.rho[j])) * grad(i, jt);
      }
      s_[i] = dt2 * s;
    }
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      Real q = 0;
      const Real dji_scale = dt2 * f.mass[i] / (f.rho[i] * f.rho[i]);
      for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
        const Index j = *jt;
        const Vec<D> g = grad(i, jt);
        const Vec<D> dji = dji_scale * g;
        q += f.mass[j] * (s_[i] - d_ii_[j] * f.p[j] - (s_[j] - dji * f.p[i])).dot(g);
      }
      for (const Index* kt = w.boundary_neighbors.begin(i); kt != w.boundary_neighbors.end(i); ++kt)
        q += rho0 * b.volume[*kt] * s_[i].dot(grad_b(i, kt));
      const Real rhs = rho0 - rho_adv_[i];
      Real p = 0;
      if (a_ii_[i] < a_floor) p = std::max((1 - omega_) * f.p[i] + omega_ / a_ii_[i] * (rhs - q), Real(0));
      p_next_[i] = p;
      // The density this iteration's pressures p^l give (Ihmsen et al. 2014, Alg. 3):
      // with p^(l+1) in the own term but p^l in q the estimate is optimistic.
      rho_pred_[i] = rho_adv_[i] + a_ii_[i] * f.p[i] + q;
    }
    f.p.swap(p_next_);
    last_error_ = mean_compression_error(rho_pred_, rho0);
    ++it;
    if (control_.done(it, last_error_)) break;
  }
  report.iterations = it;
  report.hit_iteration_cap = control_.capped(it, last_error_);
  add_pressure_acceleration(w);
  if (this->variable_h_) this->variable_h_->predict_density(w, dt);
  integrate_symplectic_euler(w, dt);
  return report;
}

template class Iisph<2>;
template class Iisph<3>;

}  // namespace vslsph
