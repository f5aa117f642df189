#pragma once
// Geometric queries on a triangle mesh: inside/outside and distance to the
// surface, accelerated by uniform grids of triangle references.
//
// Inside/outside: ray parity (Jordan curve theorem) along +X, +Y and +Z with a
// majority vote, so that a hole or a stray face in a non-watertight mesh can
// flip at most one of the three rays. Each ray is cast from a point perturbed
// by 1e-7 of the mesh size in the two transverse axes (a fixed, irrational-ish
// offset), so that rays through shared edges or vertices of axis-aligned meshes
// are not counted twice; crossings are found with exact-sign edge functions in
// the projected plane. For closed, consistently oriented meshes all three rays
// agree; the vote only matters for broken ones.

#include <vector>

#include "sim/mesh/triangle_mesh.h"

namespace vslsph {

/// Closest point on triangle (a, b, c) to p (Ericson 2005, Real-Time Collision
/// Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class MeshQuery {
 public:
  /// Keeps a reference to `mesh`: it must outlive the query object.
  explicit MeshQuery(const TriMesh& mesh);

  const TriMesh& mesh() const { return *mesh_; }
  /// True if x is inside the closed surface (majority of three ray parities).
  bool inside(const Vec3& x) const;
  /// Parity of crossings of the ray from x along +axis (0, 1, 2).
  bool ray_parity(const Vec3& x, int axis) const;
  /// Distance from x to the surface if it is below max_distance, else max_distance (m).
  Real distance(const Vec3& x, Real max_distance) const;
  /// First crossing of the segment a -> b with the surface: the parameter
  /// t in [0, 1] of the hit point a + t (b - a) and the hit triangle's unit
  /// normal. False if the segment crosses no triangle.
  bool segment_hit(const Vec3& a, const Vec3& b, Real* t, Vec3* normal) const;
  /// Closest surface point to x among triangles within max_distance; returns
  /// false (and leaves *out) if there is none.
  bool closest_point(const Vec3& x, Real max_distance, Vec3* out, std::size_t* triangle = nullptr) const;

 private:
  struct Grid2 {  // triangles binned by their projection on the plane normal to `axis`
    int axis = 0, u = 1, v = 2;
    Real origin_u = 0, origin_v = 0, cell = 1;
    long nu = 1, nv = 1;
    std::vector<Index> start, items;
  };
  void build_grid2(Grid2* g, int axis);
  void build_grid3();

  const TriMesh* mesh_;
  Vec3 lower_, upper_;
  Real perturb_ = 0;
  Grid2 rays_[3];
  // 3D grid of triangle references for distance queries.
  Vec3 origin3_ = Vec3::Zero();
  Real cell3_ = 1;
  Eigen::Matrix<long, 3, 1> dims3_ = Eigen::Matrix<long, 3, 1>::Ones();
  std::vector<Index> start3_, items3_;
};

}  // namespace vslsph
