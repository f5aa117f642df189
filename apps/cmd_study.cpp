// vslsph study STUDY.json: an accuracy-vs-time study (issue 11, docs/accuracy-vs-time.md).
#include <fmt/format.h>

#include "apps/cli.h"
#include "study/study.h"

namespace vslsph::cli {

Command add_study_command(CLI::App& app) {
  auto* sub = app.add_subcommand("study", "Run every combination of a study's axes (method, dt, cfl, speed of "
                                          "sound, tolerance, particle radius), resumably, and write table1.csv/md, "
                                          "series.csv and the plots under out/study/<name>");
  struct Args {
    std::string study, out;
    int threads = 0;
    bool no_plots = false, no_figures = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("study", a->study, "Study file (JSON, e.g. scenes/studies/tiny.json)")->required();
  sub->add_option("--out", a->out, "Output folder (default: out/study/<name>)");
  sub->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-plots", a->no_plots, "Do not call scripts/plot_study.py");
  sub->add_flag("--no-figures", a->no_figures, "Do not draw neighbors_<run>.png / density_<run>.png");
  return {sub, [a] {
            set_threads(a->threads);
            const study::StudyDesc desc = study::load_study(a->study);
            study::StudyOptions opt;
            opt.out_dir = a->out;
            opt.plots = !a->no_plots;
            opt.figures = !a->no_figures;
            auto progress = make_console_progress();
            const study::StudySummary s = study::run_study(desc, opt, progress.get());
            progress.reset();
            if (const int code = report_stop("study")) return code;
            fmt::print(stderr, "{}: {} runs ({} simulated, {} finished earlier, {} unstable) in {:.1f} s\n", s.out_dir,
                       s.runs, s.simulated, s.skipped, s.unstable, s.wall_s);
            if (!s.warnings.empty()) fmt::print(stderr, "warning: {}", s.warnings);
            return int(s.cancelled ? kRuntimeError : kOk);
          }};
}

}  // namespace vslsph::cli
