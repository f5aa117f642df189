#pragma once
// Weakly compressible SPH (Becker & Teschner 2007): pressure from an equation
// of state, symmetric pressure force, CFL-adaptive step, symplectic Euler.
//
// Scene parameters ("solver": {"method": "wcsph", ...}):
//   eos              "tait" (default): p = B ((rho/rho0)^gamma - 1), B = rho0 c^2 / gamma
//                    "linear": p = k (rho/rho0 - 1), k = rho0 c^2
//   speed_of_sound   c, m/s; default 10 sqrt(2 |g| H), H the tallest fluid block's top above
//                    the domain floor (a Mach number of about 0.1, density error about 1%)
//   stiffness        B or k in Pa, instead of speed_of_sound (not both)
//   exponent         gamma for Tait, default 7
//   clamp_negative_pressure  true (default): p = max(p, -tension_limit), no tensile instability at the surface
//   tension_limit    Pa, >= 0, default 0: the largest tension (negative pressure) the clamp lets
//                    through: a bounded tension holds thin sheets together, where no clamp at all
//                    pulls the summation density's under-dense free surface in (docs/solvers.md, "Splash");
//                    or {"fraction": f}: f rho0 U^2 / 2 (tension_pressure_scale), the same pull relative
//                    to the flow's own pressures whatever the scene's size
//   tension_form     "uniform" (default): every particle below rest density may reach -tension_limit;
//                    "stretched": only as much tension as the particle's spacing shows stretching:
//                    its local spacing d (the mean distance of its two nearest fluid neighbours)
//                    against the rest spacing s = 2 r; none for d <= s, the limit from
//                    d >= (1 + tension_stretch) s, linear between. A particle at rest spacing whose
//                    density is low only because its kernel is cut off (a thin jet, a free surface)
//                    gets none (docs/solvers.md, "tension_form").
//   tension_stretch  > 0, default 1: with "stretched", the stretch d / s - 1 that gets the whole limit
//   boundary_pressure "akinci" (default) | "adami": the wall term (BoundaryPressure below)
//   density          "summation" (default) | "continuity"; density_diffusion {"model", "delta"}
//                    (needs "continuity" and "boundary_pressure": "adami"; sim/density_diffusion.h)
//   smoothing_length {"mode": "variable", ...}: VSLSPH's variable h under this solver
//                    (sim/smoothing_length/smoothing_length.h); default fixed h = h0
//
// Pressure acceleration (variable-h safe, averaged kernel gradient):
//   a_i -= sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) gradW_ij
//        + sum_b rho0 V_b p_i/rho_i^2 gradW_ib     (boundary: Akinci et al. 2012, Eq. 10)
// The boundary term is the one that matches the boundary part of the density
// sum, so that fluid-wall contact conserves energy; "pressure mirroring" (a
// factor 2) does not, and was measured to pump energy into a resting tank.

#include "sim/density_diffusion.h"
#include "sim/json_reader.h"
#include "sim/solver.h"

namespace vslsph {

/// An equation of state p(rho), shared by WCSPH and VSLSPH.
struct EquationOfState {
  enum class Kind { kTait, kLinear } kind = Kind::kTait;
  Real rest_density = 1000;  ///< kg/m^D
  Real stiffness = 0;        ///< B (Tait) or k (linear), Pa
  Real exponent = 7;         ///< Tait gamma
  Real speed_of_sound = 0;   ///< c, m/s (derived from stiffness when given)
  bool clamp_negative = true;
  Real tension_limit = 0;    ///< Pa: with clamp_negative, p >= -tension_limit
  /// "tension_form": where the tension limit applies (see above).
  enum class TensionForm { kUniform, kStretched } tension_form = TensionForm::kUniform;
  Real rest_spacing = 0;     ///< m, the scene's lattice spacing 2 r ("stretched" measures against it)
  Real tension_stretch = 1;  ///< "stretched": the stretch d / s - 1 from which the whole limit applies

