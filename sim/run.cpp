#include "sim/run.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "sim/io/atomic_file.h"
#include "sim/io/particle_frame.h"
#include "sim/io/probes_csv.h"
#include "sim/io/stats_csv.h"
#include "sim/json_reader.h"
#include "sim/probes/probes.h"
#include "sim/simulation.h"

namespace vslsph {
namespace fs = std::filesystem;

std::string default_output_dir(const std::string& scene_name) { return (fs::path("out") / scene_name).string(); }

int checked_last_frame(const Scene& scene, int first, int last) {
  const int frames = scene.frame_count();
  if (last < 0) last = frames;
  if (last > frames || first < 1 || first > last)
    throw InputError(scene.file, "--frames",
                     fmt::format("expected a range within 1-{} (the scene's frames), got {}-{}", frames, first, last));
  return last;
}

std::string frame_path(const std::string& dir, const std::string& stem, int frame, const std::string& ext) {
  return (fs::path(dir) / fmt::format("{}_{:04d}.{}", stem, frame, ext)).string();
}

namespace {

template <int D>
ParticleFrame make_frame(const Simulation<D>& sim) {
  const World<D>& w = sim.world();
  const FluidParticles<D>& f = w.fluid;
  ParticleFrame frame;
  frame.time_s = w.time_s;
  frame.dimension = D;
  const std::size_t n = f.size();
  const std::size_t listed = sim.listed_particles();  // particles emitted since the search get 0
  frame.position.resize(n);
  frame.velocity.resize(n);
  frame.pscale.resize(n);
  frame.h.resize(n);
  frame.density.resize(n);
  frame.neighbors.resize(n);
  frame.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      frame.position[i][d] = d < D ? float(f.x[i][d]) : 0.f;
      frame.velocity[i][d] = d < D ? float(f.v[i][d]) : 0.f;
    }
    frame.pscale[i] = float(w.particle_radius * f.h[i] / f.h0[i]);
    frame.h[i] = float(f.h[i]);
    frame.density[i] = float(f.rho[i]);
    frame.neighbors[i] = i < listed ? std::int32_t(w.fluid_neighbors.count(i) + w.boundary_neighbors.count(i)) : 0;
    frame.id[i] = std::int32_t(f.id[i]);
  }
  return frame;
}

