#include "render/render_settings.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "render/framing.h"
#include "sim/json_reader.h"

namespace vslsph::render {

namespace {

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

namespace {

/// The ground's defaults follow the walls: a plain ground under the floor slab
/// when walls are drawn, a checker at the domain's floor otherwise.
void default_ground(const Box3f& b, RenderSettings* s) {
  const Vec3f extent = b.hi - b.lo;
  GroundDesc& g = s->ground;
  if (s->walls.style != WallStyle::kNone) {
    g.height_m = b.lo.y() - s->walls.thickness_m;
    g.material = Material();
    g.material.kind = MaterialKind::kDiffuse;
    g.material.color = Rgb(0.30f, 0.29f, 0.27f);
  } else {
    g.height_m = b.lo.y();
    g.material = s->walls.floor;
  }
  g.material.checker_size_m = g.material.kind == MaterialKind::kChecker ? std::max(extent.maxCoeff(), 1e-3f) / 16 : 0;
}

}  // namespace

RenderSettings default_render_settings(const Scene& scene) {
  RenderSettings s;
  const Box3f b = domain_box(scene);
  const Vec3f extent = b.hi - b.lo;
  s.camera = default_camera(scene, 40, s.width, s.height);
  s.walls.style = scene.dimension == 3 && scene.domain_walls ? WallStyle::kCutaway : WallStyle::kNone;
  s.walls.lo = b.lo;
  s.walls.hi = b.hi;
  s.walls.thickness_m = std::max(0.015f * extent.norm(), 1e-4f);
  s.walls.wall.color = Rgb(0.55f, 0.56f, 0.58f);
  s.walls.floor.kind = MaterialKind::kChecker;
  s.walls.floor.color = Rgb(0.62f, 0.62f, 0.60f);
  s.walls.floor.color2 = Rgb(0.30f, 0.30f, 0.29f);
  s.walls.floor.checker_size_m = std::max(extent.maxCoeff(), 1e-3f) / 16;
  s.walls.glass.kind = MaterialKind::kThinGlass;
  s.walls.glass.ior = 1.5f;
  s.walls.glass.color = Rgb(0.92f, 0.96f, 0.94f);
  default_ground(b, &s);
  s.water.kind = MaterialKind::kDielectric;
  s.water.ior = 1.33f;
  s.water.absorption_per_m = Rgb(1.6f, 0.45f, 0.25f);
  s.spray.color = Rgb(0.85f, 0.88f, 0.90f);
  s.obstacles.resize(scene.obstacles.size());
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    s.obstacles[i].material.color = Rgb(0.6f, 0.6f, 0.6f);
    s.obstacles[i].field = "render.obstacles[" + std::to_string(i) + "]";
  }
  return s;
}

RenderSettings parse_render_settings(const Scene& scene, int width, int height) {
  RenderSettings s = default_render_settings(scene);
  const auto frame_default = [&] {
    s.camera = default_camera(scene, s.camera.fov_y_deg, s.width, s.height);
  };
  JsonObject root(scene.json, "", scene.file);
  if (!root.has("render")) {
    if (width > 0 || height > 0) {
      s.width = width > 0 ? width : s.width;
      s.height = height > 0 ? height : s.height;
      frame_default();
    }
    return s;
  }
  JsonObject r = root.object("render");
  s.width = int(r.integer("width", s.width, 2, 16384));
  s.height = int(r.integer("height", s.height, 2, 16384));
  if (width > 0) s.width = width;
  if (height > 0) s.height = height;
  s.spp = int(r.integer("spp", s.spp, 1, 65536));
  s.seed = std::uint64_t(r.integer("seed", long(s.seed), 0, 1L << 62));
  s.max_depth = int(r.integer("max_depth", s.max_depth, 1, 64));
  s.exposure = float(r.positive("exposure", s.exposure));
  const std::string tone = r.choice("tone_map", "aces", {"aces", "reinhard", "clamp"});
  s.tone_map = tone == "aces" ? ToneMap::kAces : tone == "reinhard" ? ToneMap::kReinhard : ToneMap::kClamp;
  if (r.has("camera")) {
    JsonObject c = r.object("camera");
    const bool placed = c.has("position") || c.has("look_at");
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
    const Box3f reach = fluid_reach_box(scene);
    if (placed && visible_fraction(s.camera, s.width, s.height, reach) <= 0)
      c.fail(c.has("look_at") ? "look_at" : "position",
             fmt::format("the camera sees none of the box the fluid and obstacles occupy, [{:g}, {:g}, {:g}] to "
                         "[{:g}, {:g}, {:g}] m: point it there (or drop position and look_at for the default)",
                         reach.lo.x(), reach.lo.y(), reach.lo.z(), reach.hi.x(), reach.hi.y(), reach.hi.z()));
    if (!placed) frame_default();  // e.g. only fov given
  } else {
    frame_default();  // for this image size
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
  if (r.has("spray")) {
    JsonObject o = r.object("spray");
    s.spray = parse_material(o, s.spray, false);
    s.spray_radius_scale = float(o.positive("radius_scale", s.spray_radius_scale));
    if (s.spray_radius_scale > 4) o.fail("radius_scale", "expected a factor in (0, 4] on the spray points' radius");
    o.finish();
  }
  if (r.has("walls")) {
    JsonObject o = r.object("walls");
    const std::string style = o.choice("style", s.walls.style == WallStyle::kNone ? "none" : "cutaway",
                                       {"none", "cutaway", "glass"});
    s.walls.style = style == "none" ? WallStyle::kNone : style == "glass" ? WallStyle::kGlass : WallStyle::kCutaway;
    s.walls.wall.color = read_color(o, "color", s.walls.wall.color);
    if ((s.walls.wall.color > 1).any()) o.fail("color", "expected reflectances in [0, 1]");
    s.walls.thickness_m = float(o.positive("thickness", s.walls.thickness_m));
    s.walls.glass.color = read_color(o, "glass_tint", s.walls.glass.color);
    if ((s.walls.glass.color > 1).any()) o.fail("glass_tint", "expected transmittances in [0, 1]");
    o.finish();
    default_ground(domain_box(scene), &s);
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
    d.color_given = o.has("color");
    d.material = parse_material(o, d.material, false);
    const std::string texture = o.string("texture", "");
    if (!texture.empty()) d.texture_path = texture[0] == '/' ? texture : scene_folder(scene) + texture;
    o.finish();
  }
  r.finish();
  return s;
}

}  // namespace vslsph::render
