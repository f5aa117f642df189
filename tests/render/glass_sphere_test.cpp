// A solid glass ball in front of a wall, red above the ball's centre line and
// blue below: a ball lens (focal length n R / (2 (n - 1)) = 0.75 R for n = 1.5,
// measured from the centre) inverts a background farther than its focus, so the
// ball's upper half shows blue and its lower half red; around the ball the
// wall is seen directly. With n = 1 the ball must be invisible (control).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "render/camera.h"
#include "render/integrator.h"
#include "render/world_builder.h"

namespace vslsph::render {
namespace {

struct Glass {
  RenderSettings s;
  std::unique_ptr<RenderWorld> world;
};

Glass make_scene(float ior, int size) {
  Glass g;
  RenderSettings& s = g.s;
  s.width = s.height = size;
  s.spp = 4;
  s.camera.position = Vec3f(0, 0.5f, 5);
  s.camera.look_at = Vec3f(0, 0.5f, 0);
  s.camera.up = Vec3f(0, 1, 0);
  s.camera.fov_y_deg = 20;
  s.sun.irradiance = Rgb::Zero();
  s.sky.zenith = s.sky.horizon = s.sky.ground = Rgb::Ones();
  s.ground.enabled = false;
  s.water.kind = MaterialKind::kDielectric;
  s.water.ior = ior;
  s.water.absorption_per_m = Rgb::Zero();
  ObstacleLook red, blue;
  red.material.color = Rgb(0.8f, 0.05f, 0.05f);
  blue.material.color = Rgb(0.05f, 0.05f, 0.8f);
  s.obstacles = {red, blue};
  ObstacleAssets walls;
  // The wall at z = -1 (1.5 m behind the ball's centre), facing the camera (+z).
  walls.meshes.push_back(make_quad(Vec3f(-10, 0.5f, -1), Vec3f(20, 0, 0), Vec3f(0, 10, 0)));   // above y = 0.5
  walls.meshes.push_back(make_quad(Vec3f(-10, -9.5f, -1), Vec3f(20, 0, 0), Vec3f(0, 10, 0)));  // below
  walls.textures.resize(2);
  // The ball is the "water" surface: a dielectric of the given index.
  g.world = build_world(s, make_sphere(Vec3f(0, 0.5f, 0), 0.5f, 64), walls);
  return g;
}

/// Blue minus red at the pixel where the world point p projects.
float blue_minus_red(const Image& img, const Camera& cam, const Vec3f& p) {
  float x = 0, y = 0;
  EXPECT_TRUE(cam.project(p, &x, &y));
  const Rgb& c = img.at(int(x), int(y));
  return c[2] - c[0];
}

TEST(GlassSphere, RefractionFlipsTheBackground) {
  const int size = 64;
  const Glass g = make_scene(1.5f, size);
  const Image img = render_image(*g.world, g.s, 1, nullptr);
  if (const char* dir = std::getenv("VSLSPH_TEST_IMAGES"))
    write_png(std::string(dir) + "/glass_sphere.png", tone_map(img, 1.0f, ToneMap::kClamp));
  const Camera cam(g.s.camera, size, size);
  // Inside the ball's silhouette, 0.3 R above and below its centre (in the plane z = 0.3 facing the camera).
  const Vec3f up_in(0, 0.5f + 0.15f, 0.45f), down_in(0, 0.5f - 0.15f, 0.45f);
  // Beside the ball: the wall seen directly.
  const Vec3f up_out(0.7f, 0.65f, 0), down_out(0.7f, 0.35f, 0);
  EXPECT_GT(blue_minus_red(img, cam, up_in), 0.1f) << "upper half of the ball should show the lower (blue) wall";
  EXPECT_LT(blue_minus_red(img, cam, down_in), -0.1f) << "lower half of the ball should show the upper (red) wall";
  EXPECT_LT(blue_minus_red(img, cam, up_out), -0.1f) << "the wall above the centre line is red";
  EXPECT_GT(blue_minus_red(img, cam, down_out), 0.1f) << "the wall below the centre line is blue";
}

TEST(GlassSphere, IndexOneIsInvisible) {
  const int size = 64;
  const Glass g = make_scene(1.0f, size);
  const Image img = render_image(*g.world, g.s, 1, nullptr);
  const Camera cam(g.s.camera, size, size);
  EXPECT_LT(blue_minus_red(img, cam, Vec3f(0, 0.65f, 0.45f)), -0.1f) << "no refraction: the upper wall stays red";
  EXPECT_GT(blue_minus_red(img, cam, Vec3f(0, 0.35f, 0.45f)), 0.1f);
}

TEST(GlassSphere, FresnelReflectanceAtNormalIncidence) {
  // A camera ray hitting the ball head-on: reflectance ((n-1)/(n+1))^2 = 0.04
  // for n = 1.5. With the whole scene a uniform white sky (wall removed) and no
  // absorption, energy is conserved: the ball's centre pixel is exactly the sky.
  Glass g = make_scene(1.5f, 32);
  g.s.obstacles.clear();
  g.world = build_world(g.s, make_sphere(Vec3f(0, 0.5f, 0), 0.5f, 64), ObstacleAssets());
  const Image img = render_image(*g.world, g.s, 1, nullptr);
  const Rgb c = img.at(16, 16);
  EXPECT_NEAR(c[0], 1.0f, 0.02f);
  EXPECT_NEAR(c[2], 1.0f, 0.02f);
  // With absorption the transmitted part (~0.96 of it through ~1 m of glass) darkens by exp(-sigma d).
  g.s.water.absorption_per_m = Rgb(2.0f, 0.0f, 0.0f);
  const Image absorbed = render_image(*g.world, g.s, 1, nullptr);
  const Rgb a = absorbed.at(16, 16);
  EXPECT_NEAR(a[2], 1.0f, 0.02f);
  EXPECT_LT(a[0], 0.04f + 0.96f * 0.96f * std::exp(-2.0f * 0.9f));  // path >= 0.9 m through the centre
  EXPECT_GT(a[0], 0.04f);                                            // the reflected part remains
}

}  // namespace
}  // namespace vslsph::render
