#include "study/throughput.h"

#include <fmt/format.h>
#include <malloc.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/io/atomic_file.h"
#include "sim/json_reader.h"
#include "sim/scene.h"
#include "sim/simulation.h"

namespace vslsph::study {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// /proc/self/status field in bytes ("VmRSS", "VmHWM"); 0 where /proc is absent.
double proc_status_bytes(const char* field) {
  std::ifstream in("/proc/self/status");
  const std::string key = std::string(field) + ":";
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, key.size(), key) != 0) continue;
    std::istringstream v(line.substr(key.size()));
    double kib = 0;
    v >> kib;
    return 1024 * kib;
  }
  return 0;
}

// Resets VmHWM to the current resident set (Linux >= 4.0), so the peak of the
// next run is its own.
void reset_peak_resident() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

std::string first_line_of(const char* path, const char* prefix) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, std::char_traits<char>::length(prefix), prefix) != 0) continue;
    const auto value = line.find_first_not_of(" \t", line.find(':') + 1);
    return line.find(':') == std::string::npos || value == std::string::npos ? "" : line.substr(value);
  }
  return "";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a.empty() ? "" : a + " " + b + " " + c;
}

struct RunSpec {
  std::string name, scene_file, method;
  double end_s = 0;        ///< run to this simulated time (0: by steps)
  int untimed_steps = 0;   ///< steps before the timing starts (by steps only)
  int timed_steps = 0;
};

