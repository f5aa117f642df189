#pragma once
// Vorticity confinement (Fedkiw, Stam & Jensen 2001, Eq. 9-11) in the SPH
// form of Macklin & Mueller 2013, "Position Based Fluids" (Eq. 15-16), as
// SPlisHSPlasH's VorticityConfinement (scene: "effects": {"vorticity":
// {"model": "confinement", "epsilon": ...}}): numerical dissipation smears
// vortices out; this force pushes fluid around each vortex core back inward.
//   omega_i = (1 / rho_i) sum_j m_j v_ij x gradW_ij           (curl of v, 1/s)
//   eta_i   = (1 / rho_i) sum_j m_j (|omega_j| - |omega_i|) gradW_ij   (grad |omega|, 1/(m s))
//   a_i    += epsilon (N_i x omega_i),  N_i = eta_i / |eta_i|
// with the averaged kernel gradient of variable h. In 2D omega is the scalar
// z-component and N x omega = (N_y omega, -N_x omega). epsilon is a velocity
// (m/s): the acceleration is epsilon |omega|. It is a body force, not a pair
// force: it does not conserve momentum (neither does the paper's).
// Particles with |eta| below 1e-6 |omega| / h get no force (no direction).

#include <memory>
#include <vector>

#include "sim/json_reader.h"
#include "sim/world.h"

namespace vslsph {

template <int D>
class VorticityConfinementMacklin2013 final : public Effect<D> {
 public:
  /// epsilon: confinement strength, m/s (> 0).
  explicit VorticityConfinementMacklin2013(Real epsilon) : epsilon_(epsilon) {}
  const char* name() const override { return "vorticity confinement (Macklin 2013)"; }
  const char* key() const override { return "vorticity"; }
  /// Uses the kernel gradient factors of the step's compute_density.
  void add_acceleration(World<D>& world) override;
  std::size_t heap_bytes() const override { return vslsph::heap_bytes(omega_) + vslsph::heap_bytes(magnitude_); }

 private:
  Real epsilon_;
  std::vector<Vec<3>> omega_;   ///< curl of v per particle (z only in 2D), 1/s
  std::vector<Real> magnitude_;  ///< |omega|, 1/s
};

/// The curl of v at every fluid particle (1/s; in 2D the z-component in [2]),
/// by the difference formula above; for tests and enstrophy probes.
template <int D>
void compute_vorticity(const World<D>& world, std::vector<Vec<3>>* omega);

/// Reads {"model": "confinement", "epsilon": m/s (required, > 0)}.
template <int D>
std::unique_ptr<Effect<D>> make_vorticity(JsonObject& params, const Scene& scene);

}  // namespace vslsph
