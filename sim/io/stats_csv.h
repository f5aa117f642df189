#pragma once
// stats.csv: one row per frame, rewritten atomically after each frame.

#include <string>
#include <vector>

#include "sim/simulation.h"

namespace vslsph {

/// The header line (no newline) and one row in the same column order.
std::string stats_csv_header();
std::string stats_csv_row(const FrameStats& s);

/// Reads back the rows of an existing stats.csv as text, keyed by frame
/// (frame -> line), ignoring a missing file. Rows that do not parse are dropped.
std::vector<std::pair<int, std::string>> read_stats_rows(const std::string& path);
void write_stats_csv(const std::string& path, const std::vector<std::pair<int, std::string>>& rows);

}  // namespace vslsph
