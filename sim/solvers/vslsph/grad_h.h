#pragma once
// The energy-consistent pressure force of variable-h SPH ("pressure_force":
// "grad_h"), derived from the Lagrangian with the "grad-h" terms of Springel &
// Hernquist 2002 (MNRAS 333:649, Eq. 7-8) and Price 2012 (J. Comput. Phys.
// 231:759, Eq. 106-113), with VSLSPH's Eq. 16 as the h-density relation in
// place of the usual h proportional to rho^(-1/D).
//
// The averaged kernel of Eq. 17 makes rho_i depend on every neighbour's h_j, so
// a change of h_j moves rho_i and P_i with no motion: work that no force pays
// for. That is where VSLSPH's splash energy comes from (docs/solvers.md). This
// form gathers each density with the particle's own h instead:
//   rho_i   = m_i W(0, h_i) + sum_j m_j W(r_ij, h_i) + rho0 sum_b V_b W(r_ib, h_i)
//   Omega_i = 1 - (dh_i/drho_i) (drho_i/dh_i),
//             drho_i/dh_i = sum_j m_j dW(r_ij, h_i)/dh (self and walls included),
//             dW/dh = -(D W + r dW/dr) / h
//   a_i     = -sum_j m_j [P_i / (Omega_i rho_i^2) gradW(x_ij, h_i)
//                        + P_j / (Omega_j rho_j^2) gradW(x_ij, h_j)]
//             - rho0 P_i / (Omega_i rho_i^2) sum_b V_b gradW(x_ib, h_i)
// Pair forces are still exactly opposite (the bracket is symmetric in i, j and
// gradW is odd), and the pairs are those of d < max(h_i, h_j): gradW(x_ij, h_i)
// vanishes beyond h_i. dh/drho is the slope of the h update (h_update.h): for
// the reference reading -h0/(D rho0), zero where h is clamped, so that in the
// bulk at h = h0 the form is plain fixed-h SPH.
//
// Not exact: VSLSPH sets h from the density predicted for the new positions
// instead of solving h = h(rho) (no iteration), so h and rho agree only to the
// step's prediction error. Omega is bounded below by kMinOmega, so that a
// particle whose density falls steeply with h cannot get an unbounded force.

#include <vector>

#include "sim/world.h"

namespace vslsph {

/// Per-step quantities of the grad-h form, kept by the solver.
struct GradHTerms {
  std::vector<Real> dh_drho;        ///< slope of the h update per fluid particle, m^(D+1)/kg (0 if clamped)
  std::vector<Real> omega;          ///< Omega_i, dimensionless
  // The fluid pairs' own-h and other-h factors are World::fluid_own_factor and fluid_other_factor.
  std::vector<PairFactor> boundary_factor;  ///< per boundary pair entry: (dW(r, h_i)/dr) / r
  std::vector<Real> coefficient;    ///< P_i / (Omega_i rho_i^2) of the force pass, m^(D+2)/(kg s^2)

  std::size_t heap_bytes() const {
    return vslsph::heap_bytes(dh_drho) + vslsph::heap_bytes(omega) + vslsph::heap_bytes(boundary_factor) +
           vslsph::heap_bytes(coefficient);
  }
};

/// Lower bound of Omega_i (see the header comment).
inline constexpr Real kMinOmega = Real(0.2);

/// Gathers rho_i with each particle's own h into world.fluid.rho and fills
/// terms->omega, world.fluid_own_factor, world.fluid_other_factor and
/// terms->boundary_factor. Also fills world.boundary_grad_factor and
/// world.boundary_gradient with the averaged-kernel values of Eq. 17, as
/// compute_density does, and marks the fluid pairs' averaged factors derived
/// (fluid_grad_factors), which the effects (viscosity, surface tension) read:
/// one pass instead of two. Adds its wall time to world.density_s.
/// terms->dh_drho must be sized to the fluid.
template <int D>
void compute_gather_density(World<D>& world, GradHTerms* terms);

/// Adds the grad-h pressure acceleration of world.fluid.p to world.fluid.a
/// (the form above, walls included). Needs the terms of the last
/// compute_gather_density (positions and h unchanged since).
template <int D>
void add_grad_h_pressure_acceleration(World<D>& world, GradHTerms* terms);

/// rho_h_i = rho_i + dt drho_i/dt with the step's new velocities v + dt a (m/s),
/// drho_i/dt = (1 / Omega_i) [sum_j m_j (v_i - v_j) . gradW(x_ij, h_i) + rho0 sum_b V_b v_i . gradW(x_ib, h_i)]:
/// the gathered density advanced to the new positions, which Eq. 16 reads next step (kg/m^D).
template <int D>
void predict_gather_density(const World<D>& world, const GradHTerms& terms, Real dt, Real* rho_h);

}  // namespace vslsph
