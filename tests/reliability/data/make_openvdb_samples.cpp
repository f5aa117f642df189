// Writes the openvdb_points_* samples (.vdb files, named without the extension as the other inputs
// here) beside it with OpenVDB 10 itself, so
// that ParticleVdb.FilesOpenVdbWritesReadBack can check the size walk
// (sim/io/vdb_size_check.cpp) against what OpenVDB writes, not only against
// our own writer: every compression setting, attributes with the truncating
// and fixed-point codecs, a uniform, a group and a transient attribute, and a
// small level set with an instance of it beside the points; and the points
// with "P" renamed (openvdb_points_without_p). Not built by
// CMake; from tests/reliability/data:
//   g++ -std=c++17 -O1 make_openvdb_samples.cpp -o /tmp/make_openvdb_samples -lopenvdb -ltbb \
//       -l:libImath-3_1.so.29 -lboost_iostreams && /tmp/make_openvdb_samples
#include <openvdb/openvdb.h>
#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointGroup.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <cstdio>
#include <vector>

namespace vp = openvdb::points;

int main() {
  openvdb::initialize();
  // 40 points on a line across two leaves (voxel 0.01 m): the i-th at x = 0.003 i + 0.001 m; all grids in one
  // octant (one root child each), to keep the files small.
  std::vector<openvdb::Vec3R> positions;
  for (int i = 0; i < 40; ++i) positions.push_back({0.003 * i + 0.001, 0.005, 0.005});
  const auto transform = openvdb::math::Transform::createLinearTransform(0.01);
  auto points = vp::createPointDataGrid<vp::NullCodec, vp::PointDataGrid>(positions, *transform);
  points->setName("points");
  vp::appendAttribute<openvdb::Vec3f, vp::TruncateCodec>(points->tree(), "v");
  vp::appendAttribute<float>(points->tree(), "pscale", 0.005f);  // uniform
  vp::appendAttribute<float, vp::FixedPointCodec<false, vp::UnitRange>>(points->tree(), "h");
  vp::appendAttribute<float>(points->tree(), "density");
  vp::appendAttribute<std::int32_t>(points->tree(), "id");
  vp::appendAttribute<float>(points->tree(), "scratch");  // transient: counted in the passes, not written
  vp::appendGroup(points->tree(), "fast");
  for (auto leaf = points->tree().beginLeaf(); leaf; ++leaf) {
    vp::AttributeHandle<openvdb::Vec3f> p(leaf->constAttributeArray("P"));
    vp::AttributeWriteHandle<openvdb::Vec3f> v(leaf->attributeArray("v"));
    vp::AttributeWriteHandle<float> h(leaf->attributeArray("h")), rho(leaf->attributeArray("density"));
    vp::AttributeWriteHandle<std::int32_t> id(leaf->attributeArray("id"));
    leaf->attributeArray("scratch").setTransient(true);
    for (auto it = leaf->beginIndexOn(); it; ++it) {
      const double x = transform->indexToWorld(p.get(*it) + it.getCoord().asVec3d()).x();
      const int i = int((x - 0.001) / 0.003 + 0.5);
      v.set(*it, openvdb::Vec3f(0.5f, -1.f, 0.f));
      h.set(*it, 0.25f);
      rho.set(*it, 1000.f + float(i));
      id.set(*it, i);
    }
  }
  auto sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(0.02f, openvdb::Vec3f(0.05f), 0.01f, 2.f);
  sphere->setName("sphere");
  auto instance = sphere->copyGrid();  // shares the tree: written as an instance of "sphere"
  instance->setName("sphere_again");
  const struct {
    const char* name;
    std::uint32_t compression;
  } settings[] = {{"none", openvdb::io::COMPRESS_NONE},
                  {"zip", openvdb::io::COMPRESS_ZIP},
                  {"active_mask", openvdb::io::COMPRESS_ACTIVE_MASK},
                  {"zip_active_mask", openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK},
                  {"blosc", openvdb::io::COMPRESS_BLOSC},
                  {"blosc_active_mask", openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK}};
  for (const auto& s : settings) {
    const std::string path = std::string("openvdb_points_") + s.name;
    openvdb::io::File file(path);
    file.setCompression(s.compression);
    file.write(openvdb::GridPtrVec{sphere, instance, points});
    std::printf("%s\n", path.c_str());
  }
  // The same points without "P" (renamed): a frame the reader must refuse, naming the file.
  auto renamed = points->deepCopy();
  vp::renameAttributes(renamed->tree(), {"P"}, {"position"});
  openvdb::io::File("openvdb_points_without_p").write(openvdb::GridPtrVec{renamed});
  std::printf("openvdb_points_without_p\n");
  return 0;
}
