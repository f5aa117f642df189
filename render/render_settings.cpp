#include "render/render_settings.h"

#include <algorithm>
#include <cmath>

#include "sim/json_reader.h"

namespace vslsph::render {

namespace {

struct DomainBox {
  Vec3f lo, hi;
};

DomainBox domain_box(const Scene& scene) {
  DomainBox b{Vec3f::Zero(), Vec3f::Ones()};
  for (int k = 0; k < int(scene.domain.min.size()) && k < 3; ++k) {
    b.lo[k] = float(scene.domain.min[k]);
    b.hi[k] = float(scene.domain.max[k]);
  }
  if (scene.dimension == 2) {  // a slab as deep as the domain is tall, for framing
    b.lo.z() = 0;
    b.hi.z() = 0;
  }
  return b;
}

Material parse_material(JsonObject& o, Material m, bool dielectric) {
  if (dielectric) {
    m.ior = float(o.positive("ior", m.ior));
    if (m.ior < 1) o.fail("ior", "expected an index of refraction >= 1");
    m.absorption_per_m = read_color(o, "absorption", m.absorption_per_m);
  } else {
    m.color = read_color(o, "color", m.color);
    if ((m.color > 1).any()) o.fail("color", "expected reflectances in [0, 1]");
  }
  return m;
}

}  // namespace

Rgb read_color(JsonObject& obj, const std::string& key, const Rgb& fallback) {
  const std::vector<Real> v = obj.numbers(key, 3, {fallback[0], fallback[1], fallback[2]});
  for (Real x : v)
    if (x < 0) obj.fail(key, "expected 3 numbers >= 0 (linear RGB)");
  return Rgb(float(v[0]), float(v[1]), float(v[2]));
}

Vec3f read_vec3(JsonObject& obj, const std::string& key, const Vec3f& fallback) {
  const std::vector<Real> v = obj.numbers(key, 3, {fallback[0], fallback[1], fallback[2]});
  return Vec3f(float(v[0]), float(v[1]), float(v[2]));
}

std::string scene_folder(const Scene& scene) {
  const auto slash = scene.file.rfind('/');
  return slash == std::string::npos ? std::string() : scene.file.substr(0, slash + 1);
}

RenderSettings default_render_settings(const Scene& scene) {
  RenderSettings s;
  const DomainBox b = domain_box(scene);
  const Vec3f center = 0.5f * (b.lo + b.hi);
  const Vec3f extent = b.hi - b.lo;
  const float radius = std::max(0.5f * extent.norm(), 1e-3f);
  s.camera.fov_y_deg = 40;
  // Far enough that the domain's bounding sphere fits the narrower field of view.
  const float aspect = float(s.width) / float(s.height);
  const float half_fov = 0.5f * s.camera.fov_y_deg * 3.14159265f / 180.0f;
  const float half_narrow = std::min(half_fov, std::atan(std::tan(half_fov) * aspect));
  const float distance = 0.9f * radius / std::sin(half_narrow);
  s.camera.look_at = Vec3f(center.x(), b.lo.y() + 0.35f * extent.y(), center.z());
  s.camera.position = s.camera.look_at + distance * Vec3f(0.25f, 0.45f, 1.0f).normalized();
  s.ground.height_m = b.lo.y();
  s.ground.material.kind = MaterialKind::kChecker;
  s.ground.material.color = Rgb(0.62f, 0.62f, 0.60f);
  s.ground.material.color2 = Rgb(0.30f, 0.30f, 0.29f);
  s.ground.material.checker_size_m = std::max(extent.maxCoeff(), 1e-3f) / 16;
  s.water.kind = MaterialKind::kDielectric;
  s.water.ior = 1.33f;
  s.water.absorption_per_m = Rgb(1.6f, 0.45f, 0.25f);
  s.obstacles.resize(scene.obstacles.size());
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    s.obstacles[i].material.color = Rgb(0.6f, 0.6f, 0.6f);
    s.obstacles[i].field = "render.obstacles[" + std::to_string(i) + "]";
  }
  return s;
}

