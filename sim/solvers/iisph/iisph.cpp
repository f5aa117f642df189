#include "sim/solvers/iisph/iisph.h"

#include <algorithm>

#include "sim/solvers/wcsph/wcsph.h"
#include "sim/sph_ops.h"

namespace vslsph {

template <int D>
Iisph<D>::Iisph(JsonObject& params, const Scene&) : control_(IterationControl::read(params, "", 0.01, 2)) {
  omega_ = params.positive("omega", 0.5);
  if (omega_ > 1) params.fail("omega", "expected a relaxation factor in (0, 1]");
}

template <int D>
StepReport Iisph<D>::step(World<D>& w, Real dt_limit_s) {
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

  auto grad = [&](std::ptrdiff_t i, Index j) {
    const Vec<D> xij = f.x[i] - f.x[j];
    return kernel.pair_gradient(xij, xij.norm(), f.h[i], f.h[j]);
  };
  auto grad_b = [&](std::ptrdiff_t i, Index k) {
    const Vec<D> xik = f.x[i] - b.x[k];
    return kernel.pair_gradient(xik, xik.norm(), f.h[i], b.h[k]);
  };

#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    v_adv_[i] = f.v[i] + dt * f.a[i];
    const Real inv_rho2 = 1 / (f.rho[i] * f.rho[i]);
    Vec<D> dii = Vec<D>::Zero();
    for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt)
      dii -= (f.mass[*jt] * inv_rho2) * grad(i, *jt);
    dii -= (rho0 * inv_rho2) * boundary_volume_gradient(w, std::size_t(i), f.x[i]);
    d_ii_[i] = dt2 * dii;
    f.p[i] *= Real(0.5);  // warm start
  }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    Real div = 0, aii = 0;
    const Real dji_scale = dt2 * f.mass[i] / (f.rho[i] * f.rho[i]);
    for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
      const Index j = *jt;
      const Vec<D> g = grad(i, j);
      div += f.mass[j] * (v_adv_[i] - v_adv_[j]).dot(g);
      const Vec<D> dji = dji_scale * g;  // -dt^2 m_i/rho_i^2 gradW_ji
      aii += f.mass[j] * (d_ii_[i] - dji).dot(g);
    }
    for (const Index* kt = w.boundary_neighbors.begin(i); kt != w.boundary_neighbors.end(i); ++kt) {
      const Vec<D> g = grad_b(i, *kt);
      div += rho0 * b.volume[*kt] * v_adv_[i].dot(g);
      aii += rho0 * b.volume[*kt] * d_ii_[i].dot(g);
    }
    rho_adv_[i] = f.rho[i] + dt * div;
    a_ii_[i] = aii;
  }

  int it = 0;
  for (;;) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      Vec<D> s = Vec<D>::Zero();
      for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
        const Index j = *jt;
        s -= (f.mass[j] * f.p[j] / (f.rho[j] * f.rho[j])) * grad(i, j);
      }
      s_[i] = dt2 * s;
    }
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      Real q = 0;
      const Real dji_scale = dt2 * f.mass[i] / (f.rho[i] * f.rho[i]);
      for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
        const Index j = *jt;
        const Vec<D> g = grad(i, j);
        const Vec<D> dji = dji_scale * g;
        q += f.mass[j] * (s_[i] - d_ii_[j] * f.p[j] - (s_[j] - dji * f.p[i])).dot(g);
      }
      for (const Index* kt = w.boundary_neighbors.begin(i); kt != w.boundary_neighbors.end(i); ++kt)
        q += rho0 * b.volume[*kt] * s_[i].dot(grad_b(i, *kt));
      const Real rhs = rho0 - rho_adv_[i];
      Real p = 0;
      if (a_ii_[i] < 0) p = std::max((1 - omega_) * f.p[i] + omega_ / a_ii_[i] * (rhs - q), Real(0));
      p_next_[i] = p;
      rho_pred_[i] = rho_adv_[i] + a_ii_[i] * p + q;
    }
    f.p.swap(p_next_);
    last_error_ = mean_compression_error(rho_pred_, rho0);
    ++it;
    if (control_.done(it, last_error_)) break;
  }
  report.iterations = it;
  add_pressure_acceleration(w);
  integrate_symplectic_euler(w, dt);
  return report;
}

template class Iisph<2>;
template class Iisph<3>;

}  // namespace vslsph
