#pragma once
// Viscosity as an optional effect (scene: "effects": {"viscosity": {...}}).
//
// "standard": the Laplacian operator of Brookshaw 1985 / Morris et al. 1997
// as used by SPlisHSPlasH's Viscosity_Standard, made symmetric for variable h:
//   a_i += 2 (D + 2) nu sum_j m_j / rho_ij (v_ij . x_ij) / (|x_ij|^2 + 0.01 (2r)^2) gradW_ij
// with rho_ij = (rho_i + rho_j) / 2 and the averaged kernel gradient, so that
// pair forces are equal and opposite. Walls: the same with boundary particles
// at rest and nu_boundary (0 = free slip).

#include <memory>

#include "sim/json_reader.h"
#include "sim/world.h"

namespace vslsph {

template <int D>
class ViscosityStandard final : public Effect<D> {
 public:
  /// nu, nu_boundary: kinematic viscosities, m^2/s (water: 1e-6).
  ViscosityStandard(Real nu, Real nu_boundary) : nu_(nu), nu_boundary_(nu_boundary) {}
  const char* name() const override { return "viscosity (standard)"; }
  const char* key() const override { return "viscosity"; }
  /// Uses the kernel gradient factors of the step's compute_density.
  void add_acceleration(World<D>& world) override;
  /// Explicit diffusion limit dt <= 0.125 (2r)^2 / nu.
  Real max_dt(const World<D>& world) const override;

 private:
  Real nu_, nu_boundary_;
};

/// Reads {"model": "standard", "nu": m^2/s, "nu_boundary": m^2/s}, or
/// {"model": "xsph", "epsilon": [0, 1], "epsilon_boundary": [0, 1]}
/// (sim/effects/viscosity_xsph.h), or {"model": "weiler2018", "nu", "nu_boundary",
/// "tolerance": (0, 1), "max_iterations": >= 1} (sim/effects/viscosity_weiler2018.h).
template <int D>
std::unique_ptr<Effect<D>> make_viscosity(JsonObject& params, const Scene& scene);

}  // namespace vslsph