RenderSettings parse_render_settings(const Scene& scene) {
  RenderSettings s = default_render_settings(scene);
  JsonObject root(scene.json, "", scene.file);
  if (!root.has("render")) return s;
  JsonObject r = root.object("render");
  s.width = int(r.integer("width", s.width, 2, 16384));
  s.height = int(r.integer("height", s.height, 2, 16384));
  s.spp = int(r.integer("spp", s.spp, 1, 65536));
  s.seed = std::uint64_t(r.integer("seed", long(s.seed), 0, 1L << 62));
  s.max_depth = int(r.integer("max_depth", s.max_depth, 1, 64));
  s.exposure = float(r.positive("exposure", s.exposure));
  const std::string tone = r.choice("tone_map", "aces", {"aces", "reinhard", "clamp"});
  s.tone_map = tone == "aces" ? ToneMap::kAces : tone == "reinhard" ? ToneMap::kReinhard : ToneMap::kClamp;
  if (r.has("camera")) {
    JsonObject c = r.object("camera");
    s.camera.position = read_vec3(c, "position", s.camera.position);
    s.camera.look_at = read_vec3(c, "look_at", s.camera.look_at);
    s.camera.up = read_vec3(c, "up", s.camera.up);
    s.camera.fov_y_deg = float(c.positive("fov", s.camera.fov_y_deg));
    if (s.camera.fov_y_deg >= 179) c.fail("fov", "expected a vertical field of view in (0, 179) degrees");
    const Vec3f forward = s.camera.look_at - s.camera.position;
    if (forward.norm() <= 0) c.fail("look_at", "expected a point different from camera.position");
    if (forward.normalized().cross(s.camera.up.normalized()).norm() < 1e-4f)
      c.fail("up", "expected a direction not parallel to the view direction");
    c.finish();
  }
  if (r.has("sun")) {
    JsonObject o = r.object("sun");
    const Vec3f d = read_vec3(o, "direction", s.sun.direction);
    if (d.norm() <= 0) o.fail("direction", "expected a non-zero direction towards the sun");
    s.sun.direction = d.normalized();
    s.sun.irradiance = read_color(o, "irradiance", s.sun.irradiance);
    s.sun.angular_radius_deg = float(o.positive("angular_radius", s.sun.angular_radius_deg));
    o.finish();
  }
  if (r.has("sky")) {
    JsonObject o = r.object("sky");
    s.sky.zenith = read_color(o, "zenith", s.sky.zenith);
    s.sky.horizon = read_color(o, "horizon", s.sky.horizon);
    s.sky.ground = read_color(o, "ground", s.sky.ground);
    o.finish();
  }
  if (r.has("water")) {
    JsonObject o = r.object("water");
    s.water = parse_material(o, s.water, true);
    o.finish();
  }
  if (r.has("ground")) {
    JsonObject o = r.object("ground");
    s.ground.enabled = o.boolean("enabled", s.ground.enabled);
    s.ground.height_m = float(o.number("height", s.ground.height_m));
    s.ground.material = parse_material(o, s.ground.material, false);
    s.ground.material.color2 = read_color(o, "color2", s.ground.material.color2);
    if ((s.ground.material.color2 > 1).any()) o.fail("color2", "expected reflectances in [0, 1]");
    s.ground.material.checker_size_m = float(o.positive("checker_size", s.ground.material.checker_size_m, true));
    s.ground.material.kind = s.ground.material.checker_size_m > 0 ? MaterialKind::kChecker : MaterialKind::kDiffuse;
    o.finish();
  }
  const std::vector<JsonObject> looks = r.objects("obstacles", false);
  if (looks.size() > s.obstacles.size())
    r.fail("obstacles", "expected at most one entry per scene obstacle (" + std::to_string(s.obstacles.size()) +
                            "), got " + std::to_string(looks.size()));
  for (std::size_t i = 0; i < looks.size(); ++i) {
    JsonObject o = looks[i];
    ObstacleLook& d = s.obstacles[i];
    d.field = o.path();
    d.material = parse_material(o, d.material, false);
    const std::string texture = o.string("texture", "");
    if (!texture.empty()) d.texture_path = texture[0] == '/' ? texture : scene_folder(scene) + texture;
    o.finish();
  }
  r.finish();
  return s;
}

}  // namespace vslsph::render
