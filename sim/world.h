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

/// A non-pressure force named by the scene (viscosity, surface tension, ...).
/// Only effects the scene names exist: absent effects cost nothing.
template <int D>
class Effect {
 public:
  virtual ~Effect() = default;
  virtual const char* name() const = 0;
  /// Adds this effect's acceleration (m/s^2) to world.fluid.a. Neighbour lists
  /// and densities of the current step are up to date when it is called.
  virtual void add_acceleration(World<D>& world) = 0;
  /// A step-size limit of the effect's own (s); infinity if none.
  virtual Real max_dt(const World<D>& world) const { return std::numeric_limits<Real>::infinity(); }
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
  Real neighbor_search_s = 0;        ///< wall time spent in update_neighbors, accumulated, s

  std::vector<std::unique_ptr<Effect<D>>> effects;

  Real spacing() const { return 2 * particle_radius; }
};

}  // namespace vslsph
