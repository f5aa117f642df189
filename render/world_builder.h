#pragma once
// Assembles a RenderWorld from the render settings: the fluid surface mesh
// (water material), the obstacle meshes (diffuse colour or texture) and the
// ground plane (a large checker or plain quad at ground.height_m).

#include <memory>
#include <vector>

#include "render/integrator.h"
#include "sim/scene.h"
#include "surface/box_cut.h"

namespace vslsph::render {

/// Obstacle meshes and textures loaded once for a whole sequence.
struct ObstacleAssets {
  std::vector<TriangleMesh> meshes;  ///< world space; one per scene obstacle, or one per material of its file
  std::vector<Image> textures;       ///< one per mesh (empty image, or absent: no texture)
  std::vector<Material> materials;   ///< one per mesh; absent: render.obstacles[i] for mesh i
};

/// The scene's obstacles as render meshes with their materials. Per
/// obstacle, in this order: render.obstacles[i].texture (the file re-read
/// with its texture coordinates); render.obstacles[i].color over the whole
/// mesh; the mesh file's own materials (an OBJ's .mtl: Kd colour, map_Kd
/// texture), one render mesh per material; grey. The scene's transform is
/// applied. A missing .mtl or texture file throws std::runtime_error naming
/// the field ("obstacles[0].mesh") and the file.
ObstacleAssets load_obstacles(const Scene& scene, const RenderSettings& s);

/// A scene mesh (double precision) as a render mesh.
TriangleMesh to_render_mesh(const TriMesh& mesh);

/// The domain walls as render.walls asks (none, cut-away solid walls, glass
/// panes), each with its material appended to `materials` (render_settings.h,
/// WallsDesc). The floor slab is drawn whenever walls are.
void add_walls(const RenderSettings& s, RenderWorld* world);

/// The domain faces drawn as nothing (render.walls): the top; with "cutaway"
/// the side walls left out for the camera; with "glass" the panes' faces too
/// (the water reaching a few ray offsets past them); with "none" all six but
/// the floor where the ground is drawn on it. The
/// surface stage cuts the renderer's meshes there (BoxCut), since it carries
/// the liquid into the solids it rests on. Empty without domain walls.
BoxCut undrawn_domain_faces(const Scene& scene, const RenderSettings& s);

/// Builds and commits the world; `fluid` may be empty (no water in the frame).
/// `spray`: sphere points (centre, radius in m) drawn with s.spray.
std::unique_ptr<RenderWorld> build_world(const RenderSettings& s, const TriangleMesh& fluid,
                                         const ObstacleAssets& obstacles,
                                         const std::vector<Eigen::Vector4f>& spray = {});

}  // namespace vslsph::render
