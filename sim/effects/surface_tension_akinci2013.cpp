#include "sim/effects/surface_tension_akinci2013.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/effects/surface_tension_csf.h"

namespace vslsph {

template <int D>
Real akinci_cohesion_kernel(Real r, Real h) {
  if (r <= 0 || r >= h) return 0;
  const Real h3 = h * h * h, h6 = h3 * h3;
  const Real norm = D == 3 ? Real(32) / (kPi * h6 * h3) : Real(25280) / (Real(627) * kPi * h6 * h * h);
  const Real f = (h - r) * (h - r) * (h - r) * r * r * r;
  return norm * (2 * r > h ? f : 2 * f - h6 / 64);
}

template <int D>
Real akinci_adhesion_kernel(Real r, Real h) {
  if (2 * r <= h || r >= h) return 0;
  const Real norm = D == 3 ? Real(0.007) / std::pow(h, Real(3.25)) : Real(0.013 / 1.2) / std::pow(h, Real(2.25));
  return norm * std::pow(std::max(Real(0), -4 * r * r / h + 6 * r - 2 * h), Real(0.25));
}

namespace {
/// The pair average of a kernel over h_i and h_j in a fixed order (bitwise symmetric).
template <typename K>
Real pair_average(K kernel, Real r, Real hi, Real hj) {
  if (hi == hj) return kernel(r, hi);
  const auto [a, b] = std::minmax(hi, hj);
  return Real(0.5) * (kernel(r, a) + kernel(r, b));
}
}  // namespace

template <int D>
void compute_akinci_normals(const World<D>& w, VecArray<D>* normals) {
  const FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  normals->resize(f.size());
  Vec<D>* out = normals->data();
  const FluidGradFactors factor = fluid_grad_factors(w);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<D> sum = Vec<D>::Zero();
    const Vec<D> xi = f.x[i];
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      sum += (f.mass[j] / f.rho[j] * factor[e]) * (xi - f.x[j]);
    }
    out[i] = f.h[i] * sum;
  }
}

template <int D>
void SurfaceTensionAkinci2013<D>::add_acceleration(World<D>& w) {
  compute_akinci_normals(w, &normals_);
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  const Vec<D>* normal = normals_.data();
  const Real rho0 = w.rest_density;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec<D> xi = f.x[i], ni = normal[i];
    const Real hi = f.h[i], mi = f.mass[i], tiny = Real(1e-9) * hi;
    Vec<D> ai = Vec<D>::Zero();
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      const Vec<D> xij = xi - f.x[j];
      const Real r = xij.norm();
      const Real k_ij = 2 * rho0 / (f.rho[i] + f.rho[j]);
      Vec<D> pair = Real(-0.5) * (mi + f.mass[j]) / mi * (ni - normal[j]);
      if (r > tiny) pair -= (f.mass[j] * pair_average(akinci_cohesion_kernel<D>, r, hi, f.h[j]) / r) * xij;
      ai += k_ij * pair;
    }
    ai *= gamma_;
    if (beta_ > 0) {
      Vec<D> adhesion = Vec<D>::Zero();
      for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
        const Index k = w.boundary_neighbors.index[e];
        const Vec<D> xik = xi - b.x[k];
        const Real r = xik.norm();
        if (r <= tiny) continue;
        adhesion += (rho0 * b.volume[k] * pair_average(akinci_adhesion_kernel<D>, r, hi, b.h[k]) / r) * xik;
      }
      ai -= beta_ * adhesion;
    }
    f.a[i] += ai;
  }
}

template <int D>
std::unique_ptr<Effect<D>> make_surface_tension(JsonObject& params, const Scene&) {
  const std::string model = params.choice("model", "akinci2013", {"akinci2013", "csf"});
  if (model == "csf") return make_surface_tension_csf<D>(params);
  const Real gamma = params.required_positive("gamma");
  const Real beta = params.positive("beta", 0, true);
  return std::make_unique<SurfaceTensionAkinci2013<D>>(gamma, beta);
}

template Real akinci_cohesion_kernel<2>(Real, Real);
template Real akinci_cohesion_kernel<3>(Real, Real);
template Real akinci_adhesion_kernel<2>(Real, Real);
template Real akinci_adhesion_kernel<3>(Real, Real);
template void compute_akinci_normals<2>(const World<2>&, VecArray<2>*);
template void compute_akinci_normals<3>(const World<3>&, VecArray<3>*);
template class SurfaceTensionAkinci2013<2>;
template class SurfaceTensionAkinci2013<3>;
template std::unique_ptr<Effect<2>> make_surface_tension<2>(JsonObject&, const Scene&);
template std::unique_ptr<Effect<3>> make_surface_tension<3>(JsonObject&, const Scene&);

}  // namespace vslsph
