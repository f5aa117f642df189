#pragma once
// vslsph study: every combination of a study's axes run through the same
// simulate entry point as `vslsph simulate` (sim/run.h), resumable, and
// summarised as the paper's Table 1 (Li et al. 2023) with Figs. 3, 4, 6 and
// a Pareto front of error against wall time. Output under <out>:
//   runs/<run>/            the run's simulate folder (stats.csv, particles/, checkpoint/),
//                          scene.json, and study_done.json once the run is finished
//   table1.csv, table1.md  one row per run (study/run_table.h)
//   series.csv             per run and frame: neighbours, density error, energy, surge front
//   neighbors_<run>.png, density_<run>.png   Figs. 3/6: one instant, one colour range for all runs
//   neighbors_variance.png, pareto.png, front.png   by scripts/plot_study.py (python3-matplotlib)

#include <string>

#include "sim/progress.h"
#include "study/study_desc.h"

namespace vslsph::study {

struct StudyOptions {
  std::string out_dir;   ///< default: out/study/<name>
  bool plots = true;     ///< call scripts/plot_study.py
  bool figures = true;   ///< draw Figs. 3/6 with the preview renderer
  std::string plot_script;  ///< default: $VSLSPH_PLOT_STUDY, else the source tree's scripts/plot_study.py
};

struct StudySummary {
  std::string out_dir;
  int runs = 0, simulated = 0, skipped = 0, unstable = 0;
  bool cancelled = false;
  bool plots_written = false, figures_written = false;
  std::string warnings;  ///< plots or figures that could not be made, one per line
  double wall_s = 0;
};

/// Runs (or resumes) a study. A run that blows up (GuardError, dt_min
/// refusal, NaN) becomes a row with stable=false and the reason; a finished
/// run (marker study_done.json with the same scene hash) is not run again.
/// Throws InputError for bad input (exit code 2), std::runtime_error for I/O.
StudySummary run_study(const StudyDesc& study, const StudyOptions& options, Progress* progress);

}  // namespace vslsph::study
