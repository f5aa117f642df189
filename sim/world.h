#pragma once
// The state a solver step reads and writes: particles, boundary, neighbour
// lists, kernel, physical constants and the scene's effects. Passed explicitly;
// there is no global simulation object.

#include <limits>
#include <memory>
#include <vector>

#include "sim/kernels.h"
#include "sim/neighbor_search.h"
#include "sim/particles.h"
#include "sim/scene.h"

namespace vslsph {

template <int D>
struct World;

/// The storage type of the per-pair kernel factors (World::fluid_grad_factor,
/// the grad-h terms): single precision. They are the largest arrays of a step
/// (about 28 entries per particle in 3D, up to three arrays), and float halves
/// them (issue 14). Every sum that reads them is accumulated in Real, and a
/// pair's factor is one rounded value read from both ends, so f_ij = -f_ji
/// still holds exactly; the relative error of a factor is 6e-8.
using PairFactor = float;
/// A per-pair vector stored at PairFactor's precision (DFSPH's m_j gradW_ij).
template <int D>
using PairVec = Eigen::Matrix<PairFactor, D, 1>;

/// The averaged kernel gradient factor (Eq. 17) of each fluid pair entry,
/// 1/m^(D+2): World::fluid_grad_factor's, or the mean of the grad-h form's
/// own-h and other-h factors. The mean of a pair's two entries is the same
/// value bit for bit (own_ji is other_ij), so pair forces built on it stay
/// exactly opposite; with h_i = h_j it is the own factor exactly.
struct FluidGradFactors {
  const PairFactor* stored = nullptr;  ///< fluid_grad_factor, or null when derived
  const PairFactor* own = nullptr;
  const PairFactor* other = nullptr;
  Real operator[](std::size_t e) const {
    return stored ? Real(stored[e]) : Real(0.5) * (Real(own[e]) + Real(other[e]));
  }
};

/// A non-pressure force named by the scene (viscosity, surface tension, ...).
/// Only effects the scene names exist: absent effects cost nothing.
template <int D>
class Effect {
 public:
  virtual ~Effect() = default;
  virtual const char* name() const = 0;
  /// The scene key the effect was built from ("viscosity", "surface_tension",
  /// ...): stats.csv names its time column effect_<key>_s.
  virtual const char* key() const = 0;
  /// Adds this effect's acceleration (m/s^2) to world.fluid.a. Neighbour lists
  /// and densities of the current step are up to date when it is called.
  virtual void add_acceleration(World<D>& world) = 0;
  /// A step-size limit of the effect's own (s); infinity if none.
  virtual Real max_dt(const World<D>& world) const { return std::numeric_limits<Real>::infinity(); }
  /// Heap bytes of the effect's own per-step arrays (Simulation::memory_use).
  virtual std::size_t heap_bytes() const { return 0; }
};

template <int D>
struct World {
  // Constants of the scene.
  Real rest_density = 1000;   ///< kg/m^D
  Real particle_radius = 0;   ///< m
  Vec<D> gravity = Vec<D>::Zero();  ///< m/s^2
  TimeDesc time;
  Kernel<D> kernel;

  // State.
  FluidParticles<D> fluid;
  BoundaryParticles<D> boundary;
  Real time_s = 0;
  std::uint64_t step = 0;