ThroughputRun run_one(const RunSpec& spec) {
  const Scene scene = load_scene(spec.scene_file);
  if (scene.dimension != 3)
    throw InputError(spec.scene_file, "dimension", "the throughput bench expects a 3D scene");
  // Memory from the allocator of earlier runs would hide this run's.
  malloc_trim(0);
  const double resident_before = proc_status_bytes("VmRSS");
  reset_peak_resident();
  Simulation<3> sim(scene, spec.method == scene.solver.method ? "" : spec.method);
  ThroughputRun r;
  r.name = spec.name;
  r.scene_file = spec.scene_file;
  r.method = spec.method;
  for (int k = 0; k < spec.untimed_steps; ++k) sim.step(scene.time.dt_max_s);
  const World<3>& w = sim.world();
  const double t0 = w.time_s, ns0 = w.neighbor_search_s;
  double entries = 0;
  long iterations = 0;
  const auto start = Clock::now();
  auto more = [&] {
    return spec.end_s > 0 ? w.time_s < spec.end_s - 1e-12 : r.steps < spec.timed_steps;
  };
  while (more()) {
    const Real limit = spec.end_s > 0 ? Real(spec.end_s - w.time_s) : scene.time.dt_max_s;
    const StepReport report = sim.step(limit);
    ++r.steps;
    iterations += report.iterations;
    entries += double(w.fluid_neighbors.total() + w.boundary_neighbors.total()) / double(w.fluid.size());
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  r.ns_s = w.neighbor_search_s - ns0;
  r.simulated_s = w.time_s - t0;
  r.fluid_particles = long(w.fluid.size());
  r.boundary_particles = long(w.boundary.size());
  r.iterations_mean = r.steps > 0 ? double(iterations) / double(r.steps) : 0;
  r.neighbors_mean = r.steps > 0 ? entries / double(r.steps) : 0;
  r.resident_bytes = std::max(0.0, proc_status_bytes("VmHWM") - resident_before);
  r.heap = sim.memory_use();
  return r;
}

const ThroughputRun* find_run(const std::vector<ThroughputRun>& runs, const std::string& name) {
  for (const ThroughputRun& r : runs)
    if (r.name == name) return &r;
  return nullptr;
}

struct Target {
  const char* key;
  double value;
  const char* goal;  ///< as issue 14 states it
  bool met;
  bool measured;
};

std::vector<Target> targets(const ThroughputSummary& s) {
  return {
      {"ns_share_vslsph", s.ns_share_vslsph, "<= 0.25", s.ns_share_vslsph <= 0.25, s.ns_share_vslsph > 0},
      {"vslsph_over_wcsph", s.vslsph_over_wcsph, "<= 1.3", s.vslsph_over_wcsph <= 1.3, s.vslsph_over_wcsph > 0},
      {"particle_steps_per_s_vslsph", s.particle_steps_per_s_vslsph, ">= 3e6", s.particle_steps_per_s_vslsph >= 3e6,
       s.particle_steps_per_s_vslsph > 0},
      {"scaling_1m_over_131k", s.scaling_1m_over_131k, "<= 1.5", s.scaling_1m_over_131k <= 1.5,
       s.scaling_1m_over_131k > 0},
      {"bytes_per_particle", s.bytes_per_particle, "<= 400", s.bytes_per_particle <= 400, s.bytes_per_particle > 0},
  };
}

nlohmann::json run_json(const ThroughputRun& r) {
  return {{"name", r.name},
          {"scene", r.scene_file},
          {"method", r.method},
          {"fluid_particles", r.fluid_particles},
          {"boundary_particles", r.boundary_particles},
          {"steps", r.steps},
          {"simulated_s", r.simulated_s},
          {"dt_mean_s", r.steps > 0 ? r.simulated_s / double(r.steps) : 0},
          {"wall_s", r.wall_s},
          {"ms_per_step", r.ms_per_step()},
          {"ns_ms_per_step", r.steps > 0 ? 1e3 * r.ns_s / double(r.steps) : 0},
          {"ns_share", r.ns_share()},
          {"particle_steps_per_s", r.particle_steps_per_s()},
          {"wall_s_per_simulated_s", r.wall_s_per_simulated_s()},
          {"iterations_mean", r.iterations_mean},
          {"neighbors_mean", r.neighbors_mean},
          {"resident_bytes", r.resident_bytes},
          {"bytes_per_particle", r.bytes_per_particle()},
          {"heap_bytes",
           {{"total", r.heap.total()},
            {"particles", r.heap.particles},
            {"boundary", r.heap.boundary},
            {"neighbor_lists", r.heap.neighbor_lists},
            {"candidate_lists", r.heap.candidate_lists},
            {"pair_factors", r.heap.pair_factors},
            {"search", r.heap.search},
            {"solver", r.heap.solver},
            {"effects", r.heap.effects}}}};
}

void write_summary(const ThroughputOptions& o, ThroughputSummary* s, const std::string& machine,
                   const std::string& load_start, const std::string& load_end) {
  fs::create_directories(o.out_dir);
  nlohmann::json j;
  j["version"] = o.version;
  j["machine"] = {{"cpu", machine},
                  {"threads", omp_get_max_threads()},
                  {"load_average_start", load_start},
                  {"load_average_end", load_end}};
  j["ns_share_vslsph"] = s->ns_share_vslsph;
  j["vslsph_over_wcsph"] = s->vslsph_over_wcsph;
  j["particle_steps_per_s_vslsph"] = s->particle_steps_per_s_vslsph;
  j["bytes_per_particle"] = s->bytes_per_particle;
  j["scaling_1m_over_131k"] = s->scaling_1m_over_131k;
  j["dfsph_ms_per_step_59k"] = s->dfsph_ms_per_step_59k;
  j["dfsph_wall_s_per_simulated_s_59k"] = s->dfsph_wall_s_per_simulated_s_59k;
  j["wall_s"] = s->wall_s;
  nlohmann::json t = nlohmann::json::object();
  for (const Target& x : targets(*s))
    t[x.key] = {{"value", x.value}, {"target", x.goal}, {"met", x.measured ? nlohmann::json(x.met) : nullptr}};
  j["targets"] = t;
  for (const ThroughputRun& r : s->runs) j["runs"].push_back(run_json(r));
  s->json_path = (fs::path(o.out_dir) / "summary.json").string();
  write_file_atomically(s->json_path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });

  std::string md = fmt::format("# vslsph bench {}\n\n{}, {} threads; load average {} at the start, {} at the end; "
                               "{:.0f} s in all.\n\n",
                               o.version, machine, omp_get_max_threads(), load_start, load_end, s->wall_s);
  md += "| key | value | target | met |\n|---|---|---|---|\n";
  for (const Target& x : targets(*s))
    md += fmt::format("| `{}` | {:.4g} | {} | {} |\n", x.key, x.value, x.goal,
                      !x.measured ? "not measured" : x.met ? "yes" : "no");
  md += fmt::format("| `dfsph_ms_per_step_59k` | {:.4g} | SPlisHSPlasH's DFSPH measured beside it (docs/benchmarks.md) | - |\n",
                    s->dfsph_ms_per_step_59k);
  md += "\n| run | method | fluid | boundary | steps | simulated s | dt ms | ms/step | ns ms/step | ns share | "
        "M particle-steps/s | wall s / sim s | iterations | neighbours | MB resident | B/particle |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ThroughputRun& r : s->runs)
    md += fmt::format("| {} | {} | {} | {} | {} | {:.4g} | {:.4g} | {:.2f} | {:.2f} | {:.2f} | {:.3f} | {:.1f} | {:.2f} | "
                      "{:.1f} | {:.0f} | {:.0f} |\n",
                      r.name, r.method, r.fluid_particles, r.boundary_particles, r.steps, r.simulated_s,
                      r.steps > 0 ? 1e3 * r.simulated_s / double(r.steps) : 0, r.ms_per_step(),
                      r.steps > 0 ? 1e3 * r.ns_s / double(r.steps) : 0, r.ns_share(), 1e-6 * r.particle_steps_per_s(),
                      r.wall_s_per_simulated_s(), r.iterations_mean, r.neighbors_mean, 1e-6 * r.resident_bytes,
                      r.bytes_per_particle());
  md += "\nWhere the bytes are: the simulation's own heap accounts at the end of each run (Simulation::memory_use), "
        "bytes per fluid particle.\n\n| run | heap | fluid state | boundary | exact lists | candidate lists | "
        "pair factors | search | solver | effects |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ThroughputRun& r : s->runs) {
    const double n = r.fluid_particles > 0 ? double(r.fluid_particles) : 1;
    const MemoryUse& m = r.heap;
    md += fmt::format("| {} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} |\n", r.name,
                      m.total() / n, m.particles / n, m.boundary / n, m.neighbor_lists / n, m.candidate_lists / n,
                      m.pair_factors / n, m.search / n, m.solver / n, m.effects / n);
  }
  s->markdown_path = (fs::path(o.out_dir) / "summary.md").string();
  write_file_atomically(s->markdown_path, [&](std::ostream& out) { out << md; });
}

}  // namespace

