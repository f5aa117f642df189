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

 private:
  std::vector<ObstacleMode> modes_;
  std::vector<std::unique_ptr<MeshQuery>> queries_;
  bool has_container_ = false;
};

}  // namespace vslsph
