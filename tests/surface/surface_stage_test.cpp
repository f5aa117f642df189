// The surface stage: files per frame, skipping finished frames, --force, 2D refusal, info.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <thread>

#include "sim/io/particle_frame.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "surface/file_info.h"
#include "surface/level_set.h"
#include "surface/spray_points.h"
#include "surface/surface_stage.h"
#include "surface/triangle_mesh.h"
#include "surface_test_util.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {
namespace fs = std::filesystem;

Scene tiny_scene(int dimension, const std::string& surface = "") {
  const std::string d3 = R"("domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}])";
  const std::string d2 = R"("domain": {"min": [0, 0], "max": [1, 1]},
    "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}])";
  std::string text = "{\"name\": \"stage\", \"dimension\": " + std::to_string(dimension) +
                     ", \"particle_radius\": 0.02, " + (dimension == 3 ? d3 : d2) +
                     R"(, "time": {"end": 0.1, "fps": 25})";
  if (!surface.empty()) text += ", \"surface\": " + surface;
  return parse_scene(text + "}", "stage.json");
}

class SurfaceStage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = vslsph::test::temp_path(std::string("stage_test_") +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name())
               .string();
    fs::remove_all(dir_);
    for (int frame = 1; frame <= 2; ++frame) {
      ParticleFrame f = test::lattice_block({4, 3 + frame, 4}, 0.02f);
      f.time_s = frame / 25.0;
      write_particle_frame_vdb(frame_path(dir_ + "/particles", "particles", frame, "vdb"), f);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

// A mesh records the cut it was made with (PLY comment vslsph_cut); a run asking for another cut (other
// walls or another camera, SurfaceOptions::mesh_cut) remakes it instead of skipping the frame.
TEST_F(SurfaceStage, MeshCutForOtherWallsIsRemade) {
  const Scene scene = tiny_scene(3);
  SurfaceOptions opt;
  opt.out_dir = dir_;
  opt.mesh = true;
  opt.last_frame = 1;
  opt.mesh_cut.lo_m = {0, 0, 0};
  opt.mesh_cut.hi_m = {1, 1, 1};
  opt.mesh_cut.faces[3] = true;  // +y
  EXPECT_EQ(run_surface_stage(scene, opt, nullptr).frames_written, 1);
  const std::string ply = frame_path(dir_ + "/mesh", "mesh", 1, "ply");
  EXPECT_EQ(read_ply_comment(ply, "vslsph_cut"), opt.mesh_cut.tag());
  EXPECT_EQ(run_surface_stage(scene, opt, nullptr).frames_skipped, 1);
  opt.mesh_cut.faces[5] = true;  // +z as well: another camera's cut-away wall
  EXPECT_EQ(run_surface_stage(scene, opt, nullptr).frames_written, 1);
  EXPECT_EQ(read_ply_comment(ply, "vslsph_cut"), opt.mesh_cut.tag());
}

TEST_F(SurfaceStage, WritesLevelSetAndMeshPerFrameAndSkipsFinishedFrames) {
  const Scene scene = tiny_scene(3);
  SurfaceOptions opt;
  opt.out_dir = dir_;
  opt.mesh = true;
  const SurfaceSummary s = run_surface_stage(scene, opt, nullptr);
  EXPECT_EQ(s.frames_written, 2);
  EXPECT_EQ(s.frames_missing, 1);  // frame 3 was never simulated
  EXPECT_EQ(s.too_small, 0u);
  const std::string vdb = frame_path(dir_ + "/surface", "surface", 2, "vdb");
  const std::string ply = frame_path(dir_ + "/mesh", "mesh", 2, "ply");
  ASSERT_TRUE(fs::exists(vdb));
  ASSERT_TRUE(fs::exists(ply));
  for (const auto& e : fs::directory_iterator(dir_ + "/surface"))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "stray temporary " << e.path();

  // The VDB holds a level set "surface" at the scene's voxel size (r / 2) and "vel" at twice it.
  const FileInfo info = inspect_file(vdb);
  ASSERT_EQ(info.grids.size(), 2u);
  EXPECT_EQ(info.grids[0].name, "surface");
  EXPECT_EQ(info.grids[0].grid_class, "level set");
  EXPECT_NEAR(info.grids[0].voxel_size_m[0], 0.01, 1e-9);
  EXPECT_EQ(info.grids[1].name, "vel");
  EXPECT_NEAR(info.grids[1].voxel_size_m[0], 0.02, 1e-9);  // surface.velocity_voxels: twice the voxel
  EXPECT_LT(info.grids[1].active_voxels * 4, info.grids[0].active_voxels);
  // Frame 2 is a 4 x 5 x 4 block of 0.04 m cells: the mesh spans its box (bounds below), and it is the
  // mesh of the scene's default method on that frame, carried into the floor it rests on
  // (solid_contact_test.cpp). Its volume is pinned on larger bodies in density_test.cpp; on a block
  // only 4 cells across the colour field's rounded edges and corners take 13 % of the box, and the part
  // in the floor adds some back (printed).
  const TriangleMesh m = read_mesh_ply(ply);
  const double box = 4 * 5 * 4 * std::pow(0.04, 3);
  const SurfaceParams params = parse_surface_params(scene);
  const double direct = mesh_signed_volume(
      build_surface(read_particle_frame_vdb(frame_path(dir_ + "/particles", "particles", 2, "vdb")),
                    params.level_set, scene_solids(scene, params).contact)
          .mesh(0));
  EXPECT_NEAR(mesh_signed_volume(m), direct, 1e-4 * direct);
  std::printf("  mesh / box volume %.4f\n", mesh_signed_volume(m) / box);
  const FileInfo pinfo = inspect_file(ply);
  ASSERT_TRUE(pinfo.has_bounds);
  EXPECT_NEAR(pinfo.bounds_max[1], 0.2, 0.01);
  EXPECT_EQ(pinfo.elements[1].count, m.faces.size());

  const auto stamp = fs::last_write_time(vdb);
  const SurfaceSummary again = run_surface_stage(scene, opt, nullptr);
  EXPECT_EQ(again.frames_written, 0);
  EXPECT_EQ(again.frames_skipped, 2);
  EXPECT_EQ(fs::last_write_time(vdb), stamp) << "a finished frame was rewritten without --force";

  opt.force = true;
  opt.first_frame = opt.last_frame = 2;
  opt.frames_given = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(run_surface_stage(scene, opt, nullptr).frames_written, 1);
  EXPECT_NE(fs::last_write_time(vdb), stamp);
}

// A lone particle above the block is spray: the stage writes it to spray/spray_NNNN.ply (the default
// "points"), and with "spray": "balls" it removes that file again, so render cannot draw stale spray.
TEST_F(SurfaceStage, WritesSprayPointsAndRemovesThemWhenSprayIsBalls) {
  ParticleFrame f = test::lattice_block({4, 4, 4}, 0.02f);
  test::add_particle(&f, {0.1f, 0.6f, 0.1f}, 0.02f, 0.08f, 0.08f, {0.f, 3.f, 0.f});
  f.time_s = 1 / 25.0;
  write_particle_frame_vdb(frame_path(dir_ + "/particles", "particles", 1, "vdb"), f);
  SurfaceOptions opt;
  opt.out_dir = dir_;
  opt.first_frame = opt.last_frame = 1;
  opt.frames_given = true;
  EXPECT_EQ(run_surface_stage(tiny_scene(3), opt, nullptr).frames_written, 1);
  const std::string spray = frame_path(dir_ + "/spray", "spray", 1, "ply");
  ASSERT_TRUE(fs::exists(spray));
  const SprayPoints points = read_spray_ply(spray);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_FLOAT_EQ(points.position[0][1], 0.6f);
  EXPECT_FLOAT_EQ(points.velocity[0][1], 3.f);
  opt.force = true;
  EXPECT_EQ(run_surface_stage(tiny_scene(3, R"({"spray": "balls"})"), opt, nullptr).frames_written, 1);
  EXPECT_FALSE(fs::exists(spray)) << "a stale spray file would still be rendered";
}

TEST_F(SurfaceStage, VoxelOptionOverridesTheSceneAndReportsTooSmallParticles) {
  const Scene scene = tiny_scene(3, R"({"method": "spheres", "voxel_size": 0.005})");
  SurfaceOptions opt;
  opt.out_dir = dir_;
  opt.first_frame = opt.last_frame = 1;
  opt.frames_given = true;
  opt.voxel_size_m = 0.02;  // sphere radius 1.24 r = 1.24 voxels < 1.5: every particle is too small
  const SurfaceSummary s = run_surface_stage(scene, opt, nullptr);
  EXPECT_EQ(s.voxel_size_m, 0.02);
  EXPECT_EQ(s.particles, 4u * 4u * 4u);
  EXPECT_EQ(s.too_small, s.particles);
  const FileInfo info = inspect_file(frame_path(dir_ + "/surface", "surface", 1, "vdb"));
  bool found = false;
  for (const auto& [k, v] : info.grids[0].metadata)
    if (k == "too_small_particles") found = v == "64";
  EXPECT_TRUE(found) << "too_small_particles metadata missing or wrong";
}

TEST_F(SurfaceStage, MissingFrameOfAnExplicitRangeIsAnError) {
  SurfaceOptions opt;
  opt.out_dir = dir_;
  opt.first_frame = 2;
  opt.last_frame = 3;
  opt.frames_given = true;
  EXPECT_THROW(run_surface_stage(tiny_scene(3), opt, nullptr), std::runtime_error);
  opt.last_frame = 4;  // beyond the scene's 3 frames
  EXPECT_THROW(run_surface_stage(tiny_scene(3), opt, nullptr), InputError);
}

TEST_F(SurfaceStage, RefusesTwoDimensionalScenes) {
  SurfaceOptions opt;
  opt.out_dir = dir_;
  try {
    run_surface_stage(tiny_scene(2), opt, nullptr);
    FAIL() << "a 2D scene was surfaced";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "dimension");
    EXPECT_NE(std::string(e.what()).find("2D scenes are previewed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vslsph
