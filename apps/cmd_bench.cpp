// vslsph bench: the simulation core's throughput figures (issue 14, docs/benchmarks.md).
#include <fmt/format.h>

#include "apps/cli.h"
#include "study/throughput.h"

namespace vslsph::cli {

Command add_bench_command(CLI::App& app) {
  auto* sub = app.add_subcommand("bench", "Time the simulation core on the 3D dam break (VSLSPH, WCSPH at 131328 "
                                          "particles, DFSPH at 59319, VSLSPH at 1 M) and write summary.json/md");
  auto o = std::make_shared<study::ThroughputOptions>();
  auto threads = std::make_shared<int>(0);
  auto no_million = std::make_shared<bool>(false);
  sub->add_option("--out", o->out_dir, "Output folder (default: out/bench)");
  sub->add_option("--scenes", o->scenes_dir, "Folder with dam_break_3d.json and bench/ (default: scenes)");
  sub->add_option("--threads", *threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--time", o->window_s, "Simulated time of the 131k runs, s (default: 0.6, impact included)");
  sub->add_option("--dfsph-time", o->dfsph_window_s, "Simulated time of the 59k DFSPH run, s (default: 0.5)");
  sub->add_option("--scaling-steps", o->scaling_steps, "Steps timed at 131k and at 1 M (default: 20)");
  sub->add_flag("--no-1m", *no_million, "Skip the 1 M particle run (about 1.2 GB resident)");
  return {sub, [o, threads, no_million] {
            set_threads(*threads);
            o->million = !*no_million;
            o->version = VSLSPH_VERSION;
            const study::ThroughputSummary s =
                study::run_throughput_bench(*o, [](const std::string& line) { fmt::print(stderr, "{}\n", line); });
            fmt::print(stderr, "{}\n{}\n", s.json_path, s.markdown_path);
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
