#include "sim/mesh/obstacle_set.h"

#include <limits>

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

bool ObstacleSet::constrain(const Vec3& from, Vec3* x, Vec3* v, Real offset) const {
  bool moved = false;
  for (const auto& q : queries_) {
    Real t = 0;
    Vec3 n;
    if (!q->segment_hit(from, *x, &t, &n)) continue;
    const Vec3 d = *x - from;
    if (n.dot(d) > 0) n = -n;  // n now points to the side the particle came from
    *x = from + t * d + offset * n;
    const Real vn = v->dot(n);
    if (vn < 0) *v -= vn * n;
    moved = true;
  }
  if (fluid_region(*x)) return moved;
  // Still inside a solid (or outside every container): leave through the closest surface.
  Real best = std::numeric_limits<Real>::infinity();
  Vec3 target = *x, normal = Vec3::Zero();
  for (const auto& q : queries_) {
    Vec3 c;
    std::size_t tri = 0;
    Real reach = (q->mesh().upper() - q->mesh().lower()).norm();
    if (!q->closest_point(*x, reach, &c, &tri)) continue;
    const Real dist = (c - *x).norm();
    if (dist >= best) continue;
    Vec3 n = dist > 0 ? Vec3((c - *x) / dist) : triangle_normal(q->mesh(), tri);
    // Prefer the side that is fluid region.
    if (!fluid_region(c + offset * n) && fluid_region(c - offset * n)) n = -n;
    best = dist;
    target = c + offset * n;
    normal = n;
  }
  if (std::isfinite(best)) {
    *x = target;
    const Real vn = v->dot(normal);
    if (vn < 0) *v -= vn * normal;
    moved = true;
  }
  return moved;
}

}  // namespace vslsph
