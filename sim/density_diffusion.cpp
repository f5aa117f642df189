#include "sim/density_diffusion.h"

#include <algorithm>

#include "sim/sph_ops.h"

namespace vslsph {

DensityScheme DensityScheme::read(JsonObject& params, bool adami_walls) {
  DensityScheme s;
  s.continuity = params.choice("density", "summation", {"summation", "continuity"}) == "continuity";
  if (params.has("density_diffusion")) {
    JsonObject o = params.object("density_diffusion");
    if (!s.continuity)
      params.fail("density_diffusion",
                  "needs \"density\": \"continuity\" (a summation density has no rate to diffuse)");
    if (!adami_walls)
      params.fail("density_diffusion",
                  "needs \"boundary_pressure\": \"adami\" (VSLSPH: with \"pressure_force\": \"symmetric\"), "
                  "not the default \"akinci\": with Akinci's wall term the diffusion drains the density the "
                  "first layer needs to hold the fluid up, and it sinks onto the walls (docs/solvers.md, "
                  "\"Density diffusion\")");
    DensityDiffusion d;
    d.model = o.choice("model", "fourtakas", {"molteni", "fourtakas"}) == "molteni"
                  ? DensityDiffusion::Model::kMolteni
                  : DensityDiffusion::Model::kFourtakas;
    d.delta = o.positive("delta", d.delta);
    if (d.delta > 1) o.fail("delta", "expected a number in (0, 1] (0.1 is usual)");
    o.finish();
    s.diffusion = d;
  }
  return s;
}

template <int D>
void add_density_diffusion(const World<D>& w, const DensityDiffusion& diffusion, Real c0, std::vector<Real>* rate) {
  const FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const bool fourtakas = diffusion.model == DensityDiffusion::Model::kFourtakas;
  const Real hydro = w.rest_density / (c0 * c0);  // rho^H_ji = hydro * g . (x_j - x_i)
  const FluidGradFactors factor = fluid_grad_factors(w);
  const NeighborLists& nb = w.fluid_neighbors;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Real sum = 0;
    for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Index j = nb.index[e];
      Real drho = f.rho[j] - f.rho[i];
      if (fourtakas) drho -= hydro * w.gravity.dot(f.x[j] - f.x[i]);
      // psi_ij . gradW_ij = 2 drho x_ji . (F x_ij) / r^2 = -2 drho F; h_ij = (h_i + h_j) / 4.
      sum += (f.mass[j] / f.rho[j]) * (f.h[i] + f.h[j]) * drho * factor[e];
    }
    (*rate)[std::size_t(i)] += -Real(0.5) * diffusion.delta * c0 * sum;
  }
}

template <int D>
void continuity_rate(const World<D>& w, const VecArray<D>& v, const DensityDiffusion* diffusion, Real c0,
                     std::vector<Real>* rate) {
  const FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  rate->assign(f.size(), Real(0));
  const FluidGradFactors factor = fluid_grad_factors(w);
  const NeighborLists& nb = w.fluid_neighbors;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec<D> xi = f.x[i];
    Real div = 0;
    for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Index j = nb.index[e];
      div += f.mass[j] * factor[e] * (v[i] - v[j]).dot(xi - f.x[j]);
    }
    div += w.rest_density * v[i].dot(boundary_volume_gradient(w, std::size_t(i)));
    (*rate)[std::size_t(i)] = div;
  }
  if (diffusion) add_density_diffusion(w, *diffusion, c0, rate);
}

template <int D>
void DensityIntegrator<D>::save(const World<D>& w) {
  if (scheme_.continuity) saved_ = w.fluid.rho;
}

template <int D>
void DensityIntegrator<D>::restore(World<D>& w) {
  if (scheme_.continuity) w.fluid.rho.swap(saved_);
}

template <int D>
void DensityIntegrator<D>::advance(World<D>& w, Real dt, Real c0) {
  if (!scheme_.continuity) return;
  FluidParticles<D>& f = w.fluid;
  v_new_.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) v_new_[i] = f.v[i] + dt * f.a[i];
  continuity_rate(w, v_new_, scheme_.diffusion ? &*scheme_.diffusion : nullptr, c0, &rate_);
  for (std::size_t i = 0; i < f.size(); ++i) f.rho[i] += dt * rate_[i];
}

template void add_density_diffusion<2>(const World<2>&, const DensityDiffusion&, Real, std::vector<Real>*);
template void add_density_diffusion<3>(const World<3>&, const DensityDiffusion&, Real, std::vector<Real>*);
template void continuity_rate<2>(const World<2>&, const VecArray<2>&, const DensityDiffusion*, Real,
                                 std::vector<Real>*);
template void continuity_rate<3>(const World<3>&, const VecArray<3>&, const DensityDiffusion*, Real,
                                 std::vector<Real>*);
template class DensityIntegrator<2>;
template class DensityIntegrator<3>;

}  // namespace vslsph
