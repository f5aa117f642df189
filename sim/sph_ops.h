#pragma once
// Building blocks every solver shares, so that solvers differ only in their
// pressure treatment: neighbour update, density, non-pressure forces, CFL step
// and symplectic Euler integration (Li et al. 2023, Eq. 6-7).

#include <utility>

#include "sim/world.h"

namespace vslsph {

/// Rebuilds the fluid grid and the fluid-fluid and fluid-boundary lists for the
/// current positions and h, and adds the wall time to world.neighbor_search_s.
template <int D>
void update_neighbors(World<D>& world);

/// Fills world.kernel_radius with each fluid particle's kernel constants for
/// its current h and returns it.
template <int D>
const std::vector<KernelRadius>& update_kernel_radius(World<D>& world);

/// With world.track_near_spacing, fills world.near_spacing_m (see there) from
/// the fluid lists; otherwise nothing. The density passes call it: the
/// stretched tension form costs its pass over the pairs only where a scene names it.
template <int D>
void update_near_spacing(World<D>& world);

/// rho_i = m_i W(0, h_i) + sum_j m_j W_ij + sum_b rho0 V_b W_ib, with the pair
/// kernel averaged over h_i and h_j (Akinci et al. 2012 boundary term). Adds
/// its wall time to world.density_s.
template <int D>
void compute_density(World<D>& world);

/// a_i = g + the acceleration of every effect the scene names.
template <int D>
void compute_nonpressure_acceleration(World<D>& world);

/// Largest fluid speed, m/s.
template <int D>
Real max_speed(const World<D>& world);

/// Largest ratio of a step to the last one (cfl_time_step's growth limit).
/// The pressure solvers' warm starts and predictions assume the step changes
/// little between steps; 1.1 still doubles the step in 8 steps.
constexpr Real kStepGrowth = Real(1.1);

/// The CFL step with look-ahead: the largest dt with dt (v_max + a dt) <= cfl (2 r),
/// a the larger of the non-pressure acceleration and world.last_accel_max (the
/// last step's total); also bounded by cfl * (2 r) / c when an acoustic speed
/// c > 0 is given (weakly compressible solvers) and by 0.25 sqrt(2 r / a_max)
/// (Monaghan 1992's force criterion; 2 r is the kernel's smoothing scale h/2 at
/// the default support of 4 r), by the effects' limits, at most dt_max and
/// dt_limit (the frame end). Throws std::runtime_error when it falls below
/// dt_min: a shorter step is refused, never clamped up. Then the growth limit:
/// at most time.dt_first for the first step (world.dt_growth_ref_s == 0; no
/// limit if dt_first is 0), else kStepGrowth * world.dt_growth_ref_s. Last
/// dt_limit: the step if it is shorter; and when dt_limit is a frame end
/// (world.limit_is_frame_end), half of it if it is one to two steps away: never a
/// full step followed by a sliver.
template <int D>
Real cfl_time_step(const World<D>& world, Real acoustic_speed, Real dt_limit);

/// Symplectic Euler: v += a dt, then x += v dt (Li et al. 2023, Eq. 6-7).
template <int D>
void integrate_symplectic_euler(World<D>& world, Real dt);

/// sum_b V_b gradW(x_i - x_b) over fluid particle i's boundary neighbours, with
/// the pair kernel of h_i and h_b, in 1/m (m^D/m^(D+1)), at the positions and
/// h of the last compute_density, which cached it (World::boundary_gradient).
/// Every pressure solver's Akinci boundary term is rho0 * coefficient_i * this
/// sum (single term, no pressure mirroring: see sim/solvers/wcsph/wcsph.h).
template <int D>
const Vec<D>& boundary_volume_gradient(const World<D>& world, std::size_t i) {
  return world.boundary_gradient[i];
}

/// gradW_ij of the fluid pair at entry `it` of world.fluid_neighbors (a
/// pointer into its index array, j = *it) for fluid particle i, and likewise
/// gradW_ib of a boundary pair: the factor cached by compute_density times
/// x_i - x_j. Valid while positions and h are those of that compute_density.
template <int D>
Vec<D> fluid_pair_gradient(const World<D>& world, std::size_t i, const Index* it) {
  const std::size_t e = std::size_t(it - world.fluid_neighbors.index.data());
  return fluid_grad_factors(world)[e] * (world.fluid.x[i] - world.fluid.x[*it]);
}
template <int D>
Vec<D> boundary_pair_gradient(const World<D>& world, std::size_t i, const Index* it) {
  const std::size_t e = std::size_t(it - world.boundary_neighbors.index.data());
  return world.boundary_grad_factor[e] * (world.fluid.x[i] - world.boundary.x[*it]);
}

/// Gradient sums over a full lattice neighbourhood of spacing `spacing`
/// around a particle of support h (the "prototype particle" of Solenthaler &
/// Pajarola 2009): |sum_j gradW_ij|^2 and sum_j |gradW_ij|^2, in 1/m^(2D+2).
/// PCISPH's delta and DFSPH's factor threshold are built from them.
template <int D>
std::pair<Real, Real> prototype_gradient_sums(const Kernel<D>& kernel, Real spacing, Real h);

/// Mean compression error over the fluid, mean_i max(rho_i / rho0 - 1, 0),
/// of densities `rho` (kg/m^D): the measure of stats.csv's density_err_mean
/// and of the iterative solvers' targets (SPlisHSPlasH's convention: the
/// free-surface deficit is not an error).
Real mean_compression_error(const std::vector<Real>& rho, Real rest_density);

}  // namespace vslsph
