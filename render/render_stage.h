#pragma once
// The render stage: for each frame, the surface stage's mesh
// <out>/mesh/mesh_NNNN.ply plus the scene's obstacles and ground, ray traced
// with Embree (render/integrator.h), tone mapped and written as
// <out>/frames/frame_NNNN.png. Frames whose PNG is newer than its mesh and
// the scene file are skipped unless `force`.

#include <string>

#include "render/integrator.h"
#include "sim/progress.h"
#include "sim/scene.h"

namespace vslsph::render {

struct RenderOptions {
  std::string out_dir;   ///< default: out/<scene name>
  int first_frame = 1;
  int last_frame = -1;   ///< -1: the scene's last frame
  bool force = false;
  int width = 0, height = 0, spp = 0;  ///< 0: the scene's render section (or its default)
  long seed = -1;                      ///< < 0: the scene's
};

struct RenderSummary {
  int frames_written = 0, frames_skipped = 0;
  RenderStats rays;    ///< summed over written frames
  double wall_s = 0;
  bool cancelled = false;
};

/// Throws InputError (bad scene section, 2D scene) or std::runtime_error (missing mesh, I/O).
RenderSummary render_frames(const Scene& scene, const RenderOptions& options, Progress* progress);

}  // namespace vslsph::render
