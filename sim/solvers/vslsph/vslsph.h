#pragma once
// VSLSPH: SPH with a variable smoothing length updated without iteration
// (Li, Li, Meng, Zhu & Zhang 2023, "An efficient non-iterative smoothed
// particle hydrodynamics fluid simulation method with variable smoothing
// length", Algorithm 2). One step:
//   1. h_i from the last density by Eq. 16 (sim/smoothing_length/, the policy
//      every solver can run; VSLSPH always runs it);
//   2. neighbours with |x_i - x_j| < max(h_i, h_j);
//   3. density with the averaged kernel (Eq. 2 with W_ij of Eq. 17);
//   4. pressure from the equation of state, P = k (rho/rho0 - 1) by default,
//      and a pair-symmetric pressure force with the averaged kernel gradient
//      gradW_ij = (gradW(x_ij, h_i) + gradW(x_ij, h_j)) / 2 of Eq. 17, so that
//      f_ij = -f_ji exactly. Two prefactors ("pressure_force"):
//        "symmetric"            f_i = -m_i sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) gradW_ij
//        "eq17"                 f_i = -V_i sum_j V_j (P_i + P_j) gradW_ij,  V = m / rho
//      Eq. 17's V_i V_j (P_i + P_j) gives a splash particle (rho_i << rho_j) an
//      acceleration rho_j / rho_i times the symmetric form's next to pressurised
//      fluid, and growing h lowers rho_i further (the self term): measured on the
//      2D dam break (r = 1 cm) kinetic energy at 1.96 s of 2392 J/m with "eq17"
//      against 761 with "symmetric" and 594 for WCSPH (docs/solvers.md).
//      The default, "grad_h", gathers the density with each particle's own h
//      and adds the grad-h terms Omega_i, so that the force follows from the
//      Lagrangian with h tied to rho by Eq. 16 (sim/solvers/vslsph/grad_h.h).
//      Measured on the same dam break: 564 J/m at 1.96 s (WCSPH 569,
//      "symmetric" 797), neighbour-count variance 5.47 (WCSPH 6.74, "symmetric"
//      6.47); on the 59k 3D dam break about 1.05x the step time of
//      "symmetric" and half its mean compression (docs/solvers.md).
//      Walls: Akinci's term -m_i rho0 sum_b V_b P_i/rho_i^2 gradW_ib;
//   5. non-pressure forces of the scene's effects, CFL step, symplectic Euler.
//
// Eq. 18 (viscosity mu V_i sum_j V_j (v_j - v_i) lap W_ij) is not applied by
// the solver: the Laplacian of a bell-shaped kernel is negative near the
// centre, so close pairs would gain relative velocity (anti-viscosity). The
// scene's "effects": {"viscosity": ...} supplies the usual remedy, the
// Brookshaw/Morris form, which is symmetric with the same averaged kernel
// gradient (sim/effects/viscosity_standard.h).
//
// Scene parameters ("solver": {"method": "vslsph", ...}):
//   eos, speed_of_sound | stiffness, exponent, clamp_negative_pressure, tension_limit, tension_form
//                   as WCSPH (sim/solvers/wcsph/wcsph.h), but eos defaults to "linear" (the paper's)
//   h_update, h_density, h_min_factor, h_max_factor
//                   the h update (sim/smoothing_length/smoothing_length.h): the reading of Eq. 16
//                   ("reference"), the density it reads ("predicted", with the grad-h form the
//                   own-h gather density advanced by the continuity equation) and the bounds of
//                   h / h0 (1.0, 1.5)
//   pressure_force  "grad_h" (default) | "symmetric" | "eq17": the pair pressure force (step 4)
//   boundary_pressure "akinci" (default) | "adami": the wall term, as WCSPH's ("adami" needs "symmetric")
//   density, density_diffusion  as WCSPH's (sim/density_diffusion.h; "continuity" needs "symmetric" or "eq17";
//                   diffusion needs "adami", so "symmetric")

#include <vector>

#include "sim/density_diffusion.h"
#include "sim/json_reader.h"
#include "sim/solver.h"
#include "sim/solvers/vslsph/grad_h.h"
#include "sim/smoothing_length/smoothing_length.h"
#include "sim/solvers/wcsph/wcsph.h"

namespace vslsph {

/// Adds the Eq. 17 pressure acceleration of world.fluid.p (and the Akinci wall
/// term) to world.fluid.a. Uses the gradient factors of the last compute_density:
/// positions and h must not have changed since. Exposed for the momentum test.
template <int D>
void add_eq17_pressure_acceleration(World<D>& world);

template <int D>
class Vslsph final : public Solver<D> {
 public:
  Vslsph(JsonObject& params, const Scene& scene);
  /// For tests: a solver with explicit settings.
  Vslsph(const EquationOfState& eos, HUpdateRule rule, const HBounds& bounds, bool predicted_density = true,
         bool grad_h_force = false)
      : eos_(eos), force_(grad_h_force ? PressureForce::kGradH : PressureForce::kSymmetric) {
    this->variable_h_.emplace(rule, bounds, predicted_density);
  }

  const char* name() const override { return "vslsph"; }
  StepReport step(World<D>& world, Real dt_limit_s) override;

  /// Step 1 of Algorithm 2 alone: h_i from the densities in world.fluid.rho.
  void update_smoothing_lengths(World<D>& world);

  const EquationOfState& eos() const { return eos_; }
  HUpdateRule rule() const { return this->variable_h_->rule(); }
  const HBounds& bounds() const { return this->variable_h_->bounds(); }
  const HClampStats& clamp_stats() const { return this->variable_h_->clamp_stats(); }
  std::size_t heap_bytes() const override {
    return grad_h_.heap_bytes() + vslsph::heap_bytes(boundary_term_) + density_.heap_bytes();
  }

 private:
  EquationOfState eos_;
  enum class PressureForce { kSymmetric, kEq17, kGradH };
  PressureForce force_ = PressureForce::kSymmetric;  ///< "pressure_force"
  GradHTerms grad_h_;  ///< the grad-h form's per-step terms
  BoundaryPressure boundary_pressure_ = BoundaryPressure::kAkinci;  ///< "boundary_pressure" (wcsph.h)
  std::vector<Real> boundary_term_;  ///< p_b / rho_b^2 of the step ("adami")
  /// "density", "density_diffusion" (sim/density_diffusion.h). With "continuity" the
  /// density Eq. 16 reads is the integrated one (already at the new positions).
  DensityIntegrator<D> density_;
};

}  // namespace vslsph
