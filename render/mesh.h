#pragma once
// Triangle meshes as the renderer holds them (metres, Y up), and the few
// procedural shapes the renderer and its tests need (sphere, quad, box).

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

namespace vslsph::render {

using Vec3f = Eigen::Vector3f;

struct TriangleMesh {
  std::vector<Vec3f> vertices;                       ///< m
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Eigen::Vector2f> uv;                   ///< per vertex, optional (textures)
  std::vector<Vec3f> normals;                        ///< per vertex, optional; see compute_vertex_normals

  bool empty() const { return triangles.empty(); }
};

/// Area-weighted vertex normals from the triangles' winding (right-handed:
/// counter-clockwise seen from outside points out). Replaces `normals`.
void compute_vertex_normals(TriangleMesh* mesh);

/// Appends `other` to `mesh` (indices shifted); uv kept only if both have it.
void append_mesh(TriangleMesh* mesh, const TriangleMesh& other);

/// A UV sphere (outward winding) of `radius_m` about `center`, with `rings`
/// latitude bands and 2 * rings longitude segments; vertex normals are exact.
TriangleMesh make_sphere(const Vec3f& center, float radius_m, int rings);

/// A parallelogram corner, corner + edge_u, corner + edge_u + edge_v, corner +
/// edge_v; its normal is edge_u x edge_v. uv spans [0,1]^2.
TriangleMesh make_quad(const Vec3f& corner, const Vec3f& edge_u, const Vec3f& edge_v);

/// An axis-aligned box with outward faces.
TriangleMesh make_box(const Vec3f& min, const Vec3f& max);

/// Applies scale (per axis), then rotation (Euler X, Y, Z in degrees, applied
/// in that order), then translation; normals are recomputed.
void transform_mesh(TriangleMesh* mesh, const Vec3f& scale, const Vec3f& rotate_deg, const Vec3f& translate_m);

}  // namespace vslsph::render