ThroughputSummary run_throughput_bench(const ThroughputOptions& o,
                                       const std::function<void(const std::string&)>& log) {
  if (!(o.window_s > 0) || !(o.dfsph_window_s > 0))
    throw InputError("vslsph bench", "--time", "expected a simulated time > 0 s");
  if (o.scaling_steps < 1) throw InputError("vslsph bench", "--scaling-steps", "expected at least 1 step");
  const fs::path dir(o.scenes_dir);
  const std::string dam = (dir / "dam_break_3d.json").string();
  const std::string dam_59k = (dir / "bench" / "dam_break_3d_59k_r025.json").string();
  const std::string dam_1m = (dir / "bench" / "dam_break_3d_1m.json").string();
  std::vector<RunSpec> specs = {
      {"vslsph_131k", dam, "vslsph", o.window_s, 0, 0},
      {"wcsph_131k", dam, "wcsph", o.window_s, 0, 0},
      {"dfsph_59k", dam_59k, "dfsph", o.dfsph_window_s, 0, 0},
  };
  if (o.million) {
    specs.push_back({"vslsph_131k_start", dam, "vslsph", 0, 2, o.scaling_steps});
    specs.push_back({"vslsph_1m_start", dam_1m, "vslsph", 0, 2, o.scaling_steps});
  }
  // Every scene is read before the first run, so a bad one fails in seconds.
  for (const RunSpec& spec : specs) load_scene(spec.scene_file);

  const std::string machine = first_line_of("/proc/cpuinfo", "model name");
  const std::string load_start = load_average();
  const auto start = Clock::now();
  ThroughputSummary s;
  for (const RunSpec& spec : specs) {
    if (log) log(fmt::format("bench: {} ({}, {}) ...", spec.name, spec.method, spec.scene_file));
    s.runs.push_back(run_one(spec));
    const ThroughputRun& r = s.runs.back();
    if (log)
      log(fmt::format("bench: {}: {} particles, {} steps, {:.2f} ms/step (neighbour search {:.0f} %), "
                      "{:.2f} M particle-steps/s, {:.0f} B/particle resident",
                      r.name, r.fluid_particles, r.steps, r.ms_per_step(), 100 * r.ns_share(),
                      1e-6 * r.particle_steps_per_s(), r.bytes_per_particle()));
  }
  s.wall_s = std::chrono::duration<double>(Clock::now() - start).count();

  const ThroughputRun* vsl = find_run(s.runs, "vslsph_131k");
  const ThroughputRun* wc = find_run(s.runs, "wcsph_131k");
  const ThroughputRun* df = find_run(s.runs, "dfsph_59k");
  const ThroughputRun* small = find_run(s.runs, "vslsph_131k_start");
  const ThroughputRun* big = find_run(s.runs, "vslsph_1m_start");
  s.ns_share_vslsph = vsl->ns_share();
  s.particle_steps_per_s_vslsph = vsl->particle_steps_per_s();
  s.vslsph_over_wcsph = wc->ms_per_step() > 0 ? vsl->ms_per_step() / wc->ms_per_step() : 0;
  s.dfsph_ms_per_step_59k = df->ms_per_step();
  s.dfsph_wall_s_per_simulated_s_59k = df->wall_s_per_simulated_s();
  s.bytes_per_particle = big ? big->bytes_per_particle() : vsl->bytes_per_particle();
  if (big && small && small->seconds_per_particle_step() > 0)
    s.scaling_1m_over_131k = big->seconds_per_particle_step() / small->seconds_per_particle_step();
  write_summary(o, &s, machine, load_start, load_average());
  return s;
}

}  // namespace vslsph::study
