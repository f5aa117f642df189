#include "sim/effects/viscosity_weiler2018.h"

#include <cmath>
#include <limits>
#include <string>

namespace vslsph {
namespace {

template <int D>
Real dot_m(const FluidParticles<D>& f, const VecArray<D>& a, const VecArray<D>& b) {
  Real sum = 0;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
#pragma omp parallel for reduction(+ : sum) schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) sum += f.mass[i] * a[i].dot(b[i]);
  return sum;
}

}  // namespace

template <int D>
void ViscosityWeiler2018<D>::laplacian(const World<D>& w, const VecArray<D>& u, VecArray<D>& out) const {
  const FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const bool walls = nu_boundary_ > 0;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec<D> xi = f.x[i], ui = u[i];
    Vec<D> sum = Vec<D>::Zero();
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      const Vec<D> xij = xi - f.x[j];
      sum += (fluid_coef_[e] * (ui - u[j]).dot(xij)) * xij;
    }
    if (walls)
      for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
        const Vec<D> xib = xi - b.x[w.boundary_neighbors.index[e]];
        sum += (boundary_coef_[e] * ui.dot(xib)) * xib;
      }
    out[i] = sum;
  }
}

template <int D>
void ViscosityWeiler2018<D>::apply(const World<D>& w, const VecArray<D>& u, VecArray<D>& out) const {
  laplacian(w, u, out);
  const std::ptrdiff_t n = std::ptrdiff_t(u.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) out[i] = u[i] - dt_ * out[i];
}

template <int D>
void ViscosityWeiler2018<D>::add_acceleration(World<D>& w) {
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const std::size_t n = f.size();
  dt_ = w.last_dt_s > 0 ? w.last_dt_s : w.time.dt_max_s;
  last_iterations_ = 0;
  last_residual_ = 0;
  if (n == 0 || !(dt_ > 0)) return;

  // Pair coefficients 2 (D + 2) nu m_j / rho_ij F_ij / (r^2 + eps) of this step.
  const Real eps = Real(0.01) * w.spacing() * w.spacing();
  const Real c = Real(2 * (D + 2));
  resize_with_slack(fluid_coef_, w.fluid_neighbors.total());
  resize_with_slack(boundary_coef_, nu_boundary_ > 0 ? w.boundary_neighbors.total() : 0);
  for (VecArray<D>* v : {&rhs_, &dv_, &r_, &z_, &p_, &q_, &inv_diag_}) v->resize(n);
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
  const FluidGradFactors factor = fluid_grad_factors(w);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const Vec<D> xi = f.x[i];
    Vec<D> diag = Vec<D>::Zero();  // diagonal of L per component, 1/s
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      const Vec<D> xij = xi - f.x[j];
      const Real rho_ij = Real(0.5) * (f.rho[i] + f.rho[j]);
      fluid_coef_[e] = c * nu_ * (f.mass[j] / rho_ij) * factor[e] / (xij.squaredNorm() + eps);
      diag += fluid_coef_[e] * xij.cwiseProduct(xij);
    }
    if (nu_boundary_ > 0)
      for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
        const Vec<D> xib = xi - b.x[w.boundary_neighbors.index[e]];
        boundary_coef_[e] = c * nu_boundary_ * (w.rest_density * b.volume[w.boundary_neighbors.index[e]] /
                                                f.rho[i]) *
                            w.boundary_grad_factor[e] / (xib.squaredNorm() + eps);
        diag += boundary_coef_[e] * xib.cwiseProduct(xib);
      }
    // A_ii = 1 - dt diag(L) >= 1 (the coefficients are <= 0).
    for (int d = 0; d < D; ++d) inv_diag_[i][d] = Real(1) / (Real(1) - dt_ * diag[d]);
  }

  // Right-hand side dt L v and the warm start dt a_previous.
  laplacian(w, f.v, rhs_);
  std::size_t slot[D];
  for (int d = 0; d < D; ++d) slot[d] = f.carry("weiler2018_a" + std::to_string(d), 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    rhs_[i] *= dt_;
    for (int d = 0; d < D; ++d) dv_[i][d] = dt_ * f.carried[slot[d]].values[i];
  }
  const Real rhs_norm = std::sqrt(dot_m(f, rhs_, rhs_));
  if (rhs_norm > 0) {
    // Preconditioned CG in the mass inner product.
    apply(w, dv_, q_);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      r_[i] = rhs_[i] - q_[i];
      z_[i] = inv_diag_[i].cwiseProduct(r_[i]);
      p_[i] = z_[i];
    }
    Real rz = dot_m(f, r_, z_);
    Real residual = std::sqrt(dot_m(f, r_, r_)) / rhs_norm;
    int it = 0;
    while (residual > tolerance_ && it < max_iterations_) {
      apply(w, p_, q_);
      const Real pq = dot_m(f, p_, q_);
      if (!(pq > 0)) break;  // p = 0: converged to round-off
      const Real alpha = rz / pq;
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t i = 0; i < sn; ++i) {
        dv_[i] += alpha * p_[i];
        r_[i] -= alpha * q_[i];
        z_[i] = inv_diag_[i].cwiseProduct(r_[i]);
      }
      ++it;
      residual = std::sqrt(dot_m(f, r_, r_)) / rhs_norm;
      const Real rz_next = dot_m(f, r_, z_);
      const Real beta = rz_next / rz;
      rz = rz_next;
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t i = 0; i < sn; ++i) p_[i] = z_[i] + beta * p_[i];
    }
    last_iterations_ = it;
    last_residual_ = residual;
    total_iterations_ += it;
  } else {
    for (auto& v : dv_) v.setZero();
  }
  const Real inv_dt = Real(1) / dt_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const Vec<D> a = inv_dt * dv_[i];
    f.a[i] += a;
    for (int d = 0; d < D; ++d) f.carried[slot[d]].values[i] = a[d];
  }
}

template <int D>
Real ViscosityWeiler2018<D>::max_dt(const World<D>&) const {
  if (!(dt_ > 0)) return std::numeric_limits<Real>::infinity();
  return Real(1.5) * dt_;
}

template class ViscosityWeiler2018<2>;
template class ViscosityWeiler2018<3>;

}  // namespace vslsph
