// A sphere on a plane under a sun: the rendered image's mean, the sphere's
// coverage and the shadow's position and size are compared with an
// expectation computed here from the geometry alone (analytic ray-sphere and
// ray-plane intersections, Lambert's law), not with a stored image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "render/camera.h"
#include "render/image.h"
#include "render/integrator.h"
#include "render/world_builder.h"

namespace vslsph::render {
namespace {

constexpr float kPi = 3.14159265358979f;

/// Distance along a unit ray to a sphere, or -1.
float hit_sphere(const Vec3f& o, const Vec3f& d, const Vec3f& c, float r) {
  const Vec3f oc = o - c;
  const float b = oc.dot(d), q = oc.squaredNorm() - r * r, disc = b * b - q;
  if (disc < 0) return -1;
  const float t = -b - std::sqrt(disc);
  return t > 1e-6f ? t : (-b + std::sqrt(disc) > 1e-6f ? -b + std::sqrt(disc) : -1);
}

struct SphereScene {
  RenderSettings s;
  Vec3f center{0, 0.5f, 0};
  float radius = 0.5f;
  Rgb sphere_albedo{0.8f, 0.2f, 0.2f};
  float ground_albedo = 0.5f;
  float irradiance = 2;
};

SphereScene make_setup(int size, int spp) {
  SphereScene u;
  u.s.width = u.s.height = size;
  u.s.spp = spp;
  u.s.camera.position = Vec3f(0, 10, 0);
  u.s.camera.look_at = Vec3f(0, 0, 0);
  u.s.camera.up = Vec3f(0, 0, -1);
  u.s.camera.fov_y_deg = 16;
  u.s.sun.direction = Vec3f(1, 1, 0).normalized();
  u.s.sun.irradiance = Rgb::Constant(u.irradiance);
  u.s.sky.zenith = u.s.sky.horizon = u.s.sky.ground = Rgb::Zero();
  u.s.ground.enabled = true;
  u.s.ground.height_m = 0;
  u.s.ground.material.kind = MaterialKind::kDiffuse;
  u.s.ground.material.color = Rgb::Constant(u.ground_albedo);
  return u;
}

std::unique_ptr<RenderWorld> make_world(const SphereScene& u) {
  // The sphere as an "obstacle" with its own diffuse colour.
  RenderSettings s = u.s;
  ObstacleLook look;
  look.material.color = u.sphere_albedo;
  s.obstacles = {look};
  ObstacleAssets a;
  a.meshes.push_back(make_sphere(u.center, u.radius, 96));
  a.textures.emplace_back();
  return build_world(s, TriangleMesh(), a);
}

/// Writes the image as a PNG when VSLSPH_TEST_IMAGES names a folder (to look at it).
void maybe_save(const Image& img, const std::string& name, float exposure) {
  if (const char* dir = std::getenv("VSLSPH_TEST_IMAGES")) write_png(std::string(dir) + "/" + name, tone_map(img, exposure, ToneMap::kClamp));
}

enum Kind { kSphere, kLit, kShadow };

/// The analytic radiance (red channel, W/(m^2 sr)) and kind at pixel coordinates.
float expected_radiance(const SphereScene& u, const Camera& cam, float x, float y, Kind* kind) {
  const Vec3f o = cam.position(), d = cam.direction(x, y);
  const Vec3f sun = u.s.sun.direction;
  const float ts = hit_sphere(o, d, u.center, u.radius);
  if (ts > 0) {
    *kind = kSphere;
    const Vec3f n = (o + ts * d - u.center) / u.radius;
    return u.sphere_albedo[0] / kPi * u.irradiance * std::max(0.0f, n.dot(sun));
  }
  const float tg = -o.y() / d.y();
  const Vec3f p = o + tg * d;
  const bool shadowed = hit_sphere(p, sun, u.center, u.radius) > 0;
  *kind = shadowed ? kShadow : kLit;
  return shadowed ? 0 : u.ground_albedo / kPi * u.irradiance * sun.y();
}

TEST(ReferenceScene, SphereOnPlaneMatchesGeometry) {
  const int size = 96;
  const SphereScene u = make_setup(size, 16);
  const auto world = make_world(u);
  RenderStats stats;
  const Image img = render_image(*world, u.s, 1, &stats);  // sun only
  // The same view under a uniform sky and no sun: every sphere pixel is red,
  // its unlit half too (coverage), the ground grey.
  SphereScene sky_lit = u;
  sky_lit.s.sun.irradiance = Rgb::Zero();
  sky_lit.s.sky.zenith = sky_lit.s.sky.horizon = Rgb::Ones();
  const Image ids = render_image(*world, sky_lit.s, 1, nullptr);
  const Camera cam(u.s.camera, size, size);

  // Expectation on a 4x4 sub-pixel grid.
  double expected_sum = 0, sphere_px = 0, shadow_px = 0, shadow_x = 0, shadow_y = 0;
  double got_sum = 0, got_sphere = 0, got_shadow = 0, got_shadow_x = 0, got_shadow_y = 0;
  const float lit = u.ground_albedo / kPi * u.irradiance * u.s.sun.direction.y();
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      int n_sphere = 0, n_shadow = 0;
      double value = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          Kind k;
          value += expected_radiance(u, cam, x + (i + 0.5f) / 4, y + (j + 0.5f) / 4, &k) / 16;
          n_sphere += k == kSphere;
          n_shadow += k == kShadow;
        }
      expected_sum += value;
      sphere_px += n_sphere / 16.0;
      shadow_px += n_shadow / 16.0;
      shadow_x += (x + 0.5) * n_shadow / 16.0;
      shadow_y += (y + 0.5) * n_shadow / 16.0;
      const Rgb& p = img.at(x, y);
      got_sum += p[0];
      // Classify the rendered pixel: the sphere is red under the sky, the ground grey; the shadow is black.
      const Rgb& q = ids.at(x, y);
      const bool is_sphere = q[0] > 2 * q[1];
      got_sphere += is_sphere;
      const bool is_shadow = !is_sphere && p[0] < 0.5f * lit;
      got_shadow += is_shadow;
      got_shadow_x += is_shadow * (x + 0.5);
      got_shadow_y += is_shadow * (y + 0.5);
    }
  maybe_save(img, "sphere_on_plane_sun.png", 1.5f);
  maybe_save(ids, "sphere_on_plane_sky.png", 1.0f);
  std::printf("mean %.4f / %.4f, sphere %.0f / %.1f px, shadow %.0f / %.1f px at (%.2f, %.2f) / (%.2f, %.2f)\n",
              got_sum / (size * size), expected_sum / (size * size), got_sphere, sphere_px, got_shadow, shadow_px,
              got_shadow_x / got_shadow, got_shadow_y / got_shadow, shadow_x / shadow_px, shadow_y / shadow_px);
  // Mean radiance of the red channel within 1.5 %.
  EXPECT_NEAR(got_sum / expected_sum, 1.0, 0.015) << "mean " << got_sum / (size * size) << " vs expected "
                                                   << expected_sum / (size * size);
  // Sphere coverage (pixels) within 2 %.
  EXPECT_GT(sphere_px, 0.05 * size * size);
  EXPECT_NEAR(got_sphere / sphere_px, 1.0, 0.02) << got_sphere << " sphere pixels vs " << sphere_px;
  // Visible shadow: area within 6 %, centroid within 1 pixel.
  ASSERT_GT(shadow_px, 50);
  EXPECT_NEAR(got_shadow / shadow_px, 1.0, 0.06) << got_shadow << " shadow pixels vs " << shadow_px;
  EXPECT_NEAR(got_shadow_x / got_shadow, shadow_x / shadow_px, 1.0);
  EXPECT_NEAR(got_shadow_y / got_shadow, shadow_y / shadow_px, 1.0);
  // The shadow lies on the side away from the sun (-x: left in this top view).
  EXPECT_LT(got_shadow_x / got_shadow, size / 2.0 - 0.3 * size / 2.0);
  EXPECT_EQ(stats.primary_rays, std::uint64_t(size) * size * 16);
}

