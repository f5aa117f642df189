#include "sim/effects/surface_tension_csf.h"

#include <algorithm>
#include <cmath>

namespace vslsph {
namespace {
enum : char { kBulk = 0, kSurface = 1 };
}  // namespace

template <int D>
void SurfaceTensionCsf<D>::smooth_normals(const World<D>& w) {
  const FluidParticles<D>& f = w.fluid;
  const NeighborLists& nb = w.fluid_neighbors;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  smoothed_.resize(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (state_[i] == kBulk) {
      smoothed_[i] = Vec<D>::Zero();
      continue;
    }
    Vec<D> sum = (f.mass[i] / f.rho[i] * w.kernel.self_value(f.h[i])) * normal_[i];
    for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Index j = nb.index[e];
      if (state_[j] == kBulk || normal_[j].dot(normal_[i]) <= 0) continue;
      sum += (f.mass[j] / f.rho[j] * w.kernel.pair_value((f.x[i] - f.x[j]).norm(), f.h[i], f.h[j])) * normal_[j];
    }
    smoothed_[i] = sum.normalized();
  }
  normal_.swap(smoothed_);
}

template <int D>
void SurfaceTensionCsf<D>::add_acceleration(World<D>& w) {
  FluidParticles<D>& f = w.fluid;
  const Kernel<D>& kernel = w.kernel;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const FluidGradFactors factor = fluid_grad_factors(w);
  const NeighborLists& nb = w.fluid_neighbors;
  gradient_.resize(f.size());
  normal_.resize(f.size());
  state_.resize(f.size());
  has_fit_.resize(f.size());
  fitted_.resize(f.size());
  curvature_.resize(f.size());
  // The colour gradient, the surface and its raw outward normals. A particle
  // pressed against a wall can get a wall term larger than the fluid's
  // deficit, pointing g into the wall: that is no free surface.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<D> fluid = Vec<D>::Zero();
    for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Index j = nb.index[e];
      fluid += (f.mass[j] / f.rho[j] * factor[e]) * (f.x[i] - f.x[j]);
    }
    const Vec<D> g = fluid + w.boundary_gradient[i];  // zero without walls
    gradient_[i] = g;
    const bool beside_wall = w.boundary_neighbors.count(i) > 0;
    const bool surface = g.norm() * f.h[i] > kSurfaceThreshold + (beside_wall ? kWallMargin : 0) && g.dot(fluid) > 0;
    state_[i] = surface ? kSurface : kBulk;
    has_fit_[i] = 0;
    normal_[i] = surface ? Vec<D>(-g.normalized()) : Vec<D>::Zero();
    curvature_[i] = 0;
  }
  for (int hop = 0; hop < kNormalSmoothingHops; ++hop) smooth_normals(w);
  // The normal's turn along the surface, fitted per surface particle; a
  // particle whose surface neighbours lie mostly along its normal (a tip, a
  // thread) gets no fit of its own.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (state_[i] == kBulk) continue;
    const Vec<D> ni = normal_[i];
    Real turn = 0, tangential = 0, all = 0;
    for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Index j = nb.index[e];
      if (state_[j] == kBulk || normal_[j].dot(ni) <= 0) continue;
      const Vec<D> d = f.x[j] - f.x[i];
      const Vec<D> t = d - d.dot(ni) * ni;
      const Real wij = kernel.pair_value(d.norm(), f.h[i], f.h[j]);
      turn += wij * (normal_[j] - ni).dot(t);
      tangential += wij * t.squaredNorm();
      all += wij * d.squaredNorm();
    }
    has_fit_[i] = tangential > kMinTangentialSpread * all && tangential > 0;
    fitted_[i] = has_fit_[i] ? (D - 1) * turn / tangential : Real(0);
  }
  // The fits averaged over the surface neighbours, moved out to the fluid's
  // face a particle radius beyond the centres, and the force.
  const Real r = w.particle_radius;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (state_[i] == kBulk) continue;
    Real sum = 0, weight = 0;
    if (has_fit_[i]) {
      weight = f.mass[i] / f.rho[i] * kernel.self_value(f.h[i]);
      sum = weight * fitted_[i];
    }
    for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Index j = nb.index[e];
      if (!has_fit_[j] || normal_[j].dot(normal_[i]) <= 0) continue;
      const Real wij = f.mass[j] / f.rho[j] * kernel.pair_value((f.x[i] - f.x[j]).norm(), f.h[i], f.h[j]);
      sum += wij * fitted_[j];
      weight += wij;
    }
    if (weight <= 0) continue;
    const Real at_centres = sum / weight;
    // A sphere (circle) through the centres, of curvature k, has the parallel
    // surface r further out at k / (1 + k r / (D - 1)); for a concave k the
    // denominator is held at 1/2 or more (a hollow of radius below about 2 r
    // is not resolved), so the shift at most doubles a curvature.
    const Real kappa = at_centres / (1 + std::max(Real(-0.5), at_centres * r / (D - 1)));
    curvature_[i] = kappa;
    // -sigma kappa nhat 2 |g| / rho0 with nhat = -g / |g|.
    f.a[i] += (2 * sigma_ * kappa / w.rest_density) * gradient_[i];
  }
}

template <int D>
Real SurfaceTensionCsf<D>::max_dt(const World<D>& w) const {
  // Brackbill et al.'s limit with the mean density of the two sides, rho0 / 2 at a free surface.
  const Real dx = w.spacing();
  return std::sqrt(w.rest_density * dx * dx * dx / (4 * kPi * sigma_));
}

template <int D>
std::size_t SurfaceTensionCsf<D>::heap_bytes() const {
  return vslsph::heap_bytes(gradient_) + vslsph::heap_bytes(normal_) + vslsph::heap_bytes(smoothed_) +
         vslsph::heap_bytes(state_) + vslsph::heap_bytes(has_fit_) + vslsph::heap_bytes(fitted_) +
         vslsph::heap_bytes(curvature_);
}

template <int D>
std::unique_ptr<Effect<D>> make_surface_tension_csf(JsonObject& params) {
  return std::make_unique<SurfaceTensionCsf<D>>(params.required_positive("sigma"));
}

template class SurfaceTensionCsf<2>;
template class SurfaceTensionCsf<3>;
template std::unique_ptr<Effect<2>> make_surface_tension_csf<2>(JsonObject&);
template std::unique_ptr<Effect<3>> make_surface_tension_csf<3>(JsonObject&);

}  // namespace vslsph