  // Per-step derived data.
  CellGrid<D> fluid_grid;
  CellGrid<D> boundary_grid;         ///< built once: the boundary is static
  NeighborSearch<D> search;
  NeighborLists fluid_neighbors;     ///< fluid j of fluid i, j != i
  NeighborLists boundary_neighbors;  ///< boundary b of fluid i
  /// Kernel gradient factors F = (dW_ij/dr) / r, 1/m^(D+2), one per entry of
  /// fluid_neighbors.index (boundary_neighbors.index): gradW_ij = F (x_i - x_j).
  /// compute_density fills them for the current positions and h, so that the
  /// force loops of a step need neither a square root nor a kernel evaluation.
  /// Read the fluid ones through fluid_grad_factors(world): after
  /// compute_gather_density (the grad-h form) fluid_grad_factor is not stored.
  std::vector<PairFactor> fluid_grad_factor, boundary_grad_factor;
  /// The grad-h form's factors (dW(r_ij, h_i)/dr) / r and (dW(r_ij, h_j)/dr) / r
  /// per entry of fluid_neighbors.index, filled by compute_gather_density. The
  /// averaged factor of Eq. 17 is their mean, so it is derived from them
  /// (FluidGradFactors) instead of stored: a tenth of a VSLSPH particle's bytes
  /// (issue 14). Empty unless that form runs.
  std::vector<PairFactor> fluid_own_factor, fluid_other_factor;
  /// True when the fluid factors of the step are fluid_own_factor's and
  /// fluid_other_factor's mean (compute_gather_density ran last), false when
  /// fluid_grad_factor holds them (compute_density ran last).
  bool fluid_factors_derived = false;
  /// sum_b V_b gradW_ib per fluid particle (1/m), the Akinci boundary gradient
  /// (Akinci et al. 2012) that every pressure solver reads through
  /// boundary_volume_gradient: compute_density fills it once per step, for the
  /// current positions and h, instead of each force loop and solver iteration.
  VecArray<D> boundary_gradient;
  /// Each fluid particle's kernel constants for its h (Kernel::radius), filled
  /// by the density pass of the step, so that a pair divides only for 1/r.
  std::vector<KernelRadius> kernel_radius;
  /// Scratch of the force loops, one value per fluid particle (kept from step
  /// to step so that a step allocates nothing).
  std::vector<Real> scratch;
  /// With track_near_spacing (set by a solver whose tension limit reads it, "tension_form":
  /// "stretched"), compute_density and compute_gather_density write each fluid particle's
  /// local spacing, m: the mean distance of its two nearest fluid neighbours (the nearest's
  /// if it has one, infinity if none), in one more pass over the lists (update_near_spacing);
  /// otherwise it stays empty and costs nothing.
  bool track_near_spacing = false;
  std::vector<Real> near_spacing_m;
  Real neighbor_search_s = 0;        ///< wall time spent in update_neighbors, accumulated, s
  /// Wall time spent in the density passes (compute_density, compute_gather_density: the density sums,
  /// the kernel factors the step's force loops read and, with track_near_spacing, the near-spacing pass),
  /// accumulated, s. VSLSPH's density prediction for the next h is not in it (the solver's remainder).
  Real density_s = 0;
  /// Parts of neighbor_search_s, accumulated, s: the fluid grid's build, the
  /// grid searches (fluid and boundary lists) and the filters of candidate lists.
  Real neighbor_grid_s = 0, neighbor_find_s = 0, neighbor_filter_s = 0;

  /// Verlet candidate lists with a skin per particle: fluid pairs closer than
  /// max(h_i, h_j) + s_i + s_j when they were built, wall pairs closer than
  /// max(h_i, h_b) + s_i. Each step's exact lists are filtered from them; they
  /// are rebuilt by a grid search only when some particle's drift since the
  /// build, |x - x_ref| + max(h - h_ref, 0), reached its own skin, or the
  /// storage changed. Each skin is sized by that particle's own motion, so a
  /// few fast particles no longer shrink every list's life (update_neighbors).
  struct Candidates {
    NeighborLists fluid, boundary;
    VecArray<D> x_ref;
    std::vector<Real> h_ref;
    std::vector<Real> skin;  ///< m, per fluid particle; empty: no candidates, the exact lists were built directly
    std::uint64_t uses = 0;  ///< steps served since the build, the build's own included
    std::uint64_t generation = ~std::uint64_t(0);
  } candidates;
  /// The largest skin, times the largest h at a rebuild (0: exact lists every
  /// step). A query's margin s_i + (the largest skin) within the quarter of
  /// max h that the grid's near-h table is dilated for keeps the query box
  /// tight; beyond it (above 0.125) the lists are still exact, the search slower.
  Real skin_fraction = Real(0.1);
  std::uint64_t storage_generation = 0;   ///< bumped whenever fluid storage is re-ordered or resized
  std::uint64_t neighbor_rebuilds = 0;    ///< grid searches so far (the rest were filters)

  std::vector<std::unique_ptr<Effect<D>>> effects;
  /// Wall time spent in each effect's add_acceleration, accumulated, s; one
  /// entry per effects[k] (compute_nonpressure_acceleration keeps it sized).
  std::vector<Real> effect_s;
  /// Size of the last completed step, s (0 before the first): effects whose
  /// form needs a step size (XSPH) read it, as SPlisHSPlasH's do.
  Real last_dt_s = 0;
  /// The step the growth limit grows from, s: the last step not cut short by a
  /// frame end (a step retried at half length counts at that length); 0 before
  /// the first step. Checkpointed.
  Real dt_growth_ref_s = 0;
  /// True while the step's dt_limit is a frame end (Simulation::advance_to):
  /// cfl_time_step then splits a remainder of one to two steps in two. Other
  /// limits (a caller's "at most dt_max") are only bounds.
  bool limit_is_frame_end = false;
  /// Largest total acceleration (pressure included) of the last step, m/s^2:
  /// the look-ahead of cfl_time_step. Recomputed from fluid.a on resume.
  Real last_accel_max = 0;

  Real spacing() const { return 2 * particle_radius; }
};

/// The fluid pair factors of the last density pass (see FluidGradFactors).
template <int D>
FluidGradFactors fluid_grad_factors(const World<D>& w) {
  if (w.fluid_factors_derived) return {nullptr, w.fluid_own_factor.data(), w.fluid_other_factor.data()};
  return {w.fluid_grad_factor.data(), nullptr, nullptr};
}

}  // namespace vslsph
