// The scene's "surface" section: defaults, overrides, and errors that name file + field.
#include <gtest/gtest.h>

#include "sim/json_reader.h"
#include "sim/scene.h"
#include "surface/surface_params.h"

namespace vslsph {
namespace {

Scene scene_with(const std::string& surface) {
  std::string text = R"({"name": "t", "dimension": 3, "particle_radius": 0.02,
    "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}], "time": {"end": 0.1})";
  if (!surface.empty()) text += ", \"surface\": " + surface;
  return parse_scene(text + "}", "test.json");
}

std::string error_of(const std::string& surface) {
  try {
    parse_surface_params(scene_with(surface));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SurfaceParams, DefaultsFollowTheParticleRadius) {
  for (const SurfaceParams& d : {parse_surface_params(scene_with("")), parse_surface_params(scene_with("{}"))}) {
    EXPECT_EQ(d.method, "density");
    EXPECT_EQ(d.level_set.method, LevelSetParams::Method::kDensity);
    EXPECT_TRUE(d.level_set.filters.empty());
    EXPECT_DOUBLE_EQ(d.level_set.droplet_radius_m, 0.02);  // r
    EXPECT_DOUBLE_EQ(d.level_set.voxel_size_m, 0.01);      // r / 2
    EXPECT_DOUBLE_EQ(d.into_solids_m, 0.02);               // r
  }
  const SurfaceParams p = parse_surface_params(scene_with(R"({"method": "spheres"})"));
  EXPECT_EQ(p.level_set.method, LevelSetParams::Method::kSpheres);
  EXPECT_DOUBLE_EQ(p.level_set.droplet_radius_m, 0);
  EXPECT_DOUBLE_EQ(p.level_set.voxel_size_m, 0.01);  // r / 2
  EXPECT_DOUBLE_EQ(p.level_set.radius_scale, default_radius_scale());
  ASSERT_EQ(p.level_set.filters.size(), 3u);
  EXPECT_EQ(p.level_set.filters[0].kind, FilterStep::Kind::kDilate);
  EXPECT_DOUBLE_EQ(p.level_set.filters[0].distance_m, 0.02);
  EXPECT_EQ(p.level_set.filters[2].kind, FilterStep::Kind::kErode);
  EXPECT_FALSE(p.mesh);
  EXPECT_TRUE(p.level_set.velocity);
  EXPECT_TRUE(p.vdb.half_float);
  EXPECT_EQ(p.vdb.compression, VdbWriteOptions::Compression::kBlosc);
}

TEST(SurfaceParams, DensityMethodHasNoDefaultFiltersAndChecksIso) {
  const SurfaceParams p = parse_surface_params(scene_with(R"({"method": "density"})"));
  EXPECT_EQ(p.level_set.method, LevelSetParams::Method::kDensity);
  EXPECT_TRUE(p.level_set.filters.empty());
  EXPECT_DOUBLE_EQ(p.level_set.iso_fraction, 0.5);
  EXPECT_DOUBLE_EQ(parse_surface_params(scene_with(R"({"method": "density", "iso": 0.4})")).level_set.iso_fraction,
                   0.4);
  const std::string e = error_of(R"({"method": "density", "iso": 1.2})");
  EXPECT_NE(e.find("surface.iso"), std::string::npos) << e;
  EXPECT_DOUBLE_EQ(parse_surface_params(scene_with(R"({"droplet_radius": 0.5})")).level_set.droplet_radius_m, 0.01);
  EXPECT_DOUBLE_EQ(parse_surface_params(scene_with(R"({"droplet_radius": 0})")).level_set.droplet_radius_m, 0);
  EXPECT_NE(error_of(R"({"droplet_radius": 5})").find("surface.droplet_radius"), std::string::npos);
  EXPECT_NE(error_of(R"({"method": "spheres", "droplet_radius": 1})").find("surface.droplet_radius"),
            std::string::npos);
}

TEST(SurfaceParams, StorageOptions) {
  const SurfaceParams p = parse_surface_params(scene_with(R"({"half_float": false, "compression": "zip"})"));
  EXPECT_FALSE(p.vdb.half_float);
  EXPECT_EQ(p.vdb.compression, VdbWriteOptions::Compression::kZip);
  EXPECT_EQ(parse_surface_params(scene_with(R"({"compression": "none"})")).vdb.compression,
            VdbWriteOptions::Compression::kNone);
  const std::string e = error_of(R"({"compression": "lz4"})");
  EXPECT_NE(e.find("surface.compression"), std::string::npos) << e;
  EXPECT_NE(e.find("test.json"), std::string::npos) << e;
}

TEST(SurfaceParams, ReadsEveryKey) {
  const SurfaceParams p = parse_surface_params(scene_with(
      R"({"voxel_size": 0.004, "radius_scale": 1.5, "half_width": 4, "min_radius": 1.0, "velocity": false,
          "mesh": true, "mesh_adaptivity": 0.3, "into_solids": 2.5,
          "filters": [{"op": "dilate", "radii": 2}, {"op": "gaussian", "width": 2, "iterations": 3},
                      {"op": "mean_curvature"}, {"op": "erode", "radii": 0.5}]})"));
  EXPECT_DOUBLE_EQ(p.level_set.voxel_size_m, 0.004);
  EXPECT_DOUBLE_EQ(p.level_set.radius_scale, 1.5);
  EXPECT_DOUBLE_EQ(p.level_set.half_width_voxels, 4);
  EXPECT_DOUBLE_EQ(p.level_set.min_radius_voxels, 1.0);
  EXPECT_FALSE(p.level_set.velocity);
  EXPECT_TRUE(p.mesh);
  EXPECT_DOUBLE_EQ(p.mesh_adaptivity, 0.3);
  EXPECT_DOUBLE_EQ(p.into_solids_m, 0.05);
  EXPECT_DOUBLE_EQ(parse_surface_params(scene_with(R"({"into_solids": 0})")).into_solids_m, 0);
  ASSERT_EQ(p.level_set.filters.size(), 4u);
  EXPECT_DOUBLE_EQ(p.level_set.filters[0].distance_m, 0.04);
  EXPECT_EQ(p.level_set.filters[1].width_voxels, 2);
  EXPECT_EQ(p.level_set.filters[1].iterations, 3);
  EXPECT_EQ(p.level_set.filters[2].kind, FilterStep::Kind::kMeanCurvature);
  EXPECT_DOUBLE_EQ(p.level_set.filters[3].distance_m, 0.01);
  EXPECT_TRUE(parse_surface_params(scene_with(R"({"filters": []})")).level_set.filters.empty());
}

TEST(SurfaceParams, ErrorsNameFileAndField) {
  EXPECT_NE(error_of(R"({"voxl_size": 0.01})").find("test.json: surface.voxl_size"), std::string::npos)
      << error_of(R"({"voxl_size": 0.01})");
  EXPECT_NE(error_of(R"({"voxel_size": -1})").find("surface.voxel_size: expected a number > 0"), std::string::npos);
  EXPECT_NE(error_of(R"({"filters": [{"op": "dilate", "radii": 1}, {"op": "blur"}]})").find("surface.filters[1].op"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"filters": [{"op": "erode"}]})").find("surface.filters[0].radii: missing"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"filters": [{"op": "gaussian", "width": 1, "radii": 2}]})").find("surface.filters[0].radii"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"filters": {"op": "erode"}})").find("surface.filters: expected an array"), std::string::npos);
  EXPECT_NE(error_of(R"({"method": "anisotropic"})").find("surface.method"), std::string::npos);
  EXPECT_NE(error_of(R"({"mesh_adaptivity": 2})").find("surface.mesh_adaptivity"), std::string::npos);
  EXPECT_NE(error_of(R"({"into_solids": 5})").find("surface.into_solids: expected"), std::string::npos);
  EXPECT_NE(error_of(R"({"into_solids": -1})").find("surface.into_solids"), std::string::npos);
  EXPECT_NE(error_of(R"([1, 2])").find("surface: expected an object"), std::string::npos);
}

}  // namespace
}  // namespace vslsph