template <int D>
SimulateSummary run(const Scene& scene, const SimulateOptions& opt, Progress* progress) {
  SimulateSummary summary;
  const auto start = std::chrono::steady_clock::now();
  const std::string dir = opt.out_dir.empty() ? default_output_dir(scene.name) : opt.out_dir;
  const int last = checked_last_frame(scene, opt.first_frame, opt.last_frame);
  auto sim = std::make_unique<Simulation<D>>(scene, opt.solver);
  const std::string ckpt_dir = (fs::path(dir) / "checkpoint").string();
  const std::string part_dir = (fs::path(dir) / "particles").string();

  // Resume from the newest usable checkpoint; with --force, from one before the range.
  const int newest_allowed = opt.force ? opt.first_frame - 1 : last;
  for (int k = newest_allowed; k >= 1; --k) {
    const std::string path = frame_path(ckpt_dir, "state", k, "bin");
    if (!fs::exists(path)) continue;
    std::ifstream in(path, std::ios::binary);
    try {
      sim->load_checkpoint(in);
      summary.resumed_from = k;
    } catch (const std::runtime_error& e) {
      if (!opt.force)
        throw std::runtime_error(path + ": " + e.what() +
                                 " (rerun with --force to recompute, or choose another --out)");
      sim = std::make_unique<Simulation<D>>(scene, opt.solver);  // stale: recompute from the start
    }
    break;
  }
  if (summary.resumed_from >= last) {
    summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;  // every requested frame is complete
  }

  const std::string stats_path = (fs::path(dir) / "stats.csv").string();
  const std::string stats_header = stats_csv_header(effect_keys(sim->world()));
  std::map<int, std::string> rows;
  for (auto& [frame, line] : read_stats_rows(stats_path, stats_header)) rows[frame] = line;

  // Probes: rows after the checkpoint's time are dropped and the filters
  // restored from the last kept row (sim/io/probes_csv.h).
  std::unique_ptr<ProbeSet<D>> probes;
  const std::string probes_path = (fs::path(dir) / "probes.csv").string();
  std::string probes_header;
  std::vector<std::string> probe_rows;  // rows of the current frame
  Real last_sample_s = sim->world().time_s;
  if (!scene.probes.empty()) {
    probes = std::make_unique<ProbeSet<D>>(scene.probes);
    probes_header = probes_csv_header(probes->columns());
    std::vector<std::string> kept;
    if (summary.resumed_from > 0) kept = read_probe_rows(probes_path, probes_header, sim->world().time_s);
    if (!kept.empty()) probes->restore(parse_probe_values(kept.back()));
    write_probes_csv(probes_path, probes_header, kept);
    if (scene.probes.every_step)
      sim->set_step_observer([&](const World<D>& w, Real dt) {
        probe_rows.push_back(probes_csv_row(w.time_s, w.step, probes->sample(w, dt)));
      });
  }

  for (int frame = summary.resumed_from + 1; frame <= last; ++frame) {
    FrameAccumulator acc;
    sim->advance_to(Real(frame) / scene.time.fps, &acc, progress);
    if (probes && !(progress && progress->cancelled())) {
      const World<D>& w = sim->world();
      if (!scene.probes.every_step)
        probe_rows.push_back(probes_csv_row(w.time_s, w.step, probes->sample(w, w.time_s - last_sample_s)));
      last_sample_s = w.time_s;
      append_probes_csv(probes_path, probe_rows);
      probe_rows.clear();
    }
    summary.steps += acc.steps;
    if (progress && progress->cancelled()) {
      summary.cancelled = true;
      break;
    }
    const FrameStats stats = sim->frame_stats(frame, acc);
    const std::string vdb = frame_path(part_dir, "particles", frame, "vdb");
    if (frame >= opt.first_frame || !fs::exists(vdb)) {
      const ParticleFrame pf = make_frame(*sim);
      write_particle_frame_vdb(vdb, pf);
      if (opt.ply) write_particle_frame_ply(frame_path(part_dir, "particles", frame, "ply"), pf, opt.z_up);
      ++summary.frames_written;
    }
    rows[frame] = stats_csv_row(stats);
    write_stats_csv(stats_path, {rows.begin(), rows.end()}, stats_header);
    // The checkpoint goes last: its presence marks the frame complete.
    write_file_atomically(frame_path(ckpt_dir, "state", frame, "bin"),
                          [&](std::ostream& out) { sim->save_checkpoint(out, frame); });
    if (opt.checkpoint_keep > 0 && frame - opt.checkpoint_keep >= 1) {
      std::error_code ec;
      fs::remove(frame_path(ckpt_dir, "state", frame - opt.checkpoint_keep, "bin"), ec);
    }
    if (progress) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ProgressInfo info;
      info.stage = "simulate";
      info.frame = frame;
      info.first_frame = summary.resumed_from + 1;
      info.last_frame = last;
      info.fraction = double(frame - summary.resumed_from) / double(last - summary.resumed_from);
      info.sim_time_s = stats.time_s;
      info.steps_per_s = wall > 0 ? double(summary.steps) / wall : 0;
      info.eta_s = info.fraction > 0 ? wall * (1 - info.fraction) / info.fraction : -1;
      info.message = fmt::format(
          "frame {:4d}  t {:.3f} s  steps {:4d}  dt {:.2e} s  nbrs {:.1f}  rho err {:.2f}%/{:.2f}%  "
          "particles {}",
          frame, stats.time_s, stats.steps, stats.dt_mean_s, stats.neighbors_mean, 100 * stats.density_err_mean,
          100 * stats.density_err_max, stats.particles);
      std::uint64_t skipped = 0;  // nozzle points found occupied so far (sim/emitters/emitter.h)
      for (const auto& e : sim->emitters()) skipped += e.blocked();
      if (skipped > 0) info.message += fmt::format("  nozzle points skipped (occupied) {}", skipped);
      if (stats.iteration_cap_hits > 0)
        info.message += fmt::format("  WARNING: {} step attempts stopped at the solver's iteration cap ({} retried "
                                    "at half the step)",
                                    stats.iteration_cap_hits, stats.step_retries);
      progress->update(info);
    }
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.stages = step_stages(*sim);
  return summary;
}

}  // namespace

template <int D>
std::vector<StageTime> step_stages(const Simulation<D>& sim) {
  const StepTimes& t = sim.step_times();
  const World<D>& w = sim.world();
  std::vector<StageTime> out;
  double inside_solver = w.neighbor_search_s + w.density_s;
  out.push_back({"neighbour search", w.neighbor_search_s});
  out.push_back({"density (sums and kernel factors)", w.density_s});
  for (std::size_t k = 0; k < w.effects.size(); ++k) {
    const double s = k < w.effect_s.size() ? w.effect_s[k] : 0.0;
    out.push_back({std::string("effect ") + w.effects[k]->key(), s});
    inside_solver += s;
  }
  out.push_back({"solver (h update, pressure, forces, integration)", std::max(0.0, t.solver_s - inside_solver)});
  out.push_back({"re-sort", t.sort_s});
  out.push_back({"walls, removal, emitters", t.post_s});
  return out;
}

std::string format_stage_shares(const std::vector<StageTime>& stages, long steps) {
  double total = 0;
  for (const StageTime& s : stages) total += s.seconds;
  if (total <= 0 || steps <= 0) return "";
  std::string text = fmt::format("step time {:.2f} s over {} steps ({:.3f} ms/step):\n", total, steps,
                                 1e3 * total / double(steps));
  for (const StageTime& s : stages)
    text += fmt::format("  {:<50s} {:6.1f} %  {:9.3f} ms/step\n", s.name, 100 * s.seconds / total,
                        1e3 * s.seconds / double(steps));
  return text;
}

template std::vector<StageTime> step_stages<2>(const Simulation<2>&);
template std::vector<StageTime> step_stages<3>(const Simulation<3>&);

SimulateSummary simulate(const Scene& scene, const SimulateOptions& options, Progress* progress) {
  return scene.dimension == 2 ? run<2>(scene, options, progress) : run<3>(scene, options, progress);
}

}  // namespace vslsph
