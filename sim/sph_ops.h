#pragma once
// Building blocks every solver shares, so that solvers differ only in their
// pressure treatment: neighbour update, density, non-pressure forces, CFL step
// and symplectic Euler integration (Li et al. 2023, Eq. 6-7).

#include "sim/world.h"

namespace vslsph {

/// Rebuilds the fluid grid and the fluid-fluid and fluid-boundary lists for the
/// current positions and h, and adds the wall time to world.neighbor_search_s.
template <int D>
void update_neighbors(World<D>& world);

/// rho_i = m_i W(0, h_i) + sum_j m_j W_ij + sum_b rho0 V_b W_ib, with the pair
/// kernel averaged over h_i and h_j (Akinci et al. 2012 boundary term).
template <int D>
void compute_density(World<D>& world);

/// a_i = g + the acceleration of every effect the scene names.
template <int D>
void compute_nonpressure_acceleration(World<D>& world);

/// Largest fluid speed, m/s.
template <int D>
Real max_speed(const World<D>& world);

/// The CFL step: cfl * (2 r) / v_max, also bounded by cfl * (2 r) / c when an
/// acoustic speed c > 0 is given (weakly compressible solvers) and by
/// 0.25 sqrt(2 r / a_max) (Monaghan 1992's force criterion; 2 r is the
/// kernel's smoothing scale h/2 at the default support of 4 r), by the effects'
/// limits, then clamped to [dt_min, dt_max] and to dt_limit (the frame end).
template <int D>
Real cfl_time_step(const World<D>& world, Real acoustic_speed, Real dt_limit);

/// Symplectic Euler: v += a dt, then x += v dt (Li et al. 2023, Eq. 6-7).
template <int D>
void integrate_symplectic_euler(World<D>& world, Real dt);

}  // namespace vslsph
