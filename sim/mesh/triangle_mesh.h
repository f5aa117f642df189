#pragma once
// A welded triangle mesh in world coordinates (metres, Y up) and the affine
// transform a scene applies to a mesh file: x_world = R (S x_file) + t.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/types.h"

namespace vslsph {

using Vec3 = Vec<3>;

struct TriMesh {
  std::vector<Vec3> vertices;                 ///< m
  std::vector<std::array<Index, 3>> triangles;  ///< vertex indices, counter-clockwise seen from outside

  std::size_t vertex_count() const { return vertices.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  Vec3 lower() const;  ///< bounding box, m (zero for an empty mesh)
  Vec3 upper() const;
  Real area() const;   ///< surface area, m^2
  /// Signed volume by the divergence theorem, m^3 (positive for outward-facing,
  /// closed meshes; meaningless for open ones).
  Real signed_volume() const;
};

/// Scale, then rotate, then translate.
struct MeshTransform {
  Vec3 scale = Vec3::Ones();                          ///< per axis, dimensionless
  Eigen::Matrix<Real, 3, 3> rotation = Eigen::Matrix<Real, 3, 3>::Identity();
  Vec3 translation = Vec3::Zero();                    ///< m

  Vec3 apply(const Vec3& x) const { return rotation * scale.cwiseProduct(x) + translation; }
};

/// Rotation from Euler angles in degrees, applied about X, then Y, then Z
/// (fixed axes): R = Rz(z) Ry(y) Rx(x).
Eigen::Matrix<Real, 3, 3> rotation_from_euler_xyz_degrees(const Vec3& degrees);
/// Rotation by `degrees` about `axis` (right-handed; axis need not be unit length).
Eigen::Matrix<Real, 3, 3> rotation_from_axis_angle_degrees(const Vec3& axis, Real degrees);

/// The mesh with every vertex transformed; a transform with negative
/// determinant (a mirror) also flips the winding so normals stay outward.
TriMesh transformed(const TriMesh& mesh, const MeshTransform& transform);

/// Unit normal of triangle t (zero for a degenerate one).
Vec3 triangle_normal(const TriMesh& mesh, std::size_t t);

}  // namespace vslsph
