#pragma once
// One progress-and-cancel interface for every long stage (simulate, surface,
// render, study). Null means "no reporting".

#include <string>

namespace vslsph {

struct ProgressInfo {
  std::string stage;       ///< "simulate", "surface", ...
  int frame = 0;           ///< frame being produced
  int first_frame = 1, last_frame = 1;
  double fraction = 0;     ///< of the whole run, in [0, 1]
  double sim_time_s = -1;  ///< simulated time, s (simulate only)
  double steps_per_s = 0;  ///< simulate only
  double eta_s = -1;       ///< estimated wall time left, s (< 0: unknown)
  std::string message;     ///< a finished-frame line, when non-empty
};

class Progress {
 public:
  virtual ~Progress() = default;
  virtual void update(const ProgressInfo& info) = 0;
  /// Polled between steps and frames; true stops the stage after the current unit.
  virtual bool cancelled() { return false; }
};

}  // namespace vslsph
