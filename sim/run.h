#pragma once
// The simulate stage: from a scene to particle frames, checkpoints and
// stats.csv in an output folder, resuming from the last checkpoint.
//
//   <out>/particles/particles_NNNN.vdb   VDB Points (P, v, pscale, h, density, neighbors, id)
//   <out>/particles/particles_NNNN.ply   with `ply` (Blender's point cloud importer)
//   <out>/checkpoint/state_NNNN.bin      exact solver state after frame NNNN
//   <out>/stats.csv                      one row per frame
// Frames are numbered from 1; frame k ends at t = k / fps.

#include <string>
#include <vector>

#include "sim/progress.h"
#include "sim/scene.h"

namespace vslsph {

struct SimulateOptions {
  std::string out_dir;        ///< default: out/<scene name>
  int first_frame = 1;        ///< outputs of frames before it are not rewritten
  int last_frame = -1;        ///< -1: the scene's last frame
  bool force = false;         ///< recompute frames that are already complete
  std::string solver;         ///< overrides the scene's solver.method when non-empty
  bool ply = false;           ///< also write PLY particle files
  bool z_up = false;          ///< PLY in Z-up axes (Blender)
  int checkpoint_keep = 0;    ///< keep only the newest N checkpoints (0: all)
};

/// Wall time of one stage of the step, s (see step_stages).
struct StageTime {
  std::string name;
  double seconds = 0;
};

struct SimulateSummary {
  int resumed_from = 0;    ///< frame of the checkpoint the run started from (0: the initial state)
  int frames_written = 0;
  long steps = 0;
  double wall_s = 0;
  bool cancelled = false;
  std::vector<StageTime> stages;  ///< where this run's step time went (step_stages)
};

template <int D>
class Simulation;

/// The step time of a simulation by stage: neighbour search, the density
/// passes, each effect (named "effect <key>"), the rest of the solver step (h
/// update, pressure, forces, integration), re-sorting, and the safety nets,
/// removal and emitters. The stages add up to the steps' wall time.
template <int D>
std::vector<StageTime> step_stages(const Simulation<D>& sim);

/// One line per stage with its share of the step time and ms per step; empty
/// when no step ran.
std::string format_stage_shares(const std::vector<StageTime>& stages, long steps);

std::string default_output_dir(const std::string& scene_name);
std::string frame_path(const std::string& dir, const std::string& stem, int frame, const std::string& ext);

/// The last frame of a --frames range (last < 0: the scene's last frame).
/// Throws InputError(scene.file, "--frames") unless 1 <= first <= last <= frame_count.
int checked_last_frame(const Scene& scene, int first, int last);

/// Runs the simulate stage. Throws InputError (bad scene or option) or
/// std::runtime_error (I/O, divergence).
SimulateSummary simulate(const Scene& scene, const SimulateOptions& options, Progress* progress);

}  // namespace vslsph
