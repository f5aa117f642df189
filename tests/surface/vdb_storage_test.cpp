// Storage options of the surface VDB (surface.half_float, surface.compression):
// every combination reads back with the same grids, classes and values (to
// half precision), and half floats and compression make the file smaller.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "surface/file_info.h"
#include "surface/level_set.h"
#include "surface/surface_params.h"
#include "surface_test_util.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {

using Compression = VdbWriteOptions::Compression;

const GridInfo* grid_named(const FileInfo& info, const std::string& name) {
  for (const GridInfo& g : info.grids)
    if (g.name == name) return &g;
  return nullptr;
}

TEST(VdbStorage, EveryOptionReadsBackWithTheSameGridsAndValues) {
  const float r = 0.01f;
  const ParticleFrame f = test::lattice_block({12, 8, 10}, r);
  LevelSetParams p;
  p.voxel_size_m = 0.5 * r;
  p.radius_scale = default_radius_scale();
  p.filters = default_filters(r);
  const SurfaceVolume s = build_surface(f, p);
  const double band = 3.0 * p.voxel_size_m;
  const auto dir = test::temp_path("vdb_storage_test");
  std::filesystem::create_directories(dir);

  std::map<std::string, std::uint64_t> bytes;
  double ref_min = 0, ref_max = 0;
  for (bool half : {false, true}) {
    for (Compression c : {Compression::kNone, Compression::kZip, Compression::kBlosc}) {
      const std::string name = std::string(half ? "half" : "float") + "_" +
                               (c == Compression::kNone ? "none" : c == Compression::kZip ? "zip" : "blosc");
      const std::string path = (dir / (name + ".vdb")).string();
      VdbWriteOptions o;
      o.half_float = half;
      o.compression = c;
      s.write_vdb(path, 7, 0.28, o);
      const FileInfo info = inspect_vdb(path);
      bytes[name] = info.bytes;
      ASSERT_EQ(info.grids.size(), 2u) << name;
      const GridInfo* surf = grid_named(info, "surface");
      const GridInfo* vel = grid_named(info, "vel");
      ASSERT_TRUE(surf && vel) << name << ": grids 'surface' and 'vel' expected";
      EXPECT_EQ(surf->grid_class, "level set") << name;
      EXPECT_EQ(surf->value_type, "Tree_float_5_4_3") << name << ": half is a storage format, read as float";
      EXPECT_EQ(vel->value_type, "Tree_vec3s_5_4_3") << name;
      EXPECT_EQ(surf->active_voxels, s.active_voxels()) << name;
      ASSERT_TRUE(surf->has_range) << name;
      // The value range against the lossless float file written first; half
      // precision: relative error <= 2^-11, so at most band / 2048.
      if (name == "float_none") {
        ref_min = surf->min_value;
        ref_max = surf->max_value;
      }
      EXPECT_LT(ref_min, -0.5 * band) << name << ": the band reaches deep inside";
      EXPECT_GT(ref_max, 0.5 * band) << name << ": the band reaches far outside";
      const double tol = half ? band / 2048 : 0.0;
      EXPECT_NEAR(surf->min_value, ref_min, tol) << name;
      EXPECT_NEAR(surf->max_value, ref_max, tol) << name;
    }
  }
  for (const auto& [name, b] : bytes) std::printf("  %-12s %8.1f kB\n", name.c_str(), double(b) / 1e3);
  EXPECT_LT(bytes["half_none"], 0.6 * bytes["float_none"]) << "half floats should halve the values";
  EXPECT_LT(bytes["float_zip"], bytes["float_none"]);
  EXPECT_LT(bytes["float_blosc"], bytes["float_none"]);
  EXPECT_LT(bytes["half_blosc"], bytes["float_blosc"]);
  EXPECT_LT(bytes["half_zip"], bytes["float_zip"]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vslsph
