// Meshes from level sets and their PLY files (the format the render stage reads).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <cstring>
#include <unistd.h>

#include "sim/io/atomic_file.h"
#include "surface/level_set.h"
#include "surface/surface_params.h"
#include "surface/triangle_mesh.h"
#include "surface_test_util.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {

std::string temp_file(const std::string& name) {
  const auto dir = vslsph::test::temp_path("mesh_test");
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

SurfaceVolume sphere_surface(double* expected_volume) {
  ParticleFrame f;
  test::add_particle(&f, {0.1f, 0.2f, 0.3f}, 0.02f, 0.08f, 0.08f);
  LevelSetParams p;
  p.voxel_size_m = 0.002;
  p.radius_scale = 1.0;
  *expected_volume = 4.0 / 3.0 * M_PI * std::pow(0.02, 3);
  return build_surface(f, p);
}

TEST(Mesh, SphereMeshIsClosedOutwardAndHasTheLevelSetsVolume) {
  double expected = 0;
  const SurfaceVolume s = sphere_surface(&expected);
  const TriangleMesh m = s.mesh(0.0);
  ASSERT_GT(m.faces.size(), 100u);
  const double v = mesh_signed_volume(m);
  EXPECT_GT(v, 0) << "faces must wind counter-clockwise seen from outside";
  EXPECT_NEAR(v, expected, 0.02 * expected) << "mesh volume " << v << " vs sphere " << expected;
  EXPECT_NEAR(v, s.volume_m3(), 0.02 * v);
  // Every vertex lies on the sphere to within a voxel.
  for (const auto& p : m.vertices) {
    const double d = std::sqrt(std::pow(p[0] - 0.1, 2) + std::pow(p[1] - 0.2, 2) + std::pow(p[2] - 0.3, 2));
    ASSERT_NEAR(d, 0.02, 0.002);
  }
  // Closed: every edge is shared by exactly two faces (sum of edge directions cancels).
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
  for (const auto& [e, count] : edges) {
    ASSERT_EQ(count, 1) << "edge used twice in the same direction";
    ASSERT_EQ(edges.count({e.second, e.first}), 1u) << "open edge " << e.first << "-" << e.second;
  }
}

TEST(Mesh, AdaptivityReducesTrianglesButKeepsTheVolume) {
  const float r = 0.01f;
  const ParticleFrame f = test::lattice_block({10, 6, 8}, r);
  LevelSetParams p;
  p.voxel_size_m = 0.5 * r;
  p.radius_scale = default_radius_scale();
  p.filters = default_filters(r);
  const SurfaceVolume s = build_surface(f, p);
  const TriangleMesh fine = s.mesh(0.0), coarse = s.mesh(0.5);
  EXPECT_LT(coarse.faces.size(), fine.faces.size() / 2) << fine.faces.size() << " -> " << coarse.faces.size();
  EXPECT_NEAR(mesh_signed_volume(coarse), mesh_signed_volume(fine), 0.01 * mesh_signed_volume(fine));
}

TEST(Mesh, PlyIsBinaryLittleEndianFloatXyzWithUcharIntFaceLists) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::string path = temp_file("tet.ply");
  write_mesh_ply(path, m);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment vslsph fluid surface, metres, Y up\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  EXPECT_EQ(bytes.size(), header.size() + 4 * 12 + 4 * 13);
  const unsigned char* body = reinterpret_cast<const unsigned char*>(bytes.data() + header.size());
  float x1;
  std::memcpy(&x1, body + 12, 4);  // vertex 1, x
  EXPECT_EQ(x1, 1.0f);
  EXPECT_EQ(body[48], 3);          // first face: count byte
  EXPECT_EQ(body[48 + 1 + 4], 2);  // second index of face 0, little-endian low byte
  const TriangleMesh back = read_mesh_ply(path);
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.faces, m.faces);
  EXPECT_NEAR(mesh_signed_volume(back), 1.0 / 6.0, 1e-7);
  EXPECT_FALSE(std::filesystem::exists(temporary_path(path))) << "the writer's temporary was left behind";
}

TEST(Mesh, ReaderRejectsOtherLayouts) {
  const std::string path = temp_file("ascii.ply");
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                         "property float z\nend_header\n";
  EXPECT_THROW(read_mesh_ply(path), std::runtime_error);
}

}  // namespace
}  // namespace vslsph