  Real pressure(Real rho) const;
  /// The pressure of a particle of density rho and local spacing d = spacing_ratio x rest_spacing
  /// (World::near_spacing_m; infinite without a neighbour). "uniform": pressure(rho).
  /// "stretched": the tension is the lesser of the EOS's at rho and tension_limit times
  /// (spacing_ratio - 1) / tension_stretch, that factor clamped to [0, 1].
  Real pressure(Real rho, Real spacing_ratio) const;
  /// The clamp on a pressure p (Pa): max(p, -tension_limit) with clamp_negative, else p.
  /// The EOS and the Adami wall pressure both go through it.
  Real clamp(Real p) const;
  /// The inverse, rho(p) in kg/m^D (p > -stiffness for Tait).
  Real density(Real p) const;
  /// Reads eos, speed_of_sound | stiffness, exponent, clamp_negative_pressure, tension_limit,
  /// tension_form, tension_stretch.
  static EquationOfState read(JsonObject& params, const Scene& scene, const char* default_kind);
};

/// The fastest flow a scene can produce, m/s: the larger of sqrt(2 |g| H), H the
/// height of the highest fluid block or emitter above the domain's floor
/// measured against g (any axis), and the fastest initial block velocity or
/// emitter speed. 0 for a scene at rest without gravity.
Real reference_speed(const Scene& scene);

/// The default speed of sound of a scene, m/s: 10 reference_speed, at least 1 m/s.
Real default_speed_of_sound(const Scene& scene);

/// The pressure scale of {"tension_limit": {"fraction": f}}, Pa (2D: N/m): rho0 U^2 / 2, U =
/// reference_speed; rho0 g H for a column of height H released from rest. It grows with the scene
/// as its flow pressures do and does not depend on the speed of sound (docs/solvers.md, "Splash").
Real tension_pressure_scale(const Scene& scene);

/// Adds the symmetric pressure acceleration of pressures world.fluid.p to world.fluid.a.
/// Uses the gradient factors of the last compute_density: positions must not have moved since.
/// With `boundary_term` (one value per boundary particle, p_b / rho_b^2 in Pa m^(2D)/kg^2),
/// the wall term is Adami et al. 2012's, -sum_b rho0 V_b (p_i/rho_i^2 + p_b/rho_b^2) gradW_ib;
/// without, Akinci's single term (see above).
template <int D>
void add_pressure_acceleration(World<D>& world, const std::vector<Real>* boundary_term = nullptr);

/// world.fluid.p from world.fluid.rho by the EOS; with "tension_form": "stretched" also from each
/// particle's nearest fluid neighbour (World::near_spacing_m of the last density pass).
template <int D>
void compute_pressures(World<D>& world, const EquationOfState& eos);

/// The wall treatment of WCSPH and VSLSPH, scene key "boundary_pressure":
///   "akinci" (default)  the single term above: energy-conserving, pressure above hydrostatic
///                       within 2-4 particles of a wall (docs/solvers.md)
///   "adami"             Adami, Hu & Adams 2012 (J. Comput. Phys. 231:7057), Eq. 27: each wall
///                       particle takes the pressure extrapolated from the fluid around it,
///                       p_b = sum_f (p_f + rho_f g . (x_b - x_f)) W_bf / sum_f W_bf  (static wall),
///                       rho_b = rho(p_b) by the equation of state, and pushes with the two-sided
///                       term p_i/rho_i^2 + p_b/rho_b^2, as a fluid neighbour would.
enum class BoundaryPressure { kAkinci, kAdami };
BoundaryPressure read_boundary_pressure(JsonObject& params);

/// Adami et al. 2012, Eq. 27 for the static boundary: writes p_b / rho_b^2 per boundary
/// particle into *term (0 where no fluid is near). Serial, fixed order (reproducible).
template <int D>
void adami_boundary_term(const World<D>& world, const EquationOfState& eos, std::vector<Real>* term);

template <int D>
class Wcsph final : public Solver<D> {
 public:
  Wcsph(JsonObject& params, const Scene& scene);
  const char* name() const override { return "wcsph"; }
  StepReport step(World<D>& world, Real dt_limit_s) override;
  const EquationOfState& eos() const { return eos_; }
  std::size_t heap_bytes() const override { return vslsph::heap_bytes(boundary_term_) + density_.heap_bytes(); }

 private:
  EquationOfState eos_;
  BoundaryPressure boundary_pressure_ = BoundaryPressure::kAkinci;
  std::vector<Real> boundary_term_;  ///< p_b / rho_b^2 of the step ("adami")
  DensityIntegrator<D> density_;     ///< "density", "density_diffusion" (sim/density_diffusion.h)
};

}  // namespace vslsph
