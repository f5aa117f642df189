#include "sim/effects/viscosity_standard.h"

#include <cmath>

namespace vslsph {

template <int D>
void ViscosityStandard<D>::add_acceleration(World<D>& w) {
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const Real eps = Real(0.01) * w.spacing() * w.spacing();
  const Real c = Real(2 * (D + 2));
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<D> ai = Vec<D>::Zero();
    for (const Index* it = w.fluid_neighbors.begin(i); it != w.fluid_neighbors.end(i); ++it) {
      const Index j = *it;
      const Vec<D> xij = f.x[i] - f.x[j];
      const Real r2 = xij.squaredNorm();
      const Vec<D> grad = w.kernel.pair_gradient(xij, std::sqrt(r2), f.h[i], f.h[j]);
      const Real rho_ij = Real(0.5) * (f.rho[i] + f.rho[j]);
      ai += (f.mass[j] / rho_ij) * ((f.v[i] - f.v[j]).dot(xij) / (r2 + eps)) * grad;
    }
    ai *= c * nu_;
    if (nu_boundary_ > 0) {
      Vec<D> ab = Vec<D>::Zero();
      for (const Index* it = w.boundary_neighbors.begin(i); it != w.boundary_neighbors.end(i); ++it) {
        const Index k = *it;
        const Vec<D> xik = f.x[i] - b.x[k];
        const Real r2 = xik.squaredNorm();
        const Vec<D> grad = w.kernel.pair_gradient(xik, std::sqrt(r2), f.h[i], b.h[k]);
        ab += (w.rest_density * b.volume[k] / f.rho[i]) * (f.v[i].dot(xik) / (r2 + eps)) * grad;
      }
      ai += c * nu_boundary_ * ab;
    }
    f.a[i] += ai;
  }
}

template <int D>
Real ViscosityStandard<D>::max_dt(const World<D>& w) const {
  const Real nu = std::max(nu_, nu_boundary_);
  if (nu <= 0) return std::numeric_limits<Real>::infinity();
  return Real(0.125) * w.spacing() * w.spacing() / nu;
}

template <int D>
std::unique_ptr<Effect<D>> make_viscosity(JsonObject& params, const Scene&) {
  params.choice("model", "standard", {"standard"});
  const Real nu = params.positive("nu", 1e-6, true);
  const Real nu_boundary = params.positive("nu_boundary", 0, true);
  return std::make_unique<ViscosityStandard<D>>(nu, nu_boundary);
}

template class ViscosityStandard<2>;
template class ViscosityStandard<3>;
template std::unique_ptr<Effect<2>> make_viscosity<2>(JsonObject&, const Scene&);
template std::unique_ptr<Effect<3>> make_viscosity<3>(JsonObject&, const Scene&);

}  // namespace vslsph
