#include "study/surge_front.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vslsph::study {

double surge_front(const std::vector<std::array<float, 3>>& positions, const FrontOptions& o) {
  // Sparse bins (one far particle must not allocate the span to it): (bin, coordinate) pairs sorted by bin.
  std::vector<std::pair<double, double>> binned;
  binned.reserve(positions.size());
  for (const auto& p : positions) {
    const double x = p[o.axis];
    if (!std::isfinite(x) || x < o.origin_m) continue;
    binned.emplace_back(std::floor((x - o.origin_m) / o.bin_m), x);
  }
  if (binned.empty()) return o.origin_m;
  std::sort(binned.begin(), binned.end());
  struct Bin {
    double index;
    long count;
    double far;  // largest coordinate in the bin
  };
  std::vector<Bin> bins;
  for (const auto& [b, x] : binned) {
    if (bins.empty() || bins.back().index != b) bins.push_back({b, 0, x});
    ++bins.back().count;
    bins.back().far = std::max(bins.back().far, x);
  }
  long fullest = 0;
  for (const Bin& b : bins) fullest = std::max(fullest, b.count);
  const long threshold = std::max(1L, long(std::ceil(o.min_fraction * double(fullest))));
  double front = o.origin_m;
  bool started = false;
  double last_full = 0;  // index of the last bin at or above the threshold
  for (const Bin& b : bins) {
    if (started && b.index - last_full - 1 > o.max_gap_bins) break;  // more empty or thin bins than allowed
    if (b.count >= threshold) {
      started = true;
      last_full = b.index;
      front = b.far;
    }
  }
  return front;
}

std::vector<FrontPoint> read_front_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the front data");
  std::string line;
  int iT = -1, iZ = -1;
  std::vector<FrontPoint> out;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (iT < 0) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        if (cells[k] == "T") iT = int(k);
        if (cells[k] == "Z") iZ = int(k);
      }
      if (iT < 0 || iZ < 0) throw std::runtime_error(path + ": expected a header with columns T and Z");
      continue;
    }
    try {
      out.push_back({std::stod(cells.at(iT)), std::stod(cells.at(iZ))});
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": expected numbers T,Z");
    }
  }
  if (out.empty()) throw std::runtime_error(path + ": no data rows");
  return out;
}

FrontComparison compare_front(const std::vector<double>& t_s, const std::vector<double>& x_m, double origin_m,
                              double a_m, double n2, double g, double z_limit, const std::vector<FrontPoint>& data) {
  std::vector<double> t = {0.0}, z = {1.0};  // the column's foot at t = 0
  for (std::size_t k = 0; k < t_s.size() && k < x_m.size(); ++k) {
    if (t_s[k] <= t.back()) continue;
    t.push_back(t_s[k]);
    z.push_back((x_m[k] - origin_m) / a_m);
  }
  const double scale = std::sqrt(n2 * g / a_m);  // T = t sqrt(n^2 g / a)
  FrontComparison c;
  double sum = 0, sq = 0;
  for (const FrontPoint& p : data) {
    const double ti = p.T / scale;
    if (ti > t.back() || p.Z >= z_limit) continue;
    const std::size_t k = std::size_t(std::upper_bound(t.begin(), t.end(), ti) - t.begin());
    const std::size_t hi = std::min(k, t.size() - 1), lo = hi == 0 ? 0 : hi - 1;
    const double w = t[hi] > t[lo] ? (ti - t[lo]) / (t[hi] - t[lo]) : 0;
    const double zs = z[lo] + w * (z[hi] - z[lo]);
    sum += zs - p.Z;
    sq += (zs - p.Z) * (zs - p.Z);
    ++c.points;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.bias = c.points ? sum / c.points : nan;
  c.rms = c.points ? std::sqrt(sq / c.points) : nan;
  return c;
}

}  // namespace vslsph::study
