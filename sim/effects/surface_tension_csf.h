#pragma once
// Surface tension as a continuum surface force (Brackbill, Kothe & Zemach
// 1992; in SPH Morris 2000) for a free surface (scene: "effects":
// {"surface_tension": {"model": "csf", "sigma": ...}}): a force on the
// surface layer only, sigma kappa per area along the inward normal, so that a
// drop at rest carries Laplace's pressure sigma kappa and nothing in its bulk
// pulls. Akinci et al. 2013's cohesion pulls between every pair, the bulk
// included, which makes a resting drop an elastic lattice (docs/scene-format.md);
// this model is the one whose drops oscillate at Rayleigh's period.
//
// Per step, five passes over the fluid neighbours:
//   g_i = sum_j V_j gradW_ij + sum_b V_b gradW_ib  (the colour gradient, 1/m;
//         walls count as fluid, so a wall makes no surface); the surface is
//         |g_i| h_i > kSurfaceThreshold (+ kWallMargin beside a wall) with g_i
//         on the side of the fluid part (a particle pressed onto a wall gets a
//         wall term that overshoots and points g into the wall), nhat_i =
//         -g_i / |g_i| its outward normal
//   nhat_i averaged twice over the surface neighbours (weights V_j W_ij)
//   k_i = (D-1) sum_j w_ij (nhat_j - nhat_i).t_ij / sum_j w_ij |t_ij|^2
//         over surface neighbours j with nhat_j.nhat_i > 0, t_ij = (I - nhat_i
//         nhat_i^T)(x_j - x_i) the tangential offset, w_ij = W(r_ij): a
//         least-squares fit of the normal's turn along the surface
//   kappa_i = the fits averaged over the surface neighbours (V_j W_ij), moved
//         from the centres out to the fluid's face a particle radius r beyond
//         them: kappa / (1 + kappa r / (D - 1)), exact for a circle (sphere),
//         its denominator held at 1/2 or more where concave
//   a_i = -(2 sigma / rho0) kappa_i nhat_i |g_i|
// The 2: across a free surface the kernel sum falls from 1 to 1/2 (a half
// space's value at its face), not to 0 as across a two-phase interface; the
// outer row of a flat lattice face has 2 (m / rho0) |g| = 1.01 spacings of
// area per particle. rho0, not rho_i: a surface particle's density is
// deficient, its volume is not.
//
// sigma is the physical surface tension, N/m (2D: N). Not a pair force: the
// total force on a closed drop vanishes only as far as the discrete sum of
// kappa nhat over its surface does. Step limit (Brackbill et al.'s capillary
// wave, with the two sides' mean density rho0 / 2): dt <= sqrt(rho0 dx^3 /
// (4 pi sigma)), dx the particle spacing.
// Measured and its limits (low viscosity, violent starts): docs/scene-format.md.
//
// Variable h: every weight is the pair kernel of sim/kernels.h, the gradient
// the step's averaged pair gradient.

#include <memory>
#include <vector>

#include "sim/json_reader.h"
#include "sim/world.h"

namespace vslsph {

template <int D>
class SurfaceTensionCsf final : public Effect<D> {
 public:
  /// sigma: N/m (2D: N), > 0.
  explicit SurfaceTensionCsf(Real sigma) : sigma_(sigma) {}
  const char* name() const override { return "surface tension (continuum surface force)"; }
  const char* key() const override { return "surface_tension"; }
  /// Needs the step's densities, kernel gradient factors and boundary gradient (compute_density).
  void add_acceleration(World<D>& world) override;
  Real max_dt(const World<D>& world) const override;

  /// Of the last add_acceleration: the colour gradient g_i (1/m) and the
  /// curvature kappa_i (1/m; 0 off the surface), positive where convex.
  const VecArray<D>& colour_gradient() const { return gradient_; }
  const std::vector<Real>& curvature() const { return curvature_; }
  /// Whether particle i was on the surface in the last add_acceleration.
  bool on_surface(std::size_t i) const { return state_[i] != 0; }
  std::size_t heap_bytes() const override;

  /// |g_i| h_i above which a particle is on the surface (dimensionless): the
  /// outer row of a flat lattice face measures 1.01, the row below it 0.19.
  static constexpr Real kSurfaceThreshold = Real(0.5);
  /// The threshold's margin for a particle with wall neighbours, whose wall
  /// term only approximates the fluid it stands for: in the bottom corners of
  /// a resting pool (WCSPH, VSLSPH) the second row measured 0.535 with no free
  /// surface near. Raising the threshold everywhere to 0.6 instead dropped
  /// real surface particles at a relaxing square's corners, which then came
  /// apart (issue 13).
  static constexpr Real kWallMargin = Real(0.1);
  /// Passes that average the normals over the surface neighbours before the
  /// fit: on a lattice disc of radius 10 spacings the staircase made the
  /// fitted curvature 3-5 times 1/R without, 1-2.9 times with two (issue 13).
  static constexpr int kNormalSmoothingHops = 2;
  /// The least share of a fit's weighted squared offsets that must lie along
  /// the surface (a thread's or tip's neighbours lie along the normal).
  static constexpr Real kMinTangentialSpread = Real(0.3);

 private:
  void smooth_normals(const World<D>& world);

  Real sigma_;
  // Scratch, recomputed every step: never follows the particles.
  VecArray<D> gradient_, normal_, smoothed_;
  std::vector<char> state_;    ///< bulk or surface
  std::vector<char> has_fit_;  ///< a surface particle with a fit of its own (its neighbours not all along its normal)
  std::vector<Real> fitted_, curvature_;
};

/// Reads {"sigma": N/m (2D: N), > 0, required}.
template <int D>
std::unique_ptr<Effect<D>> make_surface_tension_csf(JsonObject& params);

}  // namespace vslsph
