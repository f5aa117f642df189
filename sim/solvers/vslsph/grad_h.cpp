#include "sim/solvers/vslsph/grad_h.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <type_traits>

#include "sim/simd.h"
#include "sim/sph_ops.h"

namespace vslsph {
namespace {

// One fluid-boundary pair at distance r (m), the particle's support constants
// ci and the wall particle's cj: W(r, h_i), its dh term D W + r dW/dr, and the
// gradient factors (dW/dr)/r with h_i, with h_j and averaged (Eq. 17).
struct PairTerms {
  Real w_own, dh_term, own_factor, other_factor, averaged_factor;
};

template <int D>
inline PairTerms pair_terms(const Kernel<D>& kernel, Real r, const typename Kernel<D>::Radius& ci,
                            const typename Kernel<D>::Radius& cj) {
  Real wi, dwi;
  kernel.value_and_derivative(r, ci, &wi, &dwi);
  const Real dwj = cj.h == ci.h ? dwi : kernel.derivative(r, cj);
  const Real inv_r = r > 0 ? Real(1) / r : Real(0);
  return {wi, Real(D) * wi + r * dwi, dwi * inv_r, dwj * inv_r,
          (cj.h == ci.h ? dwi : Real(0.5) * (dwi + dwj)) * inv_r};
}

// Particle i's sums over its fluid list entries [begin, end) for the kernel
// kind K: sum m_j W(r, h_i) and sum m_j (D W + r dW/dr), and each entry's own-h
// and other-h factors as pair_terms gives them (their mean is the averaged one,
// World::fluid_grad_factors). This pass is most of a VSLSPH step's
// arithmetic; it runs eight entries at a time where it can (sim/simd.h), with
// the same operations as one at a time, so own_ji == other_ij bit for bit.
// radius is read as an array of Reals: KernelRadius is four of them.
template <int D, KernelKind K>
std::array<Real, 2> fluid_pair_sums(const Real* x, const Real* mass, const Real* radius, const Index* index,
                                    Index begin, Index end, const Vec<D>& xi, const KernelRadius& ci,
                                    PairFactor* own, PairFactor* other) {
  static_assert(sizeof(KernelRadius) == 4 * sizeof(Real), "fluid_pair_sums reads KernelRadius as 4 Reals");
  return simd::sum_entries<2>(begin, end, [&](Index e, auto& sums) {
    using R = std::decay_t<decltype(sums[0])>;
    using simd::gather;
    const auto j = simd::neighbor_indices<R>(index, e);
    const auto [r, inv_r] = simd::distance_and_inverse<D, R>(xi, x, j);
    const auto [wi, dwi] =
        Kernel<D>::template value_and_derivative_at<K>(r, R(ci.inv_h), R(ci.norm), R(ci.norm_over_h));
    const auto same_h = gather<4, 0>(radius, j) == R(ci.h);
    const R dwj_own = gather<4, 3>(radius, j) * Kernel<D>::template shape_slope<K>(r * gather<4, 1>(radius, j));
    const R dwj = simd::select(same_h, dwi, dwj_own);
    const R m = gather(mass, j);
    sums[0] += m * wi;
    sums[1] += m * (R(Real(D)) * wi + r * dwi);
    simd::store(own + e, dwi * inv_r);
    simd::store(other + e, dwj * inv_r);
  });
}

}  // namespace

template <int D>
void compute_gather_density(World<D>& w, GradHTerms* t) {
  const auto start = std::chrono::steady_clock::now();
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const Kernel<D>& kernel = w.kernel;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const std::size_t pairs = w.fluid_neighbors.total();
  const std::size_t wall_pairs = w.boundary_neighbors.total();
  resize_with_slack(w.boundary_grad_factor, wall_pairs);
  resize_with_slack(w.fluid_own_factor, pairs);
  resize_with_slack(w.fluid_other_factor, pairs);
  w.fluid_factors_derived = true;
  resize_with_slack(t->boundary_factor, wall_pairs);
  t->omega.resize(f.size());
  w.boundary_gradient.resize(f.size());
  const std::vector<KernelRadius>& radius = update_kernel_radius(w);
  PairFactor* const averaged_wall = w.boundary_grad_factor.data();
  PairFactor* const own = w.fluid_own_factor.data();
  PairFactor* const other = w.fluid_other_factor.data();
  PairFactor* const own_wall = t->boundary_factor.data();
  const Real* const x = coordinates(f.x);
  const Index* const index = w.fluid_neighbors.index.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Real hi = f.h[i];
    const auto& ci = radius[i];
    const Vec<D> xi = f.x[i];
    const Real self = kernel.self_value(hi);
    Real rho = f.mass[i] * self;
    Real drho_dh = -f.mass[i] * Real(D) * self;  // times 1/h_i below
    const Index begin = w.fluid_neighbors.offset[i], end = w.fluid_neighbors.offset[i + 1];
    const Real* const radius_reals = radius.empty() ? nullptr : &radius.front().h;
    const std::array<Real, 2> sums =
        kernel.kind() == KernelKind::kCubicSpline
            ? fluid_pair_sums<D, KernelKind::kCubicSpline>(x, f.mass.data(), radius_reals, index, begin, end, xi,
                                                           ci, own, other)
            : fluid_pair_sums<D, KernelKind::kWendlandC2>(x, f.mass.data(), radius_reals, index, begin, end, xi,
                                                          ci, own, other);
    rho += sums[0];
    drho_dh -= sums[1];
    Real wall = 0, dwall_dh = 0;
    Vec<D> averaged_gradient = Vec<D>::Zero();  // World::boundary_gradient, as compute_density caches it
    for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
      const Index k = w.boundary_neighbors.index[e];
      const Vec<D> xib = xi - b.x[k];
      const PairTerms p = pair_terms(kernel, xib.norm(), ci, b.h[k] == hi ? ci : kernel.radius(b.h[k]));
      wall += b.volume[k] * p.w_own;
      dwall_dh -= b.volume[k] * p.dh_term;
      own_wall[e] = p.own_factor;
      averaged_wall[e] = p.averaged_factor;
      averaged_gradient += (b.volume[k] * averaged_wall[e]) * xib;
    }
    w.boundary_gradient[i] = averaged_gradient;
    f.rho[i] = rho + w.rest_density * wall;
    drho_dh = (drho_dh + w.rest_density * dwall_dh) / hi;
    t->omega[i] = std::max(Real(1) - t->dh_drho[i] * drho_dh, kMinOmega);
  }
  update_near_spacing(w);
  w.density_s += std::chrono::duration<Real>(std::chrono::steady_clock::now() - start).count();
}

template <int D>
void add_grad_h_pressure_acceleration(World<D>& w, GradHTerms* terms) {
  GradHTerms& t = *terms;
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const PairFactor* own = w.fluid_own_factor.data();
  const PairFactor* other = w.fluid_other_factor.data();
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
  const PairFactor* own = w.fluid_own_factor.data();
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
