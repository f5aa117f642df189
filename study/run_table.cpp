#include "study/run_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sim/io/atomic_file.h"

namespace vslsph::study {

std::vector<FrameRow> read_stats(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": no stats.csv (the run wrote no frame)");
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::size_t> col;
  {
    std::stringstream ss(line);
    std::string name;
    for (std::size_t k = 0; std::getline(ss, name, ','); ++k) col[name] = k;
  }
  const char* needed[] = {"frame", "time", "steps", "wall_s", "ns_s", "neighbors_mean", "neighbors_var",
                          "density_err_mean", "density_err_max", "particles", "kinetic_energy",
                          "solver_iterations", "potential_energy"};
  for (const char* n : needed)
    if (!col.count(n)) throw std::runtime_error(path + ": stats.csv has no column " + n);
  std::vector<FrameRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    auto num = [&](const char* n) { return std::stod(cells.at(col[n])); };
    FrameRow r;
    try {
      r.frame = int(num("frame"));
      r.time_s = num("time");
      r.steps = long(num("steps"));
      r.wall_s = num("wall_s");
      r.ns_s = num("ns_s");
      r.neighbors_mean = num("neighbors_mean");
      r.neighbors_var = num("neighbors_var");
      r.density_err_mean = num("density_err_mean");
      r.density_err_max = num("density_err_max");
      r.particles = long(num("particles"));
      r.kinetic_energy = num("kinetic_energy");
      r.iterations = num("solver_iterations");
      r.potential_energy = num("potential_energy");
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": a row does not parse: " + line);
    }
    rows.push_back(r);
  }
  return rows;
}

void summarize(const std::vector<FrameRow>& frames, double end_s, double fps, RunResult* r) {
  if (frames.empty()) {
    r->stable = false;
    if (r->reason.empty()) r->reason = "no frame finished";
    return;
  }
  double wall = 0, ns = 0, err_sum = 0, err_max = 0, nb = 0, var = 0, it = 0;
  long steps = 0, particles = 0;
  bool finite = true;
  for (const FrameRow& f : frames) {
    wall += f.wall_s;
    ns += f.ns_s;
    steps += f.steps;
    err_sum += f.density_err_mean;
    err_max = std::max(err_max, f.density_err_max);
    nb += f.neighbors_mean;
    var += f.neighbors_var;
    it += f.iterations * double(f.steps);
    particles = std::max(particles, f.particles);
    for (double x : {f.density_err_mean, f.density_err_max, f.kinetic_energy, f.potential_energy, f.neighbors_var})
      finite = finite && std::isfinite(x);
  }
  const double n = double(frames.size());
  r->particles = particles;
  r->steps = steps;
  r->sim_s = frames.back().time_s;
  r->dt_s = steps ? r->sim_s / double(steps) : kNone;
  r->wall_s = wall;
  r->ms_per_step = steps ? 1e3 * wall / double(steps) : kNone;
  r->wall_s_per_sim_s = r->sim_s > 0 ? wall / r->sim_s : kNone;
  r->ns_ms_per_step = steps ? 1e3 * ns / double(steps) : kNone;
  r->ns_share = wall > 0 ? ns / wall : kNone;
  r->density_err_mean = err_sum / n;
  r->density_err_max = err_max;
  r->neighbors_mean = nb / n;
  r->neighbors_var = var / n;
  r->iterations_mean = steps ? it / double(steps) : kNone;
  const double e0 = frames.front().kinetic_energy + frames.front().potential_energy;
  const double e1 = frames.back().kinetic_energy + frames.back().potential_energy;
  r->energy_drift = e0 > 0 && frames.size() >= 2 ? (e1 - e0) / e0 : kNone;  // one frame: no drift to measure
  if (!finite) {
    r->stable = false;
    if (r->reason.empty()) r->reason = "non-finite values in stats.csv";
  }
  if (r->stable && r->sim_s < end_s - 0.5 / fps) {
    r->stable = false;
    r->reason = fmt::format("stopped at t = {:.3g} s of {:.3g} s", r->sim_s, end_s);
  }
}

