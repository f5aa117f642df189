#pragma once
// stats.csv: one row per frame, rewritten atomically after each frame.

#include <string>
#include <vector>

#include "sim/simulation.h"

namespace vslsph {

/// The header line (no newline) and one row in the same column order. Each
/// active effect adds a last column effect_<key>_s (wall time of its passes
/// in the frame, s), in the order of world.effects; absent effects add none.
std::string stats_csv_header(const std::vector<std::string>& effect_keys = {});
std::string stats_csv_row(const FrameStats& s);

/// The effect keys of a world's effects, for stats_csv_header.
template <int D>
std::vector<std::string> effect_keys(const World<D>& world) {
  std::vector<std::string> keys;
  for (const auto& e : world.effects) keys.push_back(e->key());
  return keys;
}

/// Reads back the rows of an existing stats.csv as text, keyed by frame
/// (frame -> line), in the columns of `header`. A file with other columns
/// (written by another version, or for other effects) is carried over column
/// by column, "nan" where it has no value; a missing file or one that is not
/// a stats.csv gives no rows. Rows that do not parse are dropped.
std::vector<std::pair<int, std::string>> read_stats_rows(const std::string& path,
                                                         const std::string& header = stats_csv_header());
void write_stats_csv(const std::string& path, const std::vector<std::pair<int, std::string>>& rows,
                     const std::string& header = stats_csv_header());

}  // namespace vslsph
