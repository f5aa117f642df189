// The "render" and "output" sections: defaults derived from the domain,
// overrides read, unknown keys and bad values rejected with file and field.
#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/image.h"
#include "render/output_settings.h"
#include "render/render_settings.h"
#include "render/world_builder.h"
#include "sim/json_reader.h"
#include "sim/scene.h"

namespace vslsph::render {
namespace {

std::string scene_text(const std::string& extra) {
  return R"({"name": "settings_test", "dimension": 3, "particle_radius": 0.02,
    "domain": {"min": [0, 0, 0], "max": [3.2, 2.0, 1.2]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]}}],
    "time": {"end": 0.2, "fps": 25})" +
         extra + "}";
}

std::string error_of(const std::string& extra) {
  try {
    const Scene scene = parse_scene(scene_text(extra), "s.json");
    parse_render_settings(scene);
    parse_output_settings(scene);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderSettings, DefaultCameraFramesTheFluidReachNotTheWholeDomain) {
  const Scene scene = parse_scene(scene_text(""), "s.json");
  const RenderSettings s = parse_render_settings(scene);
  const Camera cam(s.camera, s.width, s.height);
  // The fluid (0.4 m tall) can cover the floor up to 0.4 m plus 100 % headroom: all of it in the picture.
  float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3f p(corner & 1 ? 3.2f : 0.0f, corner & 2 ? 0.8f : 0.0f, corner & 4 ? 1.2f : 0.0f);
    float x = 0, y = 0;
    ASSERT_TRUE(cam.project(p, &x, &y));
    EXPECT_GE(x, 0);
    EXPECT_LE(x, s.width);
    EXPECT_GE(y, 0);
    EXPECT_LE(y, s.height);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  EXPECT_TRUE(x1 - x0 > 0.9f * float(s.width) || y1 - y0 > 0.9f * float(s.height))
      << "the fluid's box should fill the picture's width or height: x " << x0 << "-" << x1 << ", y " << y0 << "-" << y1;
  // The domain's empty top (2 m) is not what the camera frames.
  float x = 0, y = 0;
  ASSERT_TRUE(cam.project(Vec3f(0, 2.0f, 0), &x, &y));
  EXPECT_LT(y, 0);
  EXPECT_EQ(s.walls.style, WallStyle::kCutaway);
  EXPECT_FLOAT_EQ(s.ground.height_m, -s.walls.thickness_m);
  EXPECT_EQ(s.water.kind, MaterialKind::kDielectric);
  EXPECT_FLOAT_EQ(s.water.ior, 1.33f);
}

TEST(RenderSettings, CameraProjectionInvertsRayDirections) {
  CameraDesc d;
  d.position = Vec3f(1, 2, 3);
  d.look_at = Vec3f(0, 0.5f, 0);
  const Camera cam(d, 200, 100);
  const Vec3f dir = cam.direction(37.5f, 81.25f);
  float x = 0, y = 0;
  ASSERT_TRUE(cam.project(d.position + 2.5f * dir, &x, &y));
  EXPECT_NEAR(x, 37.5f, 1e-3f);
  EXPECT_NEAR(y, 81.25f, 1e-3f);
}

TEST(RenderSettings, OverridesAreRead) {
  const Scene scene = parse_scene(scene_text(R"(, "render": {"width": 320, "height": 240, "spp": 4,
      "camera": {"position": [1, 2, 3], "look_at": [0, 0, 0], "fov": 30},
      "water": {"ior": 1.5, "absorption": [0, 0, 0]}, "ground": {"checker_size": 0, "color": [0.2, 0.3, 0.4]},
      "tone_map": "clamp"})"),
                                 "s.json");
  const RenderSettings s = parse_render_settings(scene);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.spp, 4);
  EXPECT_FLOAT_EQ(s.camera.fov_y_deg, 30);
  EXPECT_FLOAT_EQ(s.water.ior, 1.5f);
  EXPECT_EQ(s.ground.material.kind, MaterialKind::kDiffuse);
  EXPECT_FLOAT_EQ(s.ground.material.color[2], 0.4f);
  EXPECT_EQ(s.tone_map, ToneMap::kClamp);
}

TEST(RenderSettings, ErrorsNameFileAndField) {
  EXPECT_NE(error_of(R"(, "render": {"sppp": 4})").find("s.json: render.sppp: unknown key"), std::string::npos)
      << error_of(R"(, "render": {"sppp": 4})");
  EXPECT_NE(error_of(R"(, "render": {"camera": {"fov": 200}})").find("render.camera.fov"), std::string::npos);
  EXPECT_NE(error_of(R"(, "render": {"water": {"ior": 0.5}})").find("render.water.ior"), std::string::npos);
  EXPECT_NE(error_of(R"(, "render": {"ground": {"color": [2, 0, 0]}})").find("render.ground.color"), std::string::npos);
  EXPECT_NE(error_of(R"(, "render": {"obstacles": [{"color": [0.5, 0.5, 0.5]}]})").find("render.obstacles"),
            std::string::npos);
  EXPECT_NE(error_of(R"(, "output": {"images": "movie"})").find("output.images"), std::string::npos);
  // A camera looking away from everything (the fluid is at z in [0, 1.2], the camera looks towards +z from 5).
  const std::string away = error_of(R"(, "render": {"camera": {"position": [1, 1, 5], "look_at": [1, 1, 9]}})");
  EXPECT_NE(away.find("s.json: render.camera.look_at: the camera sees none of"), std::string::npos) << away;
  EXPECT_NE(error_of(R"(, "render": {"walls": {"style": "brick"}})").find("render.walls.style"), std::string::npos);
}

