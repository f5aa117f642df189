#pragma once
// The surface stage: particle frames of the simulate stage -> level sets and
// optional meshes, one file per frame, resumable:
//
//   <out>/particles/particles_NNNN.vdb  (input, sim/run.h)
//   <out>/surface/surface_NNNN.vdb      level set "surface" + vector grid "vel"
//   <out>/mesh/mesh_NNNN.ply            with mesh (binary PLY triangles, surface/triangle_mesh.h)
//
// Frames whose outputs exist are skipped unless `force`; every file is written
// atomically. 3D scenes only: 2D scenes are previewed, not surfaced.

#include <memory>
#include <string>

#include "sim/progress.h"
#include "sim/scene.h"
#include "surface/surface_params.h"

namespace vslsph {

struct SurfaceOptions {
  std::string out_dir;          ///< default: out/<scene name>
  int first_frame = 1;
  int last_frame = -1;          ///< -1: the scene's last frame
  bool frames_given = false;    ///< an explicit range: a missing particle frame is an error
  double voxel_size_m = 0;      ///< > 0 overrides surface.voxel_size
  bool mesh = false;            ///< also write meshes (in addition to surface.mesh)
  bool force = false;           ///< rewrite existing outputs
  /// Where the meshes (for the renderer) are cut off: the domain faces it
  /// draws as nothing (render::undrawn_domain_faces); none by default.
  BoxCut mesh_cut;
};

struct SurfaceSummary {
  int frames_written = 0;
  int frames_skipped = 0;       ///< outputs already there
  int frames_missing = 0;       ///< no particle file (only without an explicit range)
  std::size_t too_small = 0;    ///< particles skipped for being under Rmin, summed over frames
  std::size_t particles = 0;    ///< particles rasterised or skipped, summed over frames
  double voxel_size_m = 0;
  double wall_s = 0;
};

/// The solids the stage carries the liquid into (surface/level_set.h,
/// SolidContact): the walled domain and the obstacle meshes, at the voxel
/// size of `params`; sampled 1.5 voxels out of a solid, at least 2 voxels
/// deep. No field (and a contact without solids) when into_solids is 0 or
/// the scene has no walls and no obstacles.
struct SceneSolids {
  std::unique_ptr<SolidField> field;
  SolidContact contact;
};
SceneSolids scene_solids(const Scene& scene, const SurfaceParams& params);

/// Runs the surface stage. Throws InputError (2D scene, bad option or surface
/// section) or std::runtime_error (missing or unreadable frames, I/O).
SurfaceSummary run_surface_stage(const Scene& scene, const SurfaceOptions& options, Progress* progress);

}  // namespace vslsph