TEST(ReferenceScene, SkyDomeOcclusionMatchesFormFactor) {
  // Sun off, uniform white sky: ground radiance = albedo * L * (1 - F), with
  // F = R^3 / (x^2 + R^2)^(3/2) the form factor from a ground point at
  // horizontal distance x from the contact point to the sphere resting on it.
  const int size = 64;
  SphereScene u = make_setup(size, 64);
  u.s.sun.irradiance = Rgb::Zero();
  u.s.sky.zenith = u.s.sky.horizon = Rgb::Ones();
  const auto world = make_world(u);
  const Image img = render_image(*world, u.s, 1, nullptr);
  const Camera cam(u.s.camera, size, size);
  maybe_save(img, "sphere_on_plane_ao.png", 1.0f);
  // Average over rings of ground pixels at distance bins from the contact point.
  const float edges[] = {0.55f, 0.7f, 0.9f, 1.2f};
  for (int b = 0; b + 1 < 4; ++b) {
    double got = 0, want = 0;
    int n = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const Vec3f o = cam.position(), d = cam.direction(x + 0.5f, y + 0.5f);
        if (hit_sphere(o, d, u.center, u.radius) > 0) continue;
        const Vec3f p = o - o.y() / d.y() * d;
        const float r = std::hypot(p.x(), p.z());
        if (r < edges[b] || r >= edges[b + 1]) continue;
        const float f = std::pow(u.radius, 3.0f) / std::pow(r * r + u.radius * u.radius, 1.5f);
        want += u.ground_albedo * (1 - f);
        got += img.at(x, y)[1];
        ++n;
      }
    ASSERT_GT(n, 20);
    std::printf("ring %.2f-%.2f m: %d px, rendered %.4f, form factor %.4f\n", edges[b], edges[b + 1], n, got / n, want / n);
    EXPECT_NEAR(got / want, 1.0, 0.03) << "ring " << edges[b] << "-" << edges[b + 1] << " m: " << got / n << " vs "
                                       << want / n;
  }
}

TEST(ReferenceScene, SameSeedSameImageOtherSeedOtherNoise) {
  SphereScene u = make_setup(24, 4);
  u.s.sky.zenith = u.s.sky.horizon = Rgb::Ones();
  const auto world = make_world(u);
  const Image a = render_image(*world, u.s, 3, nullptr);
  const Image b = render_image(*world, u.s, 3, nullptr);
  u.s.seed = 2;
  const Image c = render_image(*world, u.s, 3, nullptr);
  int differ_ab = 0, differ_ac = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    differ_ab += (a.pixels[i] != b.pixels[i]).any();
    differ_ac += (a.pixels[i] != c.pixels[i]).any();
  }
  EXPECT_EQ(differ_ab, 0);
  EXPECT_GT(differ_ac, 10);  // sky sampling noise depends on the seed
}

}  // namespace
}  // namespace vslsph::render
