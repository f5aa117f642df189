#include "sim/solvers/vslsph/grad_h.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vslsph {
namespace {

// One pair at distance r (m) of a particle with support constants ci and a
// partner of support h_other: W(r, h_i), its dh term D W + r dW/dr, and the
// gradient factors (dW/dr)/r with h_i, with h_other and averaged (Eq. 17; bit-identical to
// Kernel::pair_derivative / r, since addition commutes).
struct PairTerms {
  Real w_own, dh_term, own_factor, other_factor, averaged_factor;
};

template <int D>
PairTerms pair_terms(const Kernel<D>& kernel, Real r, const typename Kernel<D>::Radius& ci, Real h_other) {
  Real wi, dwi;
  kernel.value_and_derivative(r, ci, &wi, &dwi);
  Real dwj = dwi;
  if (h_other != ci.h) {
    Real wj;
    kernel.value_and_derivative(r, h_other, &wj, &dwj);
  }
  const Real inv_r = r > 0 ? Real(1) / r : Real(0);
  return {wi, Real(D) * wi + r * dwi, dwi * inv_r, dwj * inv_r,
          (h_other == ci.h ? dwi : Real(0.5) * (dwi + dwj)) * inv_r};
}

}  // namespace

template <int D>
void compute_gather_density(World<D>& w, GradHTerms* t) {
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const Kernel<D>& kernel = w.kernel;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const std::size_t pairs = w.fluid_neighbors.total();
  const std::size_t wall_pairs = w.boundary_neighbors.total();
  resize_with_slack(w.fluid_grad_factor, pairs);
  resize_with_slack(w.boundary_grad_factor, wall_pairs);
  resize_with_slack(t->own_factor, pairs);
  resize_with_slack(t->other_factor, pairs);
  resize_with_slack(t->boundary_factor, wall_pairs);
  t->omega.resize(f.size());
  w.boundary_gradient.resize(f.size());
  if (w.track_near_spacing) w.near_spacing_m.resize(f.size());
  Real* const near_spacing = w.track_near_spacing ? w.near_spacing_m.data() : nullptr;
  PairFactor* const averaged = w.fluid_grad_factor.data();
  PairFactor* const averaged_wall = w.boundary_grad_factor.data();
  PairFactor* const own = t->own_factor.data();
  PairFactor* const other = t->other_factor.data();
  PairFactor* const own_wall = t->boundary_factor.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Real hi = f.h[i];
    const auto ci = kernel.radius(hi);
    const Vec<D> xi = f.x[i];
    const Real self = kernel.self_value(hi);
    Real rho = f.mass[i] * self;
    Real drho_dh = -f.mass[i] * Real(D) * self;  // times 1/h_i below
    Real r_min = std::numeric_limits<Real>::infinity(), r_2nd = r_min;
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      const Real r = (xi - f.x[j]).norm();
      if (r < r_min) { r_2nd = r_min; r_min = r; } else if (r < r_2nd) r_2nd = r;
      const PairTerms p = pair_terms(kernel, r, ci, f.h[j]);
      rho += f.mass[j] * p.w_own;
      drho_dh -= f.mass[j] * p.dh_term;
      own[e] = p.own_factor;
      other[e] = p.other_factor;
      averaged[e] = p.averaged_factor;
    }
    Real wall = 0, dwall_dh = 0;
    Vec<D> averaged_gradient = Vec<D>::Zero();  // World::boundary_gradient, as compute_density caches it
    for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
      const Index k = w.boundary_neighbors.index[e];
      const Vec<D> xib = xi - b.x[k];
      const PairTerms p = pair_terms(kernel, xib.norm(), ci, b.h[k]);
      wall += b.volume[k] * p.w_own;
      dwall_dh -= b.volume[k] * p.dh_term;
      own_wall[e] = p.own_factor;
      averaged_wall[e] = p.averaged_factor;
      averaged_gradient += (b.volume[k] * averaged_wall[e]) * xib;
    }
    w.boundary_gradient[i] = averaged_gradient;
    // The mean of the two nearest (the nearest alone if it is the only one).
    if (near_spacing) near_spacing[i] = std::isfinite(r_2nd) ? Real(0.5) * (r_min + r_2nd) : r_min;
    f.rho[i] = rho + w.rest_density * wall;
    drho_dh = (drho_dh + w.rest_density * dwall_dh) / hi;
    t->omega[i] = std::max(Real(1) - t->dh_drho[i] * drho_dh, kMinOmega);
  }
}

template <int D>
void add_grad_h_pressure_acceleration(World<D>& w, GradHTerms* terms) {
  GradHTerms& t = *terms;
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const PairFactor* own = t.own_factor.data();
  const PairFactor* other = t.other_factor.data();
  const PairFactor* own_wall = t.boundary_factor.data();
  std::vector<Real>& coefficient = t.coefficient;
  coefficient.resize(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) coefficient[i] = f.p[i] / (t.omega[i] * f.rho[i] * f.rho[i]);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec<D> xi = f.x[i];
    const Real ci = coefficient[i];
    Vec<D> ai = Vec<D>::Zero();
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      ai -= (f.mass[j] * (ci * own[e] + coefficient[j] * other[e])) * (xi - f.x[j]);
    }
    if (ci != 0) {
      Vec<D> wall = Vec<D>::Zero();
      for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
        const Index k = w.boundary_neighbors.index[e];
        wall += (w.boundary.volume[k] * own_wall[e]) * (xi - w.boundary.x[k]);
      }
      ai -= (w.rest_density * ci) * wall;
    }
    f.a[i] += ai;
  }
}

template <int D>
void predict_gather_density(const World<D>& w, const GradHTerms& t, Real dt, Real* rho_h) {
  const FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const PairFactor* own = t.own_factor.data();
  const PairFactor* own_wall = t.boundary_factor.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec<D> vi = f.v[i] + dt * f.a[i];
    const Vec<D> xi = f.x[i];
    Real rate = 0;
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      rate += f.mass[j] * own[e] * (vi - (f.v[j] + dt * f.a[j])).dot(xi - f.x[j]);
    }
    Real wall = 0;
    for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
      const Index k = w.boundary_neighbors.index[e];
      wall += w.boundary.volume[k] * own_wall[e] * vi.dot(xi - w.boundary.x[k]);
    }
    rho_h[i] = f.rho[i] + dt * (rate + w.rest_density * wall) / t.omega[i];
  }
}

#define VSLSPH_INSTANTIATE(D)                                                              \
  template void compute_gather_density<D>(World<D>&, GradHTerms*);                         \
  template void add_grad_h_pressure_acceleration<D>(World<D>&, GradHTerms*);       \
  template void predict_gather_density<D>(const World<D>&, const GradHTerms&, Real, Real*);
VSLSPH_INSTANTIATE(2)
VSLSPH_INSTANTIATE(3)
#undef VSLSPH_INSTANTIATE

}  // namespace vslsph
