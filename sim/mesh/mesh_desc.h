#pragma once
// The scene's mesh references: obstacles and containers ("obstacles": [...])
// and fluid filled from closed meshes ("fluid": [{"mesh": ...}]). Phase one of
// scene loading reads them here; the mesh files are loaded (and checked) at
// that point, so `vslsph check` reports a bad mesh file.
//
// Keys of a mesh reference (docs/scene-format.md, "Obstacles"):
//   "mesh"         file, relative to the scene file's folder (or absolute)
//   "scale"        a number or [sx, sy, sz], default 1 (file units -> metres)
//   "rotation"     [rx, ry, rz] Euler angles in degrees, applied about X, then Y,
//                  then Z (fixed axes), or {"axis": [x, y, z], "angle": degrees}
//   "translation"  [tx, ty, tz], m, default 0
// x_world = R (S x_file) + t.

#include <memory>
#include <string>

#include "sim/mesh/triangle_mesh.h"

namespace vslsph {

class JsonObject;

struct MeshRef {
  std::string path;    ///< resolved file path
  std::string field;   ///< where the scene gives it, e.g. "obstacles[0]"
  std::string digest;  ///< FNV-1a of the file's bytes
  MeshTransform transform;
  std::shared_ptr<const TriMesh> mesh;  ///< transformed to world coordinates
};

enum class ObstacleMode {
  kObstacle,   ///< a solid: fluid stays outside
  kContainer,  ///< a closed vessel: fluid stays inside
};

struct ObstacleDesc {
  MeshRef mesh;
  ObstacleMode mode = ObstacleMode::kObstacle;
};

/// Reads mesh, scale, rotation and translation from `obj` (which the caller
/// finishes), resolving the path against `scene_dir`, and loads the mesh.
MeshRef read_mesh_ref(JsonObject& obj, const std::string& scene_dir);

/// Reads one entry of "obstacles" (mesh reference plus "mode") and finishes it.
ObstacleDesc read_obstacle(JsonObject obj, const std::string& scene_dir);

/// A stable text of a mesh reference (digest and transform), for cache keys
/// and the scene hash.
std::string mesh_ref_key(const MeshRef& ref);

}  // namespace vslsph
