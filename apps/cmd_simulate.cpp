// vslsph simulate SCENE: particle frames, checkpoints and stats.csv.
#include <fmt/format.h>

#include "apps/cli.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "sim/solver.h"

namespace vslsph::cli {

Command add_simulate_command(CLI::App& app) {
  auto* sub = app.add_subcommand("simulate", "Simulate a scene: particle frames (VDB Points), checkpoints "
                                             "and stats.csv in the output folder; resumes unless --force");
  struct Args {
    std::string scene, out, frames, solver;
    int threads = 0;
    int keep = 3;
    bool force = false, ply = false, z_up = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub->add_option("--out", a->out, "Output folder (default: out/<scene name>)");
  sub->add_option("--frames", a->frames, "Frame range A-B (from 1); default: all");
  sub->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  std::string names;
  for (const auto& n : solver_names()) names += (names.empty() ? "" : ", ") + n;
  sub->add_option("--solver", a->solver, "Run under another solver method (" + names + ")");
  sub->add_flag("--force", a->force, "Recompute frames that are already complete");
  sub->add_flag("--ply", a->ply, "Also write PLY particle files (for Blender)");
  sub->add_flag("--z-up", a->z_up, "Write PLY files Z up (Blender's axes) instead of Y up");
  sub->add_option("--keep-checkpoints", a->keep, "Keep only the newest N checkpoints (0: all)")
      ->check(CLI::NonNegativeNumber);
  return {sub, [a] {
            set_threads(a->threads);
            const Scene scene = load_scene(a->scene);
            SimulateOptions opt;
            opt.out_dir = a->out;
            if (!a->frames.empty()) parse_frame_range(a->frames, &opt.first_frame, &opt.last_frame);
            opt.force = a->force;
            opt.solver = a->solver;
            opt.ply = a->ply;
            opt.z_up = a->z_up;
            opt.checkpoint_keep = a->keep;
            auto progress = make_console_progress();
            const SimulateSummary s = simulate(scene, opt, progress.get());
            progress.reset();
            if (const int code = report_stop("simulate")) return code;
            const std::string dir = opt.out_dir.empty() ? default_output_dir(scene.name) : opt.out_dir;
            if (s.frames_written == 0 && s.steps == 0)
              fmt::print(stderr, "{}: every requested frame is complete (use --force to recompute)\n", dir);
            else
              fmt::print(stderr, "{}: {} frames written, {} steps in {:.1f} s{}\n", dir, s.frames_written,
                         s.steps, s.wall_s,
                         s.resumed_from ? fmt::format(" (resumed after frame {})", s.resumed_from) : "");
            fmt::print(stderr, "{}", format_stage_shares(s.stages, s.steps));
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
