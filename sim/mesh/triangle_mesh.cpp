#include "sim/mesh/triangle_mesh.h"

#include <cmath>

namespace vslsph {

Vec3 TriMesh::lower() const {
  if (vertices.empty()) return Vec3::Zero();
  Vec3 lo = vertices[0];
  for (const Vec3& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Vec3 TriMesh::upper() const {
  if (vertices.empty()) return Vec3::Zero();
  Vec3 hi = vertices[0];
  for (const Vec3& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

Real TriMesh::area() const {
  Real a = 0;
  for (const auto& t : triangles)
    a += Real(0.5) * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return a;
}

Real TriMesh::signed_volume() const {
  Real v = 0;
  for (const auto& t : triangles) v += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return v / 6;
}

Eigen::Matrix<Real, 3, 3> rotation_from_euler_xyz_degrees(const Vec3& deg) {
  const Real k = kPi / 180;
  using AA = Eigen::AngleAxis<Real>;
  return (AA(deg.z() * k, Vec3::UnitZ()) * AA(deg.y() * k, Vec3::UnitY()) * AA(deg.x() * k, Vec3::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix<Real, 3, 3> rotation_from_axis_angle_degrees(const Vec3& axis, Real degrees) {
  return Eigen::AngleAxis<Real>(degrees * kPi / 180, axis.normalized()).toRotationMatrix();
}

TriMesh transformed(const TriMesh& mesh, const MeshTransform& tf) {
  TriMesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) out.vertices.push_back(tf.apply(v));
  out.triangles = mesh.triangles;
  const Real det = tf.rotation.determinant() * tf.scale.prod();
  if (det < 0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

Vec3 triangle_normal(const TriMesh& mesh, std::size_t t) {
  const auto& tri = mesh.triangles[t];
  const Vec3 n = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
  const Real len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

}  // namespace vslsph
