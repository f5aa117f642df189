#include "sim/effects/viscosity_standard.h"

#include <cmath>
#include <limits>

#include "sim/effects/viscosity_weiler2018.h"
#include "sim/effects/viscosity_xsph.h"

namespace vslsph {

template <int D>
void ViscosityStandard<D>::add_acceleration(World<D>& w) {
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const Real eps = Real(0.01) * w.spacing() * w.spacing();
  const Real c = Real(2 * (D + 2));
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const FluidGradFactors fluid_factor = fluid_grad_factors(w);
  const PairFactor* boundary_factor = w.boundary_grad_factor.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<D> ai = Vec<D>::Zero();
    const Vec<D> xi = f.x[i], vi = f.v[i];
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      const Vec<D> xij = xi - f.x[j];
      const Real rho_ij = Real(0.5) * (f.rho[i] + f.rho[j]);
      // gradW_ij = factor * x_ij, so the pair term is a multiple of x_ij (one division per pair).
      ai += ((f.mass[j] * (vi - f.v[j]).dot(xij) * fluid_factor[e]) / (rho_ij * (xij.squaredNorm() + eps))) * xij;
    }
    ai *= c * nu_;
    if (nu_boundary_ > 0) {
      Vec<D> ab = Vec<D>::Zero();
      for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
        const Index k = w.boundary_neighbors.index[e];
        const Vec<D> xik = xi - b.x[k];
        ab += ((w.rest_density * b.volume[k] / f.rho[i]) * (vi.dot(xik) / (xik.squaredNorm() + eps)) *
               boundary_factor[e]) * xik;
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
  const std::string model = params.choice("model", "standard", {"standard", "xsph", "weiler2018"});
  if (model == "xsph") {
    const Real epsilon = params.positive("epsilon", 0.05, true);
    const Real epsilon_boundary = params.positive("epsilon_boundary", 0, true);
    if (epsilon > 1) params.fail("epsilon", "expected a smoothing factor in [0, 1]");
    if (epsilon_boundary > 1) params.fail("epsilon_boundary", "expected a smoothing factor in [0, 1]");
    return std::make_unique<ViscosityXsph<D>>(epsilon, epsilon_boundary);
  }
  const Real nu = params.positive("nu", 1e-6, true);
  const Real nu_boundary = params.positive("nu_boundary", 0, true);
  if (model == "weiler2018") {
    const Real tolerance = params.positive("tolerance", 1e-3);
    if (tolerance >= 1) params.fail("tolerance", "expected a relative residual in (0, 1)");
    const int max_iterations = int(params.integer("max_iterations", 100, 1, 100000));
    return std::make_unique<ViscosityWeiler2018<D>>(nu, nu_boundary, tolerance, max_iterations);
  }
  return std::make_unique<ViscosityStandard<D>>(nu, nu_boundary);
}

template class ViscosityStandard<2>;
template class ViscosityStandard<3>;
template std::unique_ptr<Effect<2>> make_viscosity<2>(JsonObject&, const Scene&);
template std::unique_ptr<Effect<3>> make_viscosity<3>(JsonObject&, const Scene&);

}  // namespace vslsph
