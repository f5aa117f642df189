#include "sim/effects/vorticity_confinement_macklin2013.h"

#include <cmath>

namespace vslsph {
namespace {

template <int D>
Vec<3> lift(const Vec<D>& x) {
  Vec<3> y = Vec<3>::Zero();
  for (int d = 0; d < D; ++d) y[d] = x[d];
  return y;
}

}  // namespace

template <int D>
void compute_vorticity(const World<D>& w, std::vector<Vec<3>>* omega) {
  const FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  omega->resize(f.size());
  const FluidGradFactors factor = fluid_grad_factors(w);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<3> sum = Vec<3>::Zero();
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      // gradW_ij = F_ij x_ij.
      const Vec<3> grad = lift<D>(factor[e] * (f.x[i] - f.x[j]));
      sum += f.mass[j] * lift<D>(f.v[i] - f.v[j]).cross(grad);
    }
    (*omega)[i] = sum / f.rho[i];
  }
}

template <int D>
void VorticityConfinementMacklin2013<D>::add_acceleration(World<D>& w) {
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  compute_vorticity(w, &omega_);
  magnitude_.resize(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) magnitude_[i] = omega_[i].norm();
  const FluidGradFactors factor = fluid_grad_factors(w);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<D> eta = Vec<D>::Zero();
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      eta += (f.mass[j] * (magnitude_[j] - magnitude_[i]) * factor[e]) * (f.x[i] - f.x[j]);
    }
    eta /= f.rho[i];
    const Real norm = eta.norm();
    if (!(norm > Real(1e-6) * magnitude_[i] / f.h[i])) continue;
    const Vec<3> force = lift<D>(eta / norm).cross(omega_[i]);
    for (int d = 0; d < D; ++d) f.a[i][d] += epsilon_ * force[d];
  }
}

template <int D>
std::unique_ptr<Effect<D>> make_vorticity(JsonObject& params, const Scene&) {
  params.choice("model", "confinement", {"confinement"});
  return std::make_unique<VorticityConfinementMacklin2013<D>>(params.required_positive("epsilon"));
}

template class VorticityConfinementMacklin2013<2>;
template class VorticityConfinementMacklin2013<3>;
template void compute_vorticity<2>(const World<2>&, std::vector<Vec<3>>*);
template void compute_vorticity<3>(const World<3>&, std::vector<Vec<3>>*);
template std::unique_ptr<Effect<2>> make_vorticity<2>(JsonObject&, const Scene&);
template std::unique_ptr<Effect<3>> make_vorticity<3>(JsonObject&, const Scene&);

}  // namespace vslsph
