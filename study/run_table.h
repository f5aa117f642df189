#pragma once
// One row of a study's Table 1 (the analogue of Li et al. 2023's Table 1,
// extended): a run's cost, accuracy and stability, summarised from its
// stats.csv (sim/io/stats_csv.h) and particle frames.

#include <string>
#include <vector>

#include "study/study_desc.h"

namespace vslsph::study {

/// The stats.csv columns a study reads, one frame.
struct FrameRow {
  int frame = 0;
  double time_s = 0, wall_s = 0, ns_s = 0;
  long steps = 0, particles = 0;
  double neighbors_mean = 0, neighbors_var = 0, density_err_mean = 0, density_err_max = 0;
  double kinetic_energy = 0, potential_energy = 0, iterations = 0;  ///< J (J/m in 2D); mean per step
  double front_m = kNone;   ///< surge front (study/surge_front.h), m
};

/// Reads a run's stats.csv by column name. Throws std::runtime_error naming
/// the file if it is missing or lacks a column.
std::vector<FrameRow> read_stats(const std::string& path);

struct RunResult {
  RunSpec spec;
  long particles = 0, steps = 0;
  double sim_s = kNone, dt_s = kNone;                 ///< simulated time and mean step, s
  double ms_per_step = kNone, wall_s = kNone;         ///< step wall time (stats.csv wall_s), ms / s
  double wall_s_per_sim_s = kNone;
  double ns_ms_per_step = kNone, ns_share = kNone;    ///< neighbour search
  double speedup_vs_wcsph = kNone;                    ///< reference's wall_s_per_sim_s / this run's
  double density_err_mean = kNone, density_err_max = kNone;  ///< over frames: mean / largest (fractions)
  double neighbors_mean = kNone, neighbors_var = kNone;      ///< mean over frames
  double iterations_mean = kNone;                     ///< pressure iterations per step
  double front_rms = kNone, front_bias = kNone;       ///< Z_sim - Z_data (units of a)
  int front_points = 0;
  double energy_drift = kNone;                        ///< (E_last - E_first) / E_first, E = kinetic + potential
  bool stable = true;
  std::string reason;                                 ///< why not stable
};

/// Fills the cost and accuracy columns from the frames; marks the run
/// unstable (with a reason) if a value is not finite or it stopped before end_s.
void summarize(const std::vector<FrameRow>& frames, double end_s, double fps, RunResult* r);

/// speedup_vs_wcsph of every run: the wall time per simulated second of the
/// fastest stable run of `reference_method` at the same particle radius,
/// divided by the run's own (NaN when there is no such reference or the run is unstable).
void apply_speedups(std::vector<RunResult>& rows, const std::string& reference_method);

/// The table's column names in order (table1.csv's header).
std::vector<std::string> table_columns();
void write_table_csv(const std::string& path, const std::vector<RunResult>& rows);
void write_table_md(const std::string& path, const std::vector<RunResult>& rows, const std::string& title);

}  // namespace vslsph::study
