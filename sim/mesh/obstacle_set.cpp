#include "sim/mesh/obstacle_set.h"

namespace vslsph {

ObstacleSet::ObstacleSet(const std::vector<ObstacleDesc>& obstacles) {
  for (const ObstacleDesc& o : obstacles) {
    modes_.push_back(o.mode);
    queries_.push_back(std::make_unique<MeshQuery>(*o.mesh.mesh));
    has_container_ = has_container_ || o.mode == ObstacleMode::kContainer;
  }
}

bool ObstacleSet::fluid_region(const Vec3& x) const {
  bool in_container = !has_container_;
  for (std::size_t k = 0; k < queries_.size(); ++k) {
    const bool inside = queries_[k]->inside(x);
    if (modes_[k] == ObstacleMode::kObstacle && inside) return false;
    if (modes_[k] == ObstacleMode::kContainer && inside) in_container = true;
  }
  return in_container;
}

bool ObstacleSet::fluid_allowed(const Vec3& x, Real clearance) const {
  if (!fluid_region(x)) return false;
  for (const auto& q : queries_)
    if (q->distance(x, clearance) < clearance) return false;
  return true;
}

}  // namespace vslsph
