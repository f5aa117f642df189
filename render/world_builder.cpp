#include "render/world_builder.h"

#include <array>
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

namespace {

/// `m` in the file's units to world space by the scene's transform (winding kept outward).
void place(const MeshTransform& t, TriangleMesh* m) {
  for (Vec3f& v : m->vertices) v = t.apply(v.cast<Real>()).cast<float>();
  if (t.rotation.determinant() * t.scale.prod() < 0)
    for (auto& tri : m->triangles) std::swap(tri[1], tri[2]);
  compute_vertex_normals(m);
}

}  // namespace

ObstacleAssets load_obstacles(const Scene& scene, const RenderSettings& s) {
  ObstacleAssets a;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const MeshRef& ref = scene.obstacles[i].mesh;
    const ObstacleLook& look = s.obstacles[i];
    const std::string field = (ref.field.empty() ? "obstacles[" + std::to_string(i) + "]" : ref.field) + ".mesh";
    std::vector<MeshPart> parts;
    try {
      parts = load_mesh_parts(ref.path);  // also checks the material files
    } catch (const std::exception& e) {
      throw std::runtime_error(field + ": " + e.what());
    }
    if (!look.texture_path.empty()) {
      TriangleMesh m;
      Image texture;
      try {
        m = load_mesh(ref.path);
        texture = load_texture(look.texture_path);
      } catch (const std::exception& e) {
        throw std::runtime_error(look.field + ".texture: " + e.what());
      }
      if (m.uv.empty()) throw std::runtime_error(look.field + ".texture: " + ref.path + " has no texture coordinates");
      place(ref.transform, &m);
      a.meshes.push_back(std::move(m));
      a.textures.push_back(std::move(texture));
      a.materials.push_back(look.material);
      continue;
    }
    bool file_materials = !look.color_given;
    if (file_materials) {
      file_materials = false;
      for (const MeshPart& p : parts) file_materials = file_materials || p.has_color || !p.texture_path.empty();
    }
    if (!file_materials) {
      a.meshes.push_back(to_render_mesh(*ref.mesh));
      a.textures.emplace_back();
      a.materials.push_back(look.material);
      continue;
    }
    for (MeshPart& p : parts) {
      Material m = look.material;
      if (p.has_color) m.color = p.color;
      Image texture;
      if (!p.texture_path.empty()) {
        try {
          texture = load_texture(p.texture_path);
        } catch (const std::exception& e) {
          throw std::runtime_error(field + ": " + e.what());
        }
      }
      place(ref.transform, &p.mesh);
      a.meshes.push_back(std::move(p.mesh));
      a.textures.push_back(std::move(texture));
      a.materials.push_back(m);
    }
  }
  return a;
}

namespace {

/// Secondary rays start this fraction of the scene's size off a surface (RenderWorld::ray_epsilon_m).
constexpr float kRayOffsetPerSceneSize = 2e-5f;

// The cut-away style's side walls, -x, +x, -z, +z: drawn unless the camera is beyond the wall's outer side.
std::array<bool, 4> cutaway_walls_drawn(const RenderSettings& s) {
  const Vec3f& eye = s.camera.position;
  const Vec3f lo = s.walls.lo, hi = s.walls.hi;
  return {eye.x() >= lo.x(), eye.x() <= hi.x(), eye.z() >= lo.z(), eye.z() <= hi.z()};
}

}  // namespace

BoxCut undrawn_domain_faces(const Scene& scene, const RenderSettings& s) {
  BoxCut cut;
  if (scene.dimension != 3 || !scene.domain_walls) return cut;  // no walls: the liquid is not carried into them
  for (int a = 0; a < 3; ++a) {
    cut.lo_m[a] = scene.domain.min[a];
    cut.hi_m[a] = scene.domain.max[a];
  }
  constexpr int kMinX = 0, kMaxX = 1, kMaxY = 3, kMinZ = 4, kMaxZ = 5;  // -y (2): the floor slab, drawn with walls
  const int side[4] = {kMinX, kMaxX, kMinZ, kMaxZ};
  cut.faces[kMaxY] = true;  // no ceiling is drawn
  switch (s.walls.style) {
    case WallStyle::kNone:
      cut.faces.fill(true);
      // Except the floor where the ground is drawn on it (at domain.min.y by default): the liquid
      // goes on into it, as into a floor slab.
      if (s.ground.enabled && s.ground.height_m > scene.domain.min[1] - 4 * scene.particle_radius) cut.faces[2] = false;
      break;
    case WallStyle::kCutaway: {
      const std::array<bool, 4> drawn = cutaway_walls_drawn(s);
      for (int k = 0; k < 4; ++k) cut.faces[side[k]] = !drawn[k];
      break;
    }
    case WallStyle::kGlass: {
      // A pane has no thickness: the water reaches past it by several ray offsets (build_world's
      // kRayOffsetPerSceneSize), so that a ray through the pane still enters the water, and a
      // strip that thin does not show.
      Vec3f lo = s.walls.lo.cwiseMin(s.camera.position), hi = s.walls.hi.cwiseMax(s.camera.position);
      const double outset = 5 * double(kRayOffsetPerSceneSize) * double((hi - lo).norm());
      for (int f : side) {
        cut.faces[f] = true;
        cut.outset_m[f] = outset;
      }
      break;
    }
  }
  return cut;
}

