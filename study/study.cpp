#include "study/study.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include "render/image.h"
#include "render/preview/preview_stage.h"
#include "sim/guard.h"
#include "sim/io/atomic_file.h"
#include "sim/io/particle_frame.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "study/run_table.h"
#include "study/surge_front.h"

namespace vslsph::study {
namespace fs = std::filesystem;

namespace {

constexpr const char* kMarker = "study_done.json";

struct Column {
  double origin = 0, a = 0, n2 = 1;
};

Column column_of(const Scene& scene) {
  if (scene.fluid.empty() || scene.fluid[0].box.min.size() < 2) return {0, 1, 1};
  const BoxDesc& b = scene.fluid.at(0).box;
  return {b.min[0], b.max[0] - b.min[0], (b.max[1] - b.min[1]) / (b.max[0] - b.min[0])};
}

double gravity_norm(const Scene& scene) {
  double g = 0;
  for (double x : scene.gravity) g += x * x;
  return std::sqrt(g);
}

/// The finished-run marker, if present and made for this scene.
bool read_marker(const std::string& path, const std::string& hash, RunResult* r) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("scene_hash").get<std::string>() != hash) return false;
    r->stable = j.at("stable").get<bool>();
    r->reason = j.at("reason").get<std::string>();
    return true;
  } catch (const std::exception&) {
    return false;  // a torn or foreign marker: run again
  }
}

void write_marker(const std::string& path, const std::string& hash, const RunResult& r, double wall_s) {
  nlohmann::json j = {{"scene_hash", hash}, {"stable", r.stable}, {"reason", r.reason}, {"simulate_wall_s", wall_s}};
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

std::string series_line(const RunResult& r, const FrameRow& f, const Column& col, double g) {
  auto num = [](double x) { return std::isfinite(x) ? fmt::format("{:.6g}", x) : std::string(); };
  const double Z = std::isfinite(f.front_m) ? (f.front_m - col.origin) / col.a : kNone;
  const double T = f.time_s * std::sqrt(col.n2 * g / col.a);
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}", r.spec.label, r.spec.method_label, f.frame,
                     num(f.time_s), num(f.neighbors_mean), num(f.neighbors_var), num(f.density_err_mean),
                     num(f.density_err_max), num(f.kinetic_energy), num(f.potential_energy), num(f.front_m),
                     num(Z), num(T));
}

