#pragma once
// The Embree 3 scene: triangle meshes with one material each, built once
// per frame, then queried by any number of threads (closest hit and
// any-hit occlusion). Geometry lifecycle per Embree's minimal tutorial:
// create, fill buffers, commit, attach, release; one device error callback.
//
// Ray masks separate the opaque geometry (obstacles, ground) from the water
// surface and from thin glass panes, so shadow rays can test opaque occluders
// and water separately (and pass through glass).

#include <embree3/rtcore.h>

#include <memory>
#include <string>
#include <vector>

#include "render/mesh.h"

namespace vslsph::render {

inline constexpr unsigned kMaskOpaque = 1u;
inline constexpr unsigned kMaskWater = 2u;
inline constexpr unsigned kMaskGlass = 4u;
inline constexpr unsigned kMaskSpray = 8u;  ///< seen by camera and specular rays; casts no shadow
inline constexpr unsigned kMaskAll = kMaskOpaque | kMaskWater | kMaskGlass | kMaskSpray;

struct Hit {
  float t = 0;            ///< distance along the unit ray, m
  Vec3f position;         ///< m
  Vec3f geometric_normal; ///< unit, from the triangle's winding
  Vec3f shading_normal;   ///< unit, interpolated vertex normal (same side as geometric_normal)
  Eigen::Vector2f uv = Eigen::Vector2f::Zero();  ///< interpolated texture coordinates (zero without uv)
  int material = -1;
  bool water = false;
};

class RayScene {
 public:
  RayScene();
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Adds a mesh (normals computed if absent); `water` puts it under kMaskWater,
  /// `glass` under kMaskGlass, otherwise kMaskOpaque. Returns its geometry id.
  /// Call before commit().
  unsigned add_mesh(TriangleMesh mesh, int material, bool water, bool glass = false);
  /// Adds spheres (x, y, z, radius in m; Embree sphere points) under
  /// kMaskSpray with one material: the spray. Shadow and sky rays pass them
  /// (fine spray scatters light forward rather than blocking it; as solid
  /// balls they printed a hard shadow of every particle on the walls). Returns the geometry id. Call before commit().
  unsigned add_spheres(const std::vector<Eigen::Vector4f>& spheres, int material);
  /// Builds the BVH. Throws std::runtime_error with Embree's message on failure.
  void commit();

  /// Closest hit along org + t dir (dir unit), t in (t_near, t_far), among geometries in `mask`.
  bool intersect(const Vec3f& org, const Vec3f& dir, float t_near, float t_far, unsigned mask, Hit* hit) const;
  /// True if anything in `mask` lies on the segment (t_near, t_far).
  bool occluded(const Vec3f& org, const Vec3f& dir, float t_near, float t_far, unsigned mask) const;

  std::size_t triangle_count() const;
  std::size_t sphere_count() const;
  /// Axis-aligned bounds of all vertices (m).
  void bounds(Vec3f* lo, Vec3f* hi) const;

 private:
  struct Geometry {
    TriangleMesh mesh;  ///< empty for spheres
    int material;
    bool water;
    std::vector<Eigen::Vector4f> spheres;  ///< sphere points (centre, radius), m
  };
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<std::unique_ptr<Geometry>> geometries_;
  std::unique_ptr<std::string> error_;  ///< the device callback writes here
};

}  // namespace vslsph::render
