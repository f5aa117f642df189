#pragma once
// The surge front of a collapsing column (dam break) and its comparison with
// Martin & Moyce 1952 (Phil. Trans. R. Soc. A 244:312-324): Z = x_front / a
// against T = n t sqrt(g / a), a the column width, n^2 a its height.

#include <array>
#include <string>
#include <vector>

namespace vslsph::study {

struct FrontOptions {
  int axis = 0;              ///< flow direction (x)
  double origin_m = 0;       ///< the column's back wall, m; particles behind it are ignored
  double bin_m = 0.02;       ///< bin width along the axis, m (the particle spacing 2 r)
  double min_fraction = 0.03;  ///< a bin is fluid when it holds >= this share of the fullest bin (at least 1)
  int max_gap_bins = 1;      ///< consecutive sparse bins the fluid may bridge
};

/// The farthest position along the axis (m) reached by fluid connected to the
/// bulk: bins of width bin_m from the origin are walked from the first fluid
/// bin on; the walk stops after more than max_gap_bins consecutive sparse
/// bins, so spray beyond a gap, and thin trails of droplets below the density
/// threshold, are ignored. The front is the largest coordinate in the last
/// fluid bin; origin_m when there is no fluid.
double surge_front(const std::vector<std::array<float, 3>>& positions, const FrontOptions& options);

/// One measured point of the reference data: T = n t sqrt(g/a), Z = x/a.
struct FrontPoint {
  double T = 0, Z = 0;
};

/// Reads a CSV with a header naming columns T and Z; lines starting with '#'
/// are comments. Throws std::runtime_error naming the file.
std::vector<FrontPoint> read_front_data(const std::string& path);

struct FrontComparison {
  double rms = 0, bias = 0;  ///< of Z_sim - Z_data over the compared points (NaN when none)
  int points = 0;            ///< data points compared
};

/// Compares simulated fronts (times t_s, s; fronts x_m, m) with the data:
/// each data point with t = T / sqrt(n2 g / a) inside [0, t_s.back()] and
/// Z a below z_limit (the far wall less a margin, in units of a) is compared
/// with the front interpolated linearly in time (x = origin + a at t = 0).
FrontComparison compare_front(const std::vector<double>& t_s, const std::vector<double>& x_m, double origin_m,
                              double a_m, double n2, double g, double z_limit, const std::vector<FrontPoint>& data);

}  // namespace vslsph::study
