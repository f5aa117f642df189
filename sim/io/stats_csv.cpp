#include "sim/io/stats_csv.h"

#include <fmt/format.h>

#include <fstream>

#include "sim/io/atomic_file.h"

namespace vslsph {

std::string stats_csv_header(const std::vector<std::string>& effect_keys) {
  std::string header = "frame,time,steps,dt_mean,dt_max,wall_s,ns_s,neighbors_mean,neighbors_min,neighbors_max,"
         "neighbors_var,density_err_mean,density_err_max,h_min,h_mean,h_max,particles,kinetic_energy,"
         "solver_iterations,removed,iteration_cap_hits,step_retries";
  header += ",potential_energy,heap_bytes,ns_rebuilds";
  for (const std::string& key : effect_keys) header += ",effect_" + key + "_s";
  return header;
}

std::string stats_csv_row(const FrameStats& s) {
  std::string row = fmt::format("{},{:.9g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
                     "{:.6g},{},{:.9g},{:.4g},{},{},{}",
                     s.frame, s.time_s, s.steps, s.dt_mean_s, s.dt_max_s, s.wall_s, s.ns_s, s.neighbors_mean,
                     s.neighbors_min, s.neighbors_max, s.neighbors_var, s.density_err_mean, s.density_err_max,
                     s.h_min, s.h_mean, s.h_max, s.particles, s.kinetic_energy, s.solver_iterations, s.removed,
                     s.iteration_cap_hits, s.step_retries);
  row += fmt::format(",{:.9g},{:.0f},{}", s.potential_energy, s.heap_bytes, s.neighbor_rebuilds);
  for (double t : s.effect_s) row += fmt::format(",{:.6g}", t);
  return row;
}

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = line.find(',', begin);
    cells.push_back(line.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) return cells;
    begin = comma + 1;
  }
}

}  // namespace

std::vector<std::pair<int, std::string>> read_stats_rows(const std::string& path, const std::string& header) {
  std::vector<std::pair<int, std::string>> rows;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return rows;
  // A file written by an older version (or for other effects) has other columns: its rows are carried over
  // column by column, "nan" where the old file had no value, so that resuming keeps the earlier frames.
  const std::vector<std::string> old_names = split_csv(line), new_names = split_csv(header);
  if (old_names.empty() || old_names[0] != "frame") return rows;
  std::vector<int> source(new_names.size(), -1);
  for (std::size_t k = 0; k < new_names.size(); ++k)
    for (std::size_t j = 0; j < old_names.size(); ++j)
      if (old_names[j] == new_names[k]) source[k] = int(j);
  while (std::getline(in, line)) {
    try {
      const int frame = std::stoi(line.substr(0, line.find(',')));
      const std::vector<std::string> cells = split_csv(line);
      if (cells.size() != old_names.size()) continue;  // a damaged row: recomputed
      if (old_names == new_names) {
        rows.emplace_back(frame, line);
        continue;
      }
      std::string row;
      for (std::size_t k = 0; k < new_names.size(); ++k) {
        if (k) row += ',';
        row += source[k] >= 0 ? cells[std::size_t(source[k])] : "nan";
      }
      rows.emplace_back(frame, row);
    } catch (const std::exception&) {
    }
  }
  return rows;
}

void write_stats_csv(const std::string& path, const std::vector<std::pair<int, std::string>>& rows,
                     const std::string& header) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << header << '\n';
    for (const auto& r : rows) out << r.second << '\n';
  });
}

}  // namespace vslsph