std::string python_interpreter() {
  // Debian's python3 carries python3-matplotlib; a python3 earlier on PATH (pyenv) may not.
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

StudySummary run_study(const StudyDesc& study, const StudyOptions& options, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<RunSpec> specs = expand_runs(study);
  StudySummary summary;
  summary.out_dir = options.out_dir.empty() ? (fs::path("out") / "study" / study.name).string() : options.out_dir;
  summary.runs = int(specs.size());
  fs::create_directories(summary.out_dir);

  std::vector<FrontPoint> front_data;
  if (study.front.enabled) {
    front_data = read_front_data(study.front.data_path);
    const Scene base = parse_scene(study.base.dump(), study.scene_path);
    const Column col = column_of(base);
    if (std::abs(col.n2 - study.front.n2) > 0.05 * study.front.n2)
      throw InputError(study.file, "front.n2",
                       fmt::format("the data is for a column of height/width {:g}, the base scene's fluid[0] has "
                                   "{:.3g}", study.front.n2, col.n2));
  }

  std::vector<RunResult> results;
  std::vector<std::vector<FrameRow>> frames_of;
  std::vector<Scene> scenes;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    RunResult r;
    r.spec = specs[k];
    const Scene scene = parse_scene(r.spec.scene.dump(), study.scene_path);
    const std::string dir = (fs::path(summary.out_dir) / "runs" / r.spec.label).string();
    fs::create_directories(dir);
    write_file_atomically((fs::path(dir) / "scene.json").string(),
                          [&](std::ostream& out) { out << r.spec.scene.dump(2) << '\n'; });
    const std::string marker = (fs::path(dir) / kMarker).string();
    if (read_marker(marker, scene.hash, &r)) {
      ++summary.skipped;
      fmt::print(stderr, "[study] run {}/{} {}: finished earlier, not run again\n", k + 1, specs.size(), r.spec.label);
    } else {
      fmt::print(stderr, "[study] run {}/{} {}: simulating\n", k + 1, specs.size(), r.spec.label);
      SimulateOptions opt;
      opt.out_dir = dir;
      opt.checkpoint_keep = 1;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const SimulateSummary s = simulate(scene, opt, progress);
        if (s.cancelled) {
          summary.cancelled = true;
          break;
        }
      } catch (const GuardError& e) {
        // The guard (a NaN, a density or neighbour bound) or the dt_min refusal stopped the run: its row
        // says so and the study goes on. Anything else (a full disk, a bad scene) ends the study.
        r.stable = false;
        r.reason = e.what();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      write_marker(marker, scene.hash, r, wall);
      ++summary.simulated;
      fmt::print(stderr, "[study] run {}/{} {}: {} in {:.1f} s{}\n", k + 1, specs.size(), r.spec.label,
                 r.stable ? "finished" : "UNSTABLE", wall, r.stable ? "" : " (" + r.reason + ")");
    }

    std::vector<FrameRow> frames;
    try {
      frames = read_stats((fs::path(dir) / "stats.csv").string());
    } catch (const std::runtime_error& e) {
      if (r.stable) throw;  // a finished run without readable stats is an I/O fault
    }
    summarize(frames, scene.time.end_s, scene.time.fps, &r);
    if (study.front.enabled && !frames.empty()) {
      const Column col = column_of(scene);
      FrontOptions fo;
      fo.origin_m = col.origin;
      fo.bin_m = scene.spacing();
      fo.min_fraction = study.front.min_fraction;
      fo.max_gap_bins = study.front.max_gap_bins;
      std::vector<double> t, x;
      for (FrameRow& f : frames) {
        const std::string vdb = frame_path((fs::path(dir) / "particles").string(), "particles", f.frame, "vdb");
        if (!fs::exists(vdb)) continue;
        f.front_m = surge_front(read_particle_frame_vdb(vdb).position, fo);
        t.push_back(f.time_s);
        x.push_back(f.front_m);
      }
      const double z_limit = (scene.domain.max[0] - col.origin - 2 * scene.spacing()) / col.a;
      const FrontComparison c =
          compare_front(t, x, col.origin, col.a, study.front.n2, gravity_norm(scene), z_limit, front_data);
      r.front_rms = c.rms;
      r.front_bias = c.bias;
      r.front_points = c.points;
    }
    if (!r.stable) ++summary.unstable;
    results.push_back(r);
    frames_of.push_back(std::move(frames));
    scenes.push_back(scene);
  }

  apply_speedups(results, study.reference_method);
  write_table_csv((fs::path(summary.out_dir) / "table1.csv").string(), results);
  write_table_md((fs::path(summary.out_dir) / "table1.md").string(), results,
                 "Study " + study.name + " (base scene " + study.scene_path + ")");
  write_file_atomically((fs::path(summary.out_dir) / "series.csv").string(), [&](std::ostream& out) {
    out << "run,method,frame,time,neighbors_mean,neighbors_var,density_err_mean,density_err_max,kinetic_energy,"
           "potential_energy,front_m,front_Z,front_T\n";
    for (std::size_t k = 0; k < results.size(); ++k) {
      const Column col = column_of(scenes[k]);
      for (const FrameRow& f : frames_of[k]) out << series_line(results[k], f, col, gravity_norm(scenes[k])) << '\n';
    }
  });
  if (study.front.enabled) {
    std::ifstream in(study.front.data_path);
    std::stringstream text;
    text << in.rdbuf();
    write_file_atomically((fs::path(summary.out_dir) / "front_data.csv").string(),
                          [&](std::ostream& out) { out << text.str(); });
  }

  // Figs. 3 and 6: every run at one instant, one colour range across runs.
  if (options.figures && !results.empty() && !summary.cancelled) {
    const Scene& first = scenes.front();
    const double t_snap = std::isnan(study.snapshot_s) ? first.time.end_s / 2 : study.snapshot_s;
    const int frame = std::max(1, int(std::lround(t_snap * first.time.fps)));
    std::vector<std::pair<std::size_t, ParticleFrame>> snaps;
    std::vector<float> nbs, rhos;
    for (std::size_t k = 0; k < results.size(); ++k) {
      const std::string vdb = frame_path((fs::path(summary.out_dir) / "runs" / results[k].spec.label / "particles")
                                             .string(), "particles", frame, "vdb");
      if (!fs::exists(vdb)) continue;
      ParticleFrame pf = read_particle_frame_vdb(vdb);
      for (std::int32_t n : pf.neighbors) nbs.push_back(float(n));
      for (float rho : pf.density)
        if (std::isfinite(rho)) rhos.push_back(rho);
      snaps.emplace_back(k, std::move(pf));
    }
    // One colour range for every run: the 0.5 % and 99.5 % quantiles over all runs' particles, so a few
    // splash particles do not flatten the bulk's colours (the legend gives the range).
    auto quantile = [](std::vector<float>& v, double q) {
      if (v.empty()) return 0.0;
      const std::size_t i = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
      std::nth_element(v.begin(), v.begin() + long(i), v.end());
      return double(v[i]);
    };
    const double nb_lo = quantile(nbs, 0.005), nb_hi = quantile(nbs, 0.995);
    const double rho_lo = quantile(rhos, 0.005), rho_hi = quantile(rhos, 0.995);
    try {
      for (const auto& [k, pf] : snaps) {
        for (const bool density : {false, true}) {
          render::PreviewSettings ps = render::parse_preview_settings(scenes[k]);
          ps.width = study.preview_width;
          ps.height = 0;
          ps.color = density ? render::PreviewQuantity::kDensity : render::PreviewQuantity::kNeighbors;
          ps.fixed_range = true;
          ps.range_low = density ? rho_lo : nb_lo;
          ps.range_high = density ? rho_hi : nb_hi;
          if (!(ps.range_high > ps.range_low)) ps.range_high = ps.range_low + 1;
          render::PreviewPainter painter(scenes[k], ps);
          const std::string png = (fs::path(summary.out_dir) /
                                   ((density ? "density_" : "neighbors_") + results[k].spec.label + ".png"))
                                      .string();
          render::write_png(png, painter.paint(pf, frame));
        }
      }
      summary.figures_written = !snaps.empty();
      if (snaps.empty()) summary.warnings += fmt::format("no run reached frame {} (t = {:g} s): no Figs. 3/6\n", frame, t_snap);
    } catch (const std::exception& e) {
      summary.warnings += std::string("Figs. 3/6 not drawn: ") + e.what() + "\n";
    }
  }

  if (options.plots && !summary.cancelled) {
    std::string script = options.plot_script;
    if (script.empty() && std::getenv("VSLSPH_PLOT_STUDY")) script = std::getenv("VSLSPH_PLOT_STUDY");
#ifdef VSLSPH_PLOT_STUDY_SCRIPT
    if (script.empty()) script = VSLSPH_PLOT_STUDY_SCRIPT;
#endif
    if (!fs::exists(script)) {
      summary.warnings += "plots not drawn: no plot script at " + script + " (set VSLSPH_PLOT_STUDY)\n";
    } else {
      const std::string cmd = python_interpreter() + " " + shell_quoted(script) + " " + shell_quoted(summary.out_dir);
      const int rc = std::system(cmd.c_str());
      const int status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
      if (status == 0)
        summary.plots_written = true;
      else
        summary.warnings += fmt::format("plots not drawn: {} exited with status {}{} (the CSVs are written)\n", cmd,
                                        status, status == 3 ? ": matplotlib is missing" : "");
    }
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace vslsph::study
