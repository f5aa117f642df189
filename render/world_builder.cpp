#include "render/world_builder.h"

#include <algorithm>
#include <stdexcept>

#include "render/mesh_io.h"
#include "sim/mesh/mesh_desc.h"

namespace vslsph::render {

TriangleMesh to_render_mesh(const TriMesh& m) {
  TriangleMesh out;
  out.vertices.reserve(m.vertices.size());
  for (const Vec3& v : m.vertices) out.vertices.push_back(v.cast<float>());
  for (const auto& t : m.triangles) out.triangles.push_back({t[0], t[1], t[2]});
  compute_vertex_normals(&out);
  return out;
}

ObstacleAssets load_obstacles(const Scene& scene, const RenderSettings& s) {
  ObstacleAssets a;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const MeshRef& ref = scene.obstacles[i].mesh;
    const ObstacleLook& look = s.obstacles[i];
    Image texture;
    TriangleMesh m;
    if (look.texture_path.empty()) {
      m = to_render_mesh(*ref.mesh);
    } else {
      try {
        m = load_mesh(ref.path);
        texture = load_texture(look.texture_path);
      } catch (const std::exception& e) {
        throw std::runtime_error(look.field + ".texture: " + e.what());
      }
      if (m.uv.empty()) throw std::runtime_error(look.field + ".texture: " + ref.path + " has no texture coordinates");
      for (Vec3f& v : m.vertices) v = ref.transform.apply(v.cast<Real>()).cast<float>();
      if (ref.transform.rotation.determinant() * ref.transform.scale.prod() < 0)
        for (auto& t : m.triangles) std::swap(t[1], t[2]);
      compute_vertex_normals(&m);
    }
    a.meshes.push_back(std::move(m));
    a.textures.push_back(std::move(texture));
  }
  return a;
}

std::unique_ptr<RenderWorld> build_world(const RenderSettings& s, const TriangleMesh& fluid,
                                         const ObstacleAssets& obstacles) {
  auto w = std::make_unique<RenderWorld>();
  w->materials.push_back(s.water);
  if (!fluid.empty()) w->rays.add_mesh(fluid, 0, true);
  for (std::size_t i = 0; i < obstacles.meshes.size(); ++i) {
    Material m = i < s.obstacles.size() ? s.obstacles[i].material : Material();
    if (obstacles.textures[i].width > 0) {
      m.texture = int(w->textures.size());
      w->textures.push_back(obstacles.textures[i]);
    }
    w->materials.push_back(m);
    w->rays.add_mesh(obstacles.meshes[i], int(w->materials.size()) - 1, false);
  }
  // Scene scale from the camera's distance and the geometry (ray offsets, ground size).
  Vec3f lo = s.camera.look_at, hi = s.camera.look_at;
  if (w->rays.triangle_count() > 0) w->rays.bounds(&lo, &hi);
  lo = lo.cwiseMin(s.camera.position);
  hi = hi.cwiseMax(s.camera.position);
  const float size = std::max((hi - lo).norm(), 1e-3f);
  w->ray_epsilon_m = 2e-5f * size;
  if (s.ground.enabled) {
    w->materials.push_back(s.ground.material);
    const float half = 100 * size;
    const Vec3f c(s.camera.look_at.x() - half, s.ground.height_m, s.camera.look_at.z() - half);
    // Edges z then x: normal (0, 0, 1) x (1, 0, 0) = +Y.
    w->rays.add_mesh(make_quad(c, Vec3f(0, 0, 2 * half), Vec3f(2 * half, 0, 0)), int(w->materials.size()) - 1, false);
  }
  w->rays.commit();
  return w;
}

}  // namespace vslsph::render
