#pragma once
// The scene's obstacles and containers with their inside/outside and distance
// queries: where fluid may be seeded, and whether a particle has leaked.

#include <memory>
#include <vector>

#include "sim/mesh/mesh_desc.h"
#include "sim/mesh/mesh_query.h"

namespace vslsph {

class ObstacleSet {
 public:
  explicit ObstacleSet(const std::vector<ObstacleDesc>& obstacles);

  bool empty() const { return queries_.empty(); }
  std::size_t size() const { return queries_.size(); }
  const MeshQuery& query(std::size_t k) const { return *queries_[k]; }

  /// True if x is outside every obstacle-mode mesh and (when the scene has
  /// containers) inside at least one container.
  bool fluid_region(const Vec3& x) const;
  /// fluid_region(x), and x is at least `clearance` (m) from every surface.
  bool fluid_allowed(const Vec3& x, Real clearance) const;

  /// Collision safety net for one particle that moved from `from` to *x in a
  /// step (velocity *v): the SPH boundary forces should keep fluid off the
  /// surface, but a fast particle can still cross a one-layer boundary. If the
  /// segment from -> x crosses a surface, the particle is put back on the side
  /// it came from, `offset` (m) off the first hit point along the surface
  /// normal, and the velocity component into the surface is removed
  /// (inelastic collision, as in Muller et al. 2003, "Particle-based fluid
  /// simulation for interactive applications", Sec. 6). A particle that still
  /// is outside the fluid region afterwards is moved to `offset` beyond its
  /// closest surface point. Returns true if the particle was moved.
  bool constrain(const Vec3& from, Vec3* x, Vec3* v, Real offset) const;

 private:
  std::vector<ObstacleMode> modes_;
  std::vector<std::unique_ptr<MeshQuery>> queries_;
  bool has_container_ = false;
};

}  // namespace vslsph
