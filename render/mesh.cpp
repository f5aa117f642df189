#include "render/mesh.h"

#include <Eigen/Geometry>
#include <cmath>

namespace vslsph::render {

void compute_vertex_normals(TriangleMesh* mesh) {
  mesh->normals.assign(mesh->vertices.size(), Vec3f::Zero());
  for (const auto& t : mesh->triangles) {
    const Vec3f& a = mesh->vertices[t[0]];
    const Vec3f n = (mesh->vertices[t[1]] - a).cross(mesh->vertices[t[2]] - a);  // |n| = 2 area
    for (int k = 0; k < 3; ++k) mesh->normals[t[k]] += n;
  }
  for (Vec3f& n : mesh->normals) {
    const float len = n.norm();
    n = len > 0 ? Vec3f(n / len) : Vec3f(0, 1, 0);
  }
}

void append_mesh(TriangleMesh* mesh, const TriangleMesh& other) {
  const auto base = std::uint32_t(mesh->vertices.size());
  const bool keep_uv = mesh->uv.size() == mesh->vertices.size() && other.uv.size() == other.vertices.size();
  const bool keep_n = mesh->normals.size() == mesh->vertices.size() && other.normals.size() == other.vertices.size();
  if (!keep_uv) mesh->uv.clear();
  if (!keep_n) mesh->normals.clear();
  mesh->vertices.insert(mesh->vertices.end(), other.vertices.begin(), other.vertices.end());
  if (keep_uv) mesh->uv.insert(mesh->uv.end(), other.uv.begin(), other.uv.end());
  if (keep_n) mesh->normals.insert(mesh->normals.end(), other.normals.begin(), other.normals.end());
  for (const auto& t : other.triangles) mesh->triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

TriangleMesh make_sphere(const Vec3f& center, float radius, int rings) {
  TriangleMesh m;
  const int segments = 2 * rings;
  const float pi = 3.14159265358979f;
  for (int i = 0; i <= rings; ++i) {
    const float theta = pi * float(i) / float(rings);  // from +Y
    for (int j = 0; j <= segments; ++j) {
      const float phi = 2 * pi * float(j) / float(segments);
      const Vec3f n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      m.vertices.push_back(center + radius * n);
      m.normals.push_back(n);
      m.uv.emplace_back(float(j) / float(segments), 1 - float(i) / float(rings));
    }
  }
  const auto idx = [&](int i, int j) { return std::uint32_t(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      // phi grows counter-clockwise seen from +Y with z = -sin(phi): these windings face outwards.
      if (i > 0) m.triangles.push_back({idx(i, j), idx(i + 1, j), idx(i, j + 1)});
      if (i < rings - 1) m.triangles.push_back({idx(i, j + 1), idx(i + 1, j), idx(i + 1, j + 1)});
    }
  return m;
}

TriangleMesh make_quad(const Vec3f& c, const Vec3f& u, const Vec3f& v) {
  TriangleMesh m;
  m.vertices = {c, c + u, c + u + v, c + v};
  m.uv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  compute_vertex_normals(&m);
  return m;
}

TriangleMesh make_box(const Vec3f& lo, const Vec3f& hi) {
  TriangleMesh m;
  const Vec3f d = hi - lo;
  const Vec3f x(d.x(), 0, 0), y(0, d.y(), 0), z(0, 0, d.z());
  append_mesh(&m, make_quad(lo, y, x));           // -z
  append_mesh(&m, make_quad(lo + z, x, y));       // +z
  append_mesh(&m, make_quad(lo, z, y));           // -x
  append_mesh(&m, make_quad(lo + x, y, z));       // +x
  append_mesh(&m, make_quad(lo, x, z));           // -y
  append_mesh(&m, make_quad(lo + y, z, x));       // +y
  // Faces keep their own (flat) normals: append_mesh kept the per-quad normals.
  return m;
}

void transform_mesh(TriangleMesh* mesh, const Vec3f& scale, const Vec3f& rotate_deg, const Vec3f& translate) {
  const float k = 3.14159265358979f / 180.0f;
  const Eigen::Matrix3f r = (Eigen::AngleAxisf(rotate_deg.z() * k, Vec3f::UnitZ()) *
                             Eigen::AngleAxisf(rotate_deg.y() * k, Vec3f::UnitY()) *
                             Eigen::AngleAxisf(rotate_deg.x() * k, Vec3f::UnitX()))
                                .toRotationMatrix();
  for (Vec3f& p : mesh->vertices) p = r * p.cwiseProduct(scale) + translate;
  // A mirroring scale flips the winding: keep faces outward.
  if (scale.x() * scale.y() * scale.z() < 0)
    for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
  compute_vertex_normals(mesh);
}

}  // namespace vslsph::render
