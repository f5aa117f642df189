#pragma once
// The heap a simulation keeps, by part (Simulation::memory_use): what a
// particle costs in bytes, and where (issue 14).

#include <cstddef>

namespace vslsph {

/// Heap bytes a simulation keeps, by part. Capacities, not sizes: what stays
/// resident after the largest step so far. Allocator overhead, code and the
/// transient buffers of frame output are not counted.
struct MemoryUse {
  std::size_t particles = 0;        ///< fluid state, carried values, the step's copies (retry, safety net)
  std::size_t boundary = 0;         ///< boundary particles and their grid
  std::size_t neighbor_lists = 0;   ///< the step's exact lists, fluid and boundary
  std::size_t candidate_lists = 0;  ///< Verlet candidates and their reference positions and h
  std::size_t pair_factors = 0;     ///< per list entry kernel gradient factors; the boundary gradient
  std::size_t search = 0;           ///< fluid grid and the search's per-thread buffers
  std::size_t solver = 0;           ///< the solver's own per-step arrays
  std::size_t effects = 0;          ///< the effects' own per-step arrays
  std::size_t total() const {
    return particles + boundary + neighbor_lists + candidate_lists + pair_factors + search + solver + effects;
  }
};

}  // namespace vslsph