void add_walls(const RenderSettings& s, RenderWorld* w) {
  const WallsDesc& d = s.walls;
  if (d.style == WallStyle::kNone) return;
  const Vec3f lo = d.lo, hi = d.hi;
  const float t = d.thickness_m;
  w->materials.push_back(d.floor);
  w->rays.add_mesh(make_box(Vec3f(lo.x() - t, lo.y() - t, lo.z() - t), Vec3f(hi.x() + t, lo.y(), hi.z() + t)),
                   int(w->materials.size()) - 1, false);
  if (d.style == WallStyle::kGlass) {
    w->materials.push_back(d.glass);
    const int glass = int(w->materials.size()) - 1;
    const Vec3f up(0, hi.y() - lo.y(), 0);
    const Vec3f dx(hi.x() - lo.x(), 0, 0), dz(0, 0, hi.z() - lo.z());
    w->rays.add_mesh(make_quad(lo, dz, up), glass, false, true);                       // x = lo.x
    w->rays.add_mesh(make_quad(Vec3f(hi.x(), lo.y(), lo.z()), up, dz), glass, false, true);  // x = hi.x
    w->rays.add_mesh(make_quad(lo, up, dx), glass, false, true);                       // z = lo.z
    w->rays.add_mesh(make_quad(Vec3f(lo.x(), lo.y(), hi.z()), dx, up), glass, false, true);  // z = hi.z
    return;
  }
  w->materials.push_back(d.wall);
  const int wall = int(w->materials.size()) - 1;
  // A wall whose outer side faces the camera would hide the inside: leave it out.
  const std::array<bool, 4> drawn = cutaway_walls_drawn(s);
  if (drawn[0])
    w->rays.add_mesh(make_box(Vec3f(lo.x() - t, lo.y(), lo.z() - t), Vec3f(lo.x(), hi.y(), hi.z() + t)), wall, false);
  if (drawn[1])
    w->rays.add_mesh(make_box(Vec3f(hi.x(), lo.y(), lo.z() - t), Vec3f(hi.x() + t, hi.y(), hi.z() + t)), wall, false);
  if (drawn[2])
    w->rays.add_mesh(make_box(Vec3f(lo.x(), lo.y(), lo.z() - t), Vec3f(hi.x(), hi.y(), lo.z())), wall, false);
  if (drawn[3])
    w->rays.add_mesh(make_box(Vec3f(lo.x(), lo.y(), hi.z()), Vec3f(hi.x(), hi.y(), hi.z() + t)), wall, false);
}

std::unique_ptr<RenderWorld> build_world(const RenderSettings& s, const TriangleMesh& fluid,
                                         const ObstacleAssets& obstacles, const std::vector<Eigen::Vector4f>& spray) {
  auto w = std::make_unique<RenderWorld>();
  w->materials.push_back(s.water);
  if (!fluid.empty()) w->rays.add_mesh(fluid, 0, true);
  if (!spray.empty()) {
    w->materials.push_back(s.spray);
    w->rays.add_spheres(spray, int(w->materials.size()) - 1);
  }
  for (std::size_t i = 0; i < obstacles.meshes.size(); ++i) {
    Material m = i < obstacles.materials.size() ? obstacles.materials[i]
                 : i < s.obstacles.size()       ? s.obstacles[i].material
                                                : Material();
    if (i < obstacles.textures.size() && obstacles.textures[i].width > 0) {
      m.texture = int(w->textures.size());
      w->textures.push_back(obstacles.textures[i]);
    }
    w->materials.push_back(m);
    w->rays.add_mesh(obstacles.meshes[i], int(w->materials.size()) - 1, false);
  }
  add_walls(s, w.get());
  // Scene scale from the camera's distance and the geometry (ray offsets, ground size).
  Vec3f lo = s.camera.look_at, hi = s.camera.look_at;
  if (w->rays.triangle_count() > 0) w->rays.bounds(&lo, &hi);
  lo = lo.cwiseMin(s.camera.position);
  hi = hi.cwiseMax(s.camera.position);
  const float size = std::max((hi - lo).norm(), 1e-3f);
  w->ray_epsilon_m = kRayOffsetPerSceneSize * size;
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
