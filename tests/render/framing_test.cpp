// The default camera and the domain walls: the camera frames the box the
// fluid and obstacles can occupy, and sees every fluid particle of a real
// simulated run; the walls are drawn when render.walls asks (cut-away solid
// walls with the near ones left out, glass panes) and not otherwise; a
// missing material file of a mesh is an error naming the field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "render/camera.h"
#include "render/framing.h"
#include "render/render_settings.h"
#include "render/world_builder.h"
#include "sim/io/particle_frame.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "tests/temp_dir.h"

namespace vslsph::render {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = vslsph::test::temp_path(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Simulates a tiny scene to the end and checks that the default camera of the
/// render section sees the centre of every fluid particle of every frame.
void expect_default_camera_sees_every_particle(const std::string& scene_file) {
  const Scene scene = load_scene(scene_file);
  const fs::path dir = fresh_dir("framing_" + scene.name);
  SimulateOptions opt;
  opt.out_dir = dir.string();
  simulate(scene, opt, nullptr);
  const RenderSettings s = parse_render_settings(scene);
  const Camera cam(s.camera, s.width, s.height);
  std::size_t checked = 0, outside = 0;
  float min_x = 1e30f, max_x = -1e30f, min_y = 1e30f, max_y = -1e30f;
  for (int f = 1; f <= scene.frame_count(); ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "particles/particles_%04d.vdb", f);
    const ParticleFrame pf = read_particle_frame_vdb((dir / name).string());
    for (const auto& p : pf.position) {
      float x = 0, y = 0;
      const bool front = cam.project(Vec3f(p[0], p[1], p[2]), &x, &y);
      ++checked;
      if (!front || x < 0 || x > float(s.width) || y < 0 || y > float(s.height)) {
        if (++outside <= 5)
          ADD_FAILURE() << scene.name << " frame " << f << ": particle at (" << p[0] << ", " << p[1] << ", " << p[2]
                        << ") projects to (" << x << ", " << y << "), outside " << s.width << "x" << s.height;
      }
      min_x = std::min(min_x, x), max_x = std::max(max_x, x);
      min_y = std::min(min_y, y), max_y = std::max(max_y, y);
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_EQ(outside, 0u) << "of " << checked << " particle positions";
  // The fluid is not a speck: over the run it spans a fair part of the picture.
  EXPECT_GT(std::max((max_x - min_x) / float(s.width), (max_y - min_y) / float(s.height)), 0.4f)
      << "fluid spans x " << min_x << "-" << max_x << ", y " << min_y << "-" << max_y;
  fs::remove_all(dir);
}

TEST(Framing, DefaultCameraSeesEveryParticleOfTheTinyDamBreak) {
  expect_default_camera_sees_every_particle(std::string(VSLSPH_SOURCE_DIR) + "/scenes/tests/dam_break_3d_tiny.json");
}

TEST(Framing, DefaultCameraSeesEveryParticleOfTheTinyRuins) {
  expect_default_camera_sees_every_particle(std::string(VSLSPH_SOURCE_DIR) + "/scenes/tests/ruins_tiny.json");
}

TEST(Framing, DefaultCameraSeesEveryParticleOfTheTinyPouringTank) {
  // The fluid is poured into the tank: the camera looks from above the rim at the tank's footprint.
  expect_default_camera_sees_every_particle(std::string(VSLSPH_SOURCE_DIR) + "/scenes/tests/pouring_tank_tiny.json");
}

TEST(Framing, FrameBoxFitsTheCornersInsideTheMargin) {
  const Box3f box{Vec3f(0, 0, 0), Vec3f(3, 1, 1)};
  const CameraDesc c = frame_box(box, Vec3f(0.25f, 0.45f, 1), 40, 1280, 720, 0.05f);
  const Camera cam(c, 1280, 720);
  float lo_x = 1e30f, hi_x = -1e30f, lo_y = 1e30f, hi_y = -1e30f;
  for (int k = 0; k < 8; ++k) {
    float x = 0, y = 0;
    ASSERT_TRUE(cam.project(Vec3f(k & 1 ? 3.f : 0.f, k & 2 ? 1.f : 0.f, k & 4 ? 1.f : 0.f), &x, &y));
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  EXPECT_GE(lo_x, 0.05f * 1280 - 1);
  EXPECT_LE(hi_x, 0.95f * 1280 + 1);
  EXPECT_GE(lo_y, 0.05f * 720 - 1);
  EXPECT_LE(hi_y, 0.95f * 720 + 1);
  // Tight: one side touches the margin (within 2 px), and the picture is centred (within 2 %).
  EXPECT_TRUE(std::abs(lo_x - 64) < 2 || std::abs(lo_y - 36) < 2) << lo_x << " " << lo_y;
  EXPECT_NEAR(0.5f * (lo_x + hi_x), 640, 0.02f * 1280);
  EXPECT_NEAR(0.5f * (lo_y + hi_y), 360, 0.02f * 720);
  EXPECT_FLOAT_EQ(visible_fraction(c, 1280, 720, box), 1.0f);
}

Scene walls_scene(const std::string& walls) {
  return parse_scene(R"({"name": "walls_test", "dimension": 3, "particle_radius": 0.02,
    "domain": {"min": [0, 0, 0], "max": [1.2, 0.8, 0.4]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]}}],
    "time": {"end": 0.2, "fps": 25}, "render": {"width": 160, "height": 90)" +
                         walls + "}}",
                     "w.json");
}

/// The first thing a camera ray towards `target` hits (nothing: material -1).
Hit first_hit(const RenderWorld& w, const RenderSettings& s, const Vec3f& target) {
  Hit h;
  h.material = -1;
  w.rays.intersect(s.camera.position, (target - s.camera.position).normalized(), 0, 1e30f, kMaskAll, &h);
  return h;
}

TEST(Walls, CutawayDrawsTheFarWallsAndLeavesOutTheNearOnes) {
  const RenderSettings s = parse_render_settings(walls_scene(""));  // the default: cutaway
  ASSERT_EQ(s.walls.style, WallStyle::kCutaway);
  const auto w = build_world(s, TriangleMesh(), ObstacleAssets());
  // The back wall (z = 0), seen through where the near wall (z = 0.4) would stand.
  const Hit back = first_hit(*w, s, Vec3f(0.6f, 0.5f, -0.5f * s.walls.thickness_m));
  ASSERT_GE(back.material, 0) << "nothing drawn at the back wall";
  EXPECT_NEAR(back.position.z(), 0.0f, 1e-3f) << "hit at z " << back.position.z();
  EXPECT_TRUE((w->materials[std::size_t(back.material)].color == s.walls.wall.color).all());
  // The left wall (x = 0) faces the camera's side: drawn.
  const Hit left = first_hit(*w, s, Vec3f(0, 0.3f, 0.2f));
  ASSERT_GE(left.material, 0);
  EXPECT_NEAR(left.position.x(), 0.0f, 1e-3f);
  // The floor is the checker slab at y = 0.
  const Hit floor = first_hit(*w, s, Vec3f(0.6f, 0, 0.2f));
  ASSERT_GE(floor.material, 0);
  EXPECT_NEAR(floor.position.y(), 0.0f, 1e-3f);
  EXPECT_EQ(w->materials[std::size_t(floor.material)].kind, MaterialKind::kChecker);
}

TEST(Walls, NoneDrawsNoWalls) {
  const RenderSettings s = parse_render_settings(walls_scene(R"(, "walls": {"style": "none"})"));
  const auto w = build_world(s, TriangleMesh(), ObstacleAssets());
  const Hit back = first_hit(*w, s, Vec3f(0.6f, 0.5f, -0.5f * s.walls.thickness_m));
  EXPECT_TRUE(back.material < 0 || std::abs(back.position.z()) > 0.05f) << "something at the back wall";
  EXPECT_FLOAT_EQ(s.ground.height_m, 0.0f);
}

TEST(Walls, GlassPanesStandOnEveryWallAndPassLight) {
  const RenderSettings s = parse_render_settings(walls_scene(R"(, "walls": {"style": "glass"})"));
  const auto w = build_world(s, TriangleMesh(), ObstacleAssets());
  // Towards the back wall: the near pane (z = 0.4) is hit first, and it is glass.
  const Hit near = first_hit(*w, s, Vec3f(0.6f, 0.5f, 0));
  ASSERT_GE(near.material, 0);
  EXPECT_NEAR(near.position.z(), 0.4f, 1e-3f);
  EXPECT_EQ(w->materials[std::size_t(near.material)].kind, MaterialKind::kThinGlass);
  // A shadow ray through a pane is not blocked.
  EXPECT_FALSE(w->rays.occluded(Vec3f(0.6f, 0.5f, 0.2f), Vec3f(0, 0, 1), 0, 1e30f, kMaskOpaque));
}

TEST(MeshMaterials, MissingMaterialFileIsAnErrorNamingTheField) {
  const fs::path dir = fresh_dir("mtl");
  std::ofstream(dir / "box.obj") << "mtllib missing.mtl\nv 0.4 0 0\nv 0.6 0 0\nv 0.5 0.2 0\nv 0.5 0 0.2\n"
                                    "usemtl stone\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  std::ofstream(dir / "s.json") << R"({"name": "mtl_test", "dimension": 3, "particle_radius": 0.02,
    "domain": {"min": [0, 0, 0], "max": [1.2, 0.8, 0.4]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}],
    "obstacles": [{"mesh": "box.obj"}], "time": {"end": 0.2, "fps": 25}})";
  const Scene scene = load_scene((dir / "s.json").string());
  const RenderSettings s = parse_render_settings(scene);
  std::string error;
  try {
    load_obstacles(scene, s);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("obstacles[0].mesh"), std::string::npos) << error;
  EXPECT_NE(error.find("missing.mtl"), std::string::npos) << error;
  // With the file present, its Kd colours the mesh.
  std::ofstream(dir / "missing.mtl") << "newmtl stone\nKd 0.7 0.5 0.3\n";
  const ObstacleAssets a = load_obstacles(scene, s);
  ASSERT_EQ(a.materials.size(), 1u);
  EXPECT_FLOAT_EQ(a.materials[0].color[0], 0.7f);
  EXPECT_FLOAT_EQ(a.materials[0].color[2], 0.3f);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vslsph::render
