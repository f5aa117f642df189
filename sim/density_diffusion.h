#pragma once
// Continuity-equation density with an optional density-diffusion term, for
// the weakly compressible solvers (WCSPH, VSLSPH). Scene keys in "solver":
//   "density": "summation" (default) | "continuity"
//   "density_diffusion": {"model": "molteni" | "fourtakas", "delta": 0.1}
//       (needs "continuity" and "boundary_pressure": "adami")
//
// Continuity (Monaghan 1992), with the variable-h pair gradient of Li et al.
// 2023, Eq. 17 (averaged kernels) and Akinci's static wall:
//   Drho_i/Dt = sum_j m_j (v_i - v_j) . gradW_ij + rho0 sum_b V_b v_i . gradW_ib + D_i
// Density diffusion (delta-SPH, Molteni & Colagrossi 2009, Eq. 9; Antuono et al. 2010):
//   D_i = delta h_ij c0 sum_j V_j psi_ij . gradW_ij,  psi_ij = 2 (rho_j - rho_i) x_ji / |x_ji|^2
// with h_ij the kernel's smoothing length (half the support here: (h_i + h_j) / 4)
// and V_j = m_j / rho_j. Fourtakas et al. 2019 (Comput. Fluids 190:346, Eq. 11-13)
// diffuses only the dynamic part: rho_j - rho_i is replaced by
//   rho_j - rho_i - rho^H_ji,  rho^H_ji = rho0 g . (x_j - x_i) / c0^2,
// the hydrostatic density difference (g the gravity vector), linearised (exact for the linear equation of
// state) so that the pair term stays exactly antisymmetric: then, with symmetric
// V_i V_j, h_ij and gradient factor, sum_i V_i D_i = 0 to round-off (mass, the
// volume integral of density, is conserved; particle masses are never changed).
// Without it a resting column loses its hydrostatic density profile at the
// rate delta h c0 / L^2 (Molteni's term smooths it away).
// Walls take no part in the diffusion (boundary particles carry no density).
// Why diffusion needs Adami's walls: Akinci's single wall term holds the fluid
// up only with the first layer's pressure well above hydrostatic (+72-77 % at
// the floor of a resting column, summation density); the diffusion drains that
// excess into the layers above, and the first layer sinks until the safety net
// puts it on the wall faces every step (a resting 2D tank: 141540 such moves in
// 2 s, none with Adami's walls; the 3D ruins flood: hundreds of particles on
// the floor face, piling up to 5-8 rho0 at the foot of a wall while their
// integrated density reads 1.03-1.13 rho0, until the guard stops the run at
// 0.75-0.85 s). Adami's wall pressure is extrapolated from the fluid, so
// hydrostatic fluid pressure holds the fluid up.

#include <optional>
#include <vector>

#include "sim/json_reader.h"
#include "sim/world.h"

namespace vslsph {

struct DensityDiffusion {
  enum class Model { kMolteni, kFourtakas } model = Model::kFourtakas;
  Real delta = Real(0.1);  ///< dimensionless; 0.1 is the value of both papers
};

/// How a weakly compressible solver gets its density: "density" and "density_diffusion".
struct DensityScheme {
  bool continuity = false;
  std::optional<DensityDiffusion> diffusion;
  /// Reads the two keys from the solver block; throws InputError naming the field.
  /// `adami_walls`: the solver's "boundary_pressure" is "adami" (diffusion needs it).
  static DensityScheme read(JsonObject& params, bool adami_walls);
};

/// D_i of the model above, kg/(m^D s), added to *rate (one per fluid particle).
/// Uses the fluid pair factors of the last density pass (fluid_grad_factors; positions and h unchanged since).
/// c0 is the speed of sound, m/s.
template <int D>
void add_density_diffusion(const World<D>& world, const DensityDiffusion& diffusion, Real speed_of_sound,
                           std::vector<Real>* rate);

/// Drho_i/Dt of the continuity equation above with the velocities `v` (m/s; the
/// step's new velocities, so that density and positions move together), plus the
/// diffusion when given, kg/(m^D s).
template <int D>
void continuity_rate(const World<D>& world, const VecArray<D>& v, const DensityDiffusion* diffusion,
                     Real speed_of_sound, std::vector<Real>* rate);

/// One weakly compressible density update of a step, shared by WCSPH and VSLSPH.
/// With "summation" it does nothing (compute_density's result stands). With
/// "continuity": save() before compute_density keeps the integrated densities,
/// restore() after it puts them back (the gradient factors stay), and
/// advance(dt) after the accelerations integrates rho_i += dt Drho_i/Dt with
/// v_i + dt a_i. The state is world.fluid.rho itself, so it follows the
/// particles through sorting, removal, emitters and checkpoints.
template <int D>
class DensityIntegrator {
 public:
  explicit DensityIntegrator(const DensityScheme& scheme = {}) : scheme_(scheme) {}
  const DensityScheme& scheme() const { return scheme_; }
  void save(const World<D>& world);
  void restore(World<D>& world);
  void advance(World<D>& world, Real dt_s, Real speed_of_sound);
  std::size_t heap_bytes() const { return vslsph::heap_bytes(saved_) + vslsph::heap_bytes(rate_) + vslsph::heap_bytes(v_new_); }

 private:
  DensityScheme scheme_;
  std::vector<Real> saved_, rate_;
  VecArray<D> v_new_;
};

}  // namespace vslsph