TEST(OutputSettings, DefaultsFollowTheDimension) {
  const Scene s3 = parse_scene(scene_text(""), "s.json");
  const OutputSettings o3 = parse_output_settings(s3);
  EXPECT_TRUE(o3.render);
  EXPECT_FALSE(o3.preview);
  EXPECT_DOUBLE_EQ(o3.fps, 25);
  const Scene s2 = parse_scene(R"({"name": "s2", "dimension": 2, "particle_radius": 0.01,
    "domain": {"min": [0, 0], "max": [1, 1]}, "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}],
    "time": {"end": 0.2, "fps": 30}, "output": {"images": "render"}})",
                               "s2.json");
  EXPECT_THROW(parse_output_settings(s2), InputError);  // a 2D scene cannot be ray traced
}

TEST(Image, SrgbAndToneCurve) {
  EXPECT_NEAR(srgb_encode(0.5f), 0.7354f, 1e-4f);  // IEC 61966-2-1
  EXPECT_NEAR(srgb_encode(0.002f), 0.02584f, 1e-5f);
  EXPECT_NEAR(srgb_decode(srgb_encode(0.3f)), 0.3f, 1e-6f);
  EXPECT_FLOAT_EQ(tone_curve(4.0f, ToneMap::kReinhard), 0.8f);
  EXPECT_FLOAT_EQ(tone_curve(4.0f, ToneMap::kClamp), 1.0f);
  // ACES fit: monotonic, 0 at 0, saturating below 1.
  EXPECT_FLOAT_EQ(tone_curve(0.0f, ToneMap::kAces), 0.0f);
  EXPECT_LT(tone_curve(0.5f, ToneMap::kAces), tone_curve(1.0f, ToneMap::kAces));
  EXPECT_LE(tone_curve(100.0f, ToneMap::kAces), 1.0f);
}

// The faces the renderer draws nothing at, where the surface stage cuts its meshes: the top always; with
// cut-away walls those left out for the camera; the glass panes' faces a little outside; all with "none";
// none without domain walls. Face order -x, +x, -y, +y, -z, +z.
TEST(RenderSettings, UndrawnDomainFacesFollowTheWallsAsDrawn) {
  const std::string camera = R"("camera": {"position": [1.6, 1.0, 6.0], "look_at": [1.6, 0.5, 0.6]})";
  const auto faces = [&](const std::string& walls, bool domain_walls = true) {
    std::string text = scene_text(R"(, "render": {)" + camera + walls + "}");
    if (!domain_walls) {
      const std::string box = R"("max": [3.2, 2.0, 1.2]})";
      text.replace(text.find(box), box.size(), R"("max": [3.2, 2.0, 1.2], "walls": false})");
    }
    const Scene scene = parse_scene(text, "s.json");
    return undrawn_domain_faces(scene, parse_render_settings(scene));
  };
  const BoxCut cutaway = faces("");  // the camera in front of +z: that wall is left out
  EXPECT_EQ(cutaway.faces, (std::array<bool, 6>{false, false, false, true, false, true}));
  EXPECT_EQ(cutaway.outset_m, (std::array<double, 6>{}));
  EXPECT_DOUBLE_EQ(cutaway.hi_m[2], 1.2);
  const BoxCut glass = faces(R"(, "walls": {"style": "glass"})");
  EXPECT_EQ(glass.faces, (std::array<bool, 6>{true, true, false, true, true, true}));
  EXPECT_GT(glass.outset_m[0], 0);
  EXPECT_LT(glass.outset_m[0], 0.01) << "the water past a pane must stay thin";
  EXPECT_EQ(glass.outset_m[3], 0);
  // With "none" the ground lies on the floor (domain.min.y): the liquid goes on into it there.
  const BoxCut none = faces(R"(, "walls": {"style": "none"})");
  EXPECT_EQ(none.faces, (std::array<bool, 6>{true, true, false, true, true, true}));
  const BoxCut no_ground = faces(R"(, "walls": {"style": "none"}, "ground": {"enabled": false})");
  EXPECT_EQ(no_ground.faces, (std::array<bool, 6>{true, true, true, true, true, true}));
  EXPECT_NE(cutaway.tag(), glass.tag());
  EXPECT_EQ(BoxCut().tag(), "none");
  EXPECT_FALSE(faces("", false).any());
}

}  // namespace
}  // namespace vslsph::render
