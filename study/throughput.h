#pragma once
// vslsph bench: the simulation core's throughput figures of issue 14, in one
// run on the machine at hand (docs/benchmarks.md, "vslsph bench").
//
// Runs, each its own Simulation from rest, timed from the first step to the end
// of its window (set-up excluded), one after the other:
//   vslsph_131k  scenes/dam_break_3d.json under VSLSPH, 0 .. window_s (impact included)
//   wcsph_131k   the same scene under WCSPH (its default parameters), same window
//   dfsph_59k    scenes/bench/dam_break_3d_59k_r025.json (SPlisHSPlasH's
//                DamBreakModel set-up) under DFSPH, 0 .. dfsph_window_s
//   vslsph_131k_start, vslsph_1m_start  the first scaling_steps steps of
//                scenes/dam_break_3d.json and of scenes/bench/dam_break_3d_1m.json
//                (the same geometry at half the radius, 1050624 particles) under
//                VSLSPH: the same regime at both sizes, for the scaling ratio
// Resident memory of each run: the process's peak resident set (VmHWM, reset
// before the run) minus its resident set before the run was built, over the
// fluid particles; boundary particles and neighbour lists are included.
//
// Output: <out>/summary.json (the keys below, each target, the runs and the
// machine) and <out>/summary.md (the same as tables).

#include <functional>
#include <string>
#include <vector>

#include "sim/memory_use.h"

namespace vslsph::study {

struct ThroughputOptions {
  std::string scenes_dir = "scenes";  ///< holds dam_break_3d.json and bench/
  std::string out_dir = "out/bench";
  double window_s = 0.6;        ///< simulated time of the 131k runs, s
  double dfsph_window_s = 0.5;  ///< simulated time of the 59k DFSPH run, s
  int scaling_steps = 20;       ///< steps timed at 131k and at 1M (after 2 untimed ones)
  bool million = true;          ///< false: skip the 1M run (and the figures it gives)
  std::string version;          ///< printed in the summary
};

/// One run's counts and times.
struct ThroughputRun {
  std::string name, scene_file, method;
  long fluid_particles = 0, boundary_particles = 0;
  long steps = 0;
  double simulated_s = 0;      ///< s of simulated time covered
  double wall_s = 0;           ///< wall time of the timed steps, s
  double ns_s = 0;             ///< of which neighbour search, s
  double iterations_mean = 0;  ///< pressure-solver iterations per step
  double neighbors_mean = 0;   ///< fluid + boundary list entries per fluid particle, mean over steps
  double resident_bytes = 0;   ///< peak resident set during the run minus before it was built
  MemoryUse heap;              ///< the simulation's own accounts at the end of the run, by part

  double ms_per_step() const { return steps > 0 ? 1e3 * wall_s / double(steps) : 0; }
  double ns_share() const { return wall_s > 0 ? ns_s / wall_s : 0; }
  double particle_steps_per_s() const { return wall_s > 0 ? double(fluid_particles) * double(steps) / wall_s : 0; }
  double seconds_per_particle_step() const {
    return steps > 0 && fluid_particles > 0 ? wall_s / (double(fluid_particles) * double(steps)) : 0;
  }
  double wall_s_per_simulated_s() const { return simulated_s > 0 ? wall_s / simulated_s : 0; }
  double bytes_per_particle() const { return fluid_particles > 0 ? resident_bytes / double(fluid_particles) : 0; }
};

struct ThroughputSummary {
  std::vector<ThroughputRun> runs;
  // Issue 14's keys (0 where the run that gives them was skipped).
  double ns_share_vslsph = 0;              ///< neighbour search / step, VSLSPH 131k
  double vslsph_over_wcsph = 0;            ///< ms per step, VSLSPH over WCSPH, 131k
  double particle_steps_per_s_vslsph = 0;  ///< VSLSPH 131k
  double bytes_per_particle = 0;           ///< resident, 1M run (131k run when 1M is skipped)
  double scaling_1m_over_131k = 0;         ///< s per particle-step, 1M over 131k, first steps
  double dfsph_ms_per_step_59k = 0;
  double dfsph_wall_s_per_simulated_s_59k = 0;
  double wall_s = 0;  ///< the whole bench, set-up included
  std::string json_path, markdown_path;
};

/// Runs the bench and writes the summary files. `log` gets one line per run
/// (may be empty). Throws InputError for a missing or bad scene file,
/// std::runtime_error for I/O; the summary files are written only at the end,
/// each under a temporary name then renamed.
ThroughputSummary run_throughput_bench(const ThroughputOptions& options,
                                       const std::function<void(const std::string&)>& log);

}  // namespace vslsph::study
