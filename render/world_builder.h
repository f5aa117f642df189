#pragma once
// Assembles a RenderWorld from the render settings: the fluid surface mesh
// (water material), the obstacle meshes (diffuse colour or texture) and the
// ground plane (a large checker or plain quad at ground.height_m).

#include <memory>
#include <vector>

#include "render/integrator.h"
#include "sim/scene.h"

namespace vslsph::render {

/// Obstacle meshes and textures loaded once for a whole sequence.
struct ObstacleAssets {
  std::vector<TriangleMesh> meshes;  ///< world space, one per scene obstacle
  std::vector<Image> textures;       ///< one per obstacle (empty image: no texture)
};

/// The scene's obstacles (already loaded and transformed by the scene
/// loader) as render meshes; a textured obstacle's file is re-read with its
/// texture coordinates and the scene's transform. Throws std::runtime_error
/// naming the file and field.
ObstacleAssets load_obstacles(const Scene& scene, const RenderSettings& s);

/// A scene mesh (double precision) as a render mesh.
TriangleMesh to_render_mesh(const TriMesh& mesh);

/// Builds and commits the world; `fluid` may be empty (no water in the frame).
std::unique_ptr<RenderWorld> build_world(const RenderSettings& s, const TriangleMesh& fluid,
                                         const ObstacleAssets& obstacles);

}  // namespace vslsph::render
