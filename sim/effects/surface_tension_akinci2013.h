#pragma once
// Surface tension and adhesion after Akinci, Akinci & Teschner 2013, "Versatile
// surface tension and adhesion for SPH fluids" (scene: "effects":
// {"surface_tension": {...}}), as in SPlisHSPlasH's SurfaceTension_Akinci2013.
//
// Per step, two passes over the fluid neighbours:
//   n_i = h_i sum_j m_j / rho_j gradW_ij                      (Eq. 5, the "normal")
//   a_i = sum_j K_ij [ -gamma m_j C_ij x_ij/|x_ij|           (Eq. 1, cohesion)
//                      -gamma (mbar_ij / m_i) (n_i - n_j) ]  (Eq. 6, curvature)
//       - beta sum_b rho0 V_b A_ib x_ib/|x_ib|               (Eq. 7, adhesion)
// with K_ij = 2 rho0 / (rho_i + rho_j) (Eq. 4), C the cohesion spline
// (Eq. 2), A the adhesion spline (Eq. 8).
//
// Variable h: C_ij is the average of C(r, h_i) and C(r, h_j) (and likewise
// A_ib, gradW_ij the pair gradient of sim/kernels.h), and Akinci's m_i in the
// curvature force is the pair mean mbar_ij = (m_i + m_j) / 2, so that every
// pair force m_i a_i(j) is exactly minus m_j a_j(i), also for unequal masses
// (for equal masses this is Akinci's force). 2D: the same splines with
// constants chosen so that their integrals over the disc of radius h equal
// the 3D ones over the ball (C: 25280 / (627 pi h^8), A: 0.0108333 / h^2.25).
//
// Units: as in the paper and SPlisHSPlasH, gamma multiplies both terms (the
// cohesion acceleration gamma m_j C is in m/s^2 for gamma in m^(D+1)/(kg s^2),
// the curvature one gamma |n| for gamma in m/s^2): gamma is a per-mass
// coefficient tuned at a given resolution, not the physical sigma in N/m.

#include <memory>
#include <vector>

#include "sim/json_reader.h"
#include "sim/world.h"

namespace vslsph {

/// Akinci et al. 2013, Eq. 2: the cohesion spline C(r, h) in 1/m^D (3D:
/// 32 / (pi h^9) times its polynomial); zero for r >= h.
template <int D>
Real akinci_cohesion_kernel(Real r, Real h);

/// Akinci et al. 2013, Eq. 8: the adhesion spline A(r, h) in 1/m^D (3D:
/// 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4) for h/2 < r < h); zero elsewhere.
template <int D>
Real akinci_adhesion_kernel(Real r, Real h);

template <int D>
class SurfaceTensionAkinci2013 final : public Effect<D> {
 public:
  /// gamma: surface tension coefficient (see the units note above), >= 0;
  /// beta: adhesion coefficient for the boundary, m^(D+1)/(kg s^2)-like as gamma's cohesion part, >= 0.
  SurfaceTensionAkinci2013(Real gamma, Real beta) : gamma_(gamma), beta_(beta) {}
  const char* name() const override { return "surface tension (Akinci et al. 2013)"; }
  const char* key() const override { return "surface_tension"; }
  /// Needs the step's densities and kernel gradient factors (compute_density).
  void add_acceleration(World<D>& world) override;

  /// The normals n_i of the last add_acceleration (dimensionless, Eq. 5).
  const VecArray<D>& normals() const { return normals_; }
  std::size_t heap_bytes() const override { return vslsph::heap_bytes(normals_); }

 private:
  Real gamma_, beta_;
  VecArray<D> normals_;  ///< scratch, recomputed every step: never follows the particles
};

/// n_i = h_i sum_j m_j / rho_j gradW_ij (Akinci et al. 2013, Eq. 5), dimensionless,
/// from the step's densities and kernel gradient factors. |n_i| / h_i is the
/// colour-field gradient: sum_i (m_i / rho_i) |n_i| / h_i estimates the surface
/// area (perimeter in 2D), m^(D-1).
template <int D>
void compute_akinci_normals(const World<D>& world, VecArray<D>* normals);

/// Reads {"gamma": > 0 (required), "beta": >= 0 (default 0: no adhesion)}.
template <int D>
std::unique_ptr<Effect<D>> make_surface_tension(JsonObject& params, const Scene& scene);

}  // namespace vslsph
