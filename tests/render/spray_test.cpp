// Spray points (surface.spray "points") are drawn as diffuse spheres of their
// radius with render.spray's colour. Under a uniform white sky of radiance 1
// and no sun, a convex Lambertian sphere sees the whole sky above every
// tangent plane, so each visible point has radiance equal to its albedo
// (cosine-weighted sky sampling then has zero variance); around it the sky.
#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/integrator.h"
#include "render/world_builder.h"

namespace vslsph::render {
namespace {

TEST(Spray, SpheresAreDiffuseBallsOfTheirRadius) {
  RenderSettings s;
  s.width = s.height = 64;
  s.spp = 4;
  s.camera.position = Vec3f(0, 0.5f, 5);
  s.camera.look_at = Vec3f(0, 0.5f, 0);
  s.camera.fov_y_deg = 20;
  s.sun.irradiance = Rgb::Zero();
  s.sky.zenith = s.sky.horizon = s.sky.ground = Rgb::Ones();
  s.ground.enabled = false;
  s.spray.color = Rgb(0.8f, 0.6f, 0.4f);
  const float radius = 0.4f;
  const auto world = build_world(s, TriangleMesh(), ObstacleAssets(), {Eigen::Vector4f(0, 0.5f, 0, radius)});
  EXPECT_EQ(world->rays.sphere_count(), 1u);
  const Image img = render_image(*world, s, 1, nullptr);
  const Camera cam(s.camera, s.width, s.height);
  auto pixel = [&](const Vec3f& p) {
    float x = 0, y = 0;
    EXPECT_TRUE(cam.project(p, &x, &y));
    return img.at(int(x), int(y));
  };
  const Rgb centre = pixel(Vec3f(0, 0.5f, radius));
  EXPECT_NEAR(centre[0], 0.8f, 0.01f);
  EXPECT_NEAR(centre[1], 0.6f, 0.01f);
  EXPECT_NEAR(centre[2], 0.4f, 0.01f);
  const Rgb inside = pixel(Vec3f(0.85f * radius, 0.5f, 0));  // near the silhouette, still on the ball
  EXPECT_NEAR(inside[2], 0.4f, 0.02f);
  const Rgb outside = pixel(Vec3f(1.15f * radius, 0.5f, 0));  // beside it: the sky
  EXPECT_NEAR(outside[2], 1.0f, 0.01f);
}

}  // namespace
}  // namespace vslsph::render
