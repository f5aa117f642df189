#include "sim/mesh/mesh_desc.h"

#include <fmt/format.h>

#include <filesystem>

#include "sim/json_reader.h"
#include "sim/mesh/mesh_loader.h"

namespace vslsph {

MeshRef read_mesh_ref(JsonObject& obj, const std::string& scene_dir) {
  MeshRef ref;
  ref.field = obj.path();
  const std::string file = obj.string("mesh", "");
  if (file.empty()) obj.fail("mesh", "missing (expected a mesh file name, relative to the scene file's folder)");
  const std::filesystem::path p(file);
  ref.path = p.is_absolute() ? file : (std::filesystem::path(scene_dir) / p).lexically_normal().string();

  if (obj.has("scale")) {
    const nlohmann::json& raw = obj.raw("scale");
    if (raw.is_number()) {
      ref.transform.scale = Vec3::Constant(obj.positive("scale", 1));
    } else {
      const std::vector<Real> s = obj.numbers("scale", 3, {1, 1, 1});
      for (Real v : s)
        if (!(v != 0)) obj.fail("scale", "expected non-zero scale factors");
      ref.transform.scale = Vec3(s[0], s[1], s[2]);
    }
  }
  if (obj.has("rotation")) {
    const nlohmann::json& raw = obj.raw("rotation");
    if (raw.is_object()) {
      JsonObject rot = obj.object("rotation");
      const std::vector<Real> axis = rot.required_numbers("axis", 3);
      const Vec3 a(axis[0], axis[1], axis[2]);
      if (!(a.norm() > 0)) rot.fail("axis", "expected a non-zero axis");
      const Real angle = rot.required_number("angle");
      rot.finish();
      ref.transform.rotation = rotation_from_axis_angle_degrees(a, angle);
    } else if (raw.is_array()) {
      const std::vector<Real> e = obj.numbers("rotation", 3, {0, 0, 0});
      ref.transform.rotation = rotation_from_euler_xyz_degrees(Vec3(e[0], e[1], e[2]));
    } else {
      obj.fail("rotation", "expected [rx, ry, rz] in degrees or {\"axis\": [x, y, z], \"angle\": degrees}, got " +
                               json_type_name(raw));
    }
  }
  const std::vector<Real> t = obj.numbers("translation", 3, {0, 0, 0});
  ref.transform.translation = Vec3(t[0], t[1], t[2]);

  const std::string field = obj.field("mesh");
  ref.digest = file_digest(ref.path, obj.file(), field);
  ref.mesh = std::make_shared<const TriMesh>(transformed(load_mesh(ref.path, obj.file(), field), ref.transform));
  return ref;
}

ObstacleDesc read_obstacle(JsonObject obj, const std::string& scene_dir) {
  ObstacleDesc o;
  o.mesh = read_mesh_ref(obj, scene_dir);
  o.mode = obj.choice("mode", "obstacle", {"obstacle", "container"}) == "container" ? ObstacleMode::kContainer
                                                                                   : ObstacleMode::kObstacle;
  obj.finish();
  return o;
}

std::string mesh_ref_key(const MeshRef& ref) {
  const MeshTransform& tf = ref.transform;
  std::string key = ref.digest;
  for (int i = 0; i < 3; ++i) key += fmt::format(" {:.17g}", tf.scale[i]);
  for (int i = 0; i < 9; ++i) key += fmt::format(" {:.17g}", tf.rotation(i / 3, i % 3));
  for (int i = 0; i < 3; ++i) key += fmt::format(" {:.17g}", tf.translation[i]);
  return key;
}

}  // namespace vslsph
