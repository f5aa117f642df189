#pragma once
// Small meshes built in code, and temporary folders, for the mesh tests.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "sim/mesh/triangle_mesh.h"
#include "tests/temp_dir.h"

namespace vslsph::test {

/// A fresh empty folder under the system temp dir, named after the running test.
inline std::filesystem::path temp_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return test::fresh_temp_dir(std::string("mesh_") + info->test_suite_name() + "_" + info->name());
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// Axis-aligned box [lo, hi] as 8 vertices and 12 outward-facing triangles.
inline TriMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({Index(q[0]), Index(q[1]), Index(q[2])});
    m.triangles.push_back({Index(q[0]), Index(q[2]), Index(q[3])});
  }
  return m;
}

/// Icosahedron subdivided `levels` times and projected on the sphere of `radius`.
inline TriMesh icosphere(int levels, Real radius) {
  const Real t = (1 + std::sqrt(Real(5))) / 2;
  TriMesh m;
  for (const auto& v : {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0), Vec3(0, -1, t),
                        Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t), Vec3(t, 0, -1), Vec3(t, 0, 1),
                        Vec3(-t, 0, -1), Vec3(-t, 0, 1)})
    m.vertices.push_back(v.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return mid[key] = Index(m.vertices.size() - 1);
    };
    std::vector<std::array<Index, 3>> next;
    for (const auto& tri : m.triangles) {
      const Index a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles.swap(next);
  }
  for (Vec3& v : m.vertices) v *= radius;
  return m;
}

}  // namespace vslsph::test
