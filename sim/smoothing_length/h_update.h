#pragma once
// The smoothing-length update of VSLSPH (Li et al. 2023, Eq. 13-16), in the
// three readings the paper's text admits, with the safeguards every reading
// needs. h is the kernel's support radius (W = 0 for r >= h), D the dimension.
//
// Eq. 15 follows from keeping the mass inside the support constant,
// sigma h^D rho = const (Eq. 8), linearised over one step:
//   h' = [1 - (rho'/rho - 1) / D] h.
// Eq. 16 replaces rho by the rest density rho0. Which h it then multiplies is
// what the readings differ in:
//   kRecurrence   h_(n+1) = [1 - (rho_n/rho0 - 1)/D] h_n
//                 Any lasting density error (free-surface deficit, hydrostatic
//                 compression) multiplies h every step: h runs to a clamp.
//   kReference    h_(n+1) = [1 - (rho_n/rho0 - 1)/D] h0_i
//                 rho0 is the particle's initial (rest) density, so its partner
//                 is the particle's initial h: the linearisation of Eq. 8 about
//                 the rest state. A function of the current density, no memory.
//   kIncremental  h_(n+1) = [1 - (rho_n/rho_(n-1) - 1)/D] h_n     (Eq. 15)
//                 rho_(n-1) the particle's density one step earlier; h tracks
//                 rho^(-1/D) as in adaptive-h SPH (Springel & Hernquist 2002).
// rho_n is the density the previous step computed (Algorithm 2, line 2 comes
// before the neighbour search and the new density).
//
// Safeguards (all readings; docs/solvers.md):
//   1. h is clamped to [h_min_factor h0_i, h_max_factor h0_i]. Defaults 1.0 and 1.5.
//      Lower bound 1.0, i.e. h never falls below its initial value: measured, every
//      run in which h may fall below h0 (factors 0.85 .. 0.99 tried, 2D tank and dam
//      break) gains energy and blows up within about a second, while h >= h0 ran
//      stable; h then grows only where the density is below rest (free surface,
//      splashes: the paper's Fig. 1-2), where the clamped pressure is zero. Below
//      about 1.7 particle spacings the particle's own kernel term m W(0, h) also
//      raises its density as h falls, a positive feedback. Upper bound 1.5: the
//      reference reading's own limit 1 + 1/D in 2D; the neighbour grid (cell = the
//      largest h) and the lists grow as (h/h0)^D.
//   2. A factor <= 0 (rho' >= (1 + D) rho_ref) or a non-finite density would
//      make h zero, negative or NaN: the clamp maps it to the lower bound.
// Boundary particles keep their fixed h.

#include <cmath>

#include "sim/types.h"

namespace vslsph {

enum class HUpdateRule { kRecurrence, kReference, kIncremental };

/// The factor of Eq. 15/16: 1 - (rho_new / rho_ref - 1) / D (dimensionless).
inline Real eq16_factor(Real rho_new, Real rho_ref, int dimension) {
  return Real(1) - (rho_new / rho_ref - Real(1)) / Real(dimension);
}

/// Inputs of one particle's update, all SI: support radii in m, densities in kg/m^D.
struct HUpdateInput {
  Real h = 0;         ///< current support h_n
  Real h0 = 0;        ///< initial support of the particle
  Real rho = 0;       ///< density of the last step, rho_n
  Real rho_prev = 0;  ///< density one step earlier, rho_(n-1) (kIncremental only)
};

/// Bounds as multiples of each particle's initial support h0.
struct HBounds {
  Real min_factor = Real(1.0);
  Real max_factor = Real(1.5);
};

/// Which bound, if any, the update hit: -1 lower, +1 upper, 0 none.
struct HUpdateResult {
  Real h = 0;
  int clamped = 0;
};

/// One particle's new support radius under `rule`, with the safeguards above.
inline HUpdateResult update_smoothing_length(HUpdateRule rule, const HUpdateInput& in, Real rest_density,
                                             int dimension, const HBounds& bounds) {
  Real raw;
  switch (rule) {
    case HUpdateRule::kRecurrence:
      raw = eq16_factor(in.rho, rest_density, dimension) * in.h;
      break;
    case HUpdateRule::kReference:
      raw = eq16_factor(in.rho, rest_density, dimension) * in.h0;
      break;
    default:
      raw = eq16_factor(in.rho, in.rho_prev, dimension) * in.h;
      break;
  }
  const Real lo = bounds.min_factor * in.h0;
  const Real hi = bounds.max_factor * in.h0;
  if (!(raw > lo)) return {lo, raw < lo || !std::isfinite(raw) ? -1 : 0};  // NaN lands here too
  if (raw > hi) return {hi, 1};
  return {raw, 0};
}

}  // namespace vslsph