void apply_speedups(std::vector<RunResult>& rows, const std::string& reference_method) {
  for (RunResult& r : rows) {
    double best = kNone;
    for (const RunResult& ref : rows)
      if (ref.stable && ref.spec.method == reference_method &&
          std::abs(ref.spec.particle_radius - r.spec.particle_radius) <= 1e-9 * r.spec.particle_radius &&
          std::isfinite(ref.wall_s_per_sim_s) && (std::isnan(best) || ref.wall_s_per_sim_s < best))
        best = ref.wall_s_per_sim_s;
    // An unstable run has no speed to compare: it did not simulate the whole time.
    r.speedup_vs_wcsph = r.stable && std::isfinite(best) && r.wall_s_per_sim_s > 0 ? best / r.wall_s_per_sim_s : kNone;
  }
}

std::vector<std::string> table_columns() {
  return {"run",           "method",          "dt_request",       "dt",               "cfl",
          "speed_of_sound", "max_error_percent", "particle_radius", "particles",        "steps",
          "sim_s",         "ms_per_step",     "wall_s",           "wall_s_per_sim_s", "ns_ms_per_step",
          "ns_share",      "speedup_vs_wcsph", "density_err_mean", "density_err_max",  "neighbors_mean",
          "neighbors_var", "iterations_mean", "front_rms",        "front_bias",       "front_points",
          "energy_drift",  "stable",          "reason"};
}

namespace {

std::string num(double x, int digits = 4) { return std::isfinite(x) ? fmt::format("{:.{}g}", x, digits) : ""; }

std::vector<std::string> cells(const RunResult& r) {
  std::string reason = r.reason;
  for (char& c : reason)
    if (c == ',' || c == '\n' || c == '|' || c == '"') c = c == '\n' ? ' ' : ';';
  return {r.spec.label,
          r.spec.method_label,
          r.spec.dt_request,
          num(r.dt_s),
          num(r.spec.cfl),
          num(r.spec.speed_of_sound),
          num(r.spec.max_error_percent),
          num(r.spec.particle_radius),
          std::to_string(r.particles),
          std::to_string(r.steps),
          num(r.sim_s),
          num(r.ms_per_step),
          num(r.wall_s),
          num(r.wall_s_per_sim_s),
          num(r.ns_ms_per_step),
          num(r.ns_share, 3),
          num(r.speedup_vs_wcsph, 3),
          num(r.density_err_mean),
          num(r.density_err_max),
          num(r.neighbors_mean),
          num(r.neighbors_var),
          num(r.iterations_mean),
          num(r.front_rms, 3),
          num(r.front_bias, 3),
          std::to_string(r.front_points),
          num(r.energy_drift, 3),
          r.stable ? "true" : "false",
          reason};
}

}  // namespace

void write_table_csv(const std::string& path, const std::vector<RunResult>& rows) {
  write_file_atomically(path, [&](std::ostream& out) {
    const auto cols = table_columns();
    for (std::size_t k = 0; k < cols.size(); ++k) out << (k ? "," : "") << cols[k];
    out << '\n';
    for (const RunResult& r : rows) {
      const auto c = cells(r);
      for (std::size_t k = 0; k < c.size(); ++k) out << (k ? "," : "") << c[k];
      out << '\n';
    }
  });
}

void write_table_md(const std::string& path, const std::vector<RunResult>& rows, const std::string& title) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# " << title << "\n\n"
        << "Units: dt, sim_s, wall_s in s; ms_per_step, ns_ms_per_step in ms; speed_of_sound in m/s; "
           "max_error_percent in % of rho0; particle_radius in m; density errors as fractions of rho0; "
           "front_rms and front_bias in units of the column width a (Z = x/a, Martin & Moyce 1952); "
           "energy_drift as a fraction of the first frame's kinetic + potential energy.\n\n";
    const auto cols = table_columns();
    out << "|";
    for (const auto& c : cols) out << " " << c << " |";
    out << "\n|";
    for (std::size_t k = 0; k < cols.size(); ++k) out << "---|";
    out << "\n";
    for (const RunResult& r : rows) {
      out << "|";
      for (const auto& c : cells(r)) out << " " << c << " |";
      out << "\n";
    }
  });
}

}  // namespace vslsph::study
