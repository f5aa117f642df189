// vslsph: scene file -> simulation -> particle frames -> surfaces -> renders -> video.
#include <fmt/format.h>

#include <unistd.h>

#include <cstdlib>
#include <exception>

#include "apps/cli.h"
#include "sim/json_reader.h"

int main(int argc, char** argv) {
  using namespace vslsph;
  // Passive OpenMP waits unless the user chose a policy: threads spinning at
  // barriers starve a loaded machine (a second job, a render-farm node). Beside
  // other CPU-heavy jobs a VSLSPH step ran 2.8x faster passive than active
  // (docs/benchmarks.md, issue 14). libgomp reads OMP_WAIT_POLICY when it is
  // loaded, before main, so the process re-executes itself once with it set;
  // if that fails it runs on with the runtime's default.
  if (std::getenv("OMP_WAIT_POLICY") == nullptr && setenv("OMP_WAIT_POLICY", "PASSIVE", 1) == 0)
    execv("/proc/self/exe", argv);
  CLI::App app{"vslsph: SPH fluid animation with variable smoothing length (VSLSPH, Li et al. 2023), "
               "baseline solvers, OpenVDB surfaces and headless rendering."};
  app.set_version_flag("--version", std::string("vslsph ") + VSLSPH_VERSION);
  app.require_subcommand(1);
  const std::vector<cli::Command> commands = {
      cli::add_check_command(app),
      cli::add_simulate_command(app),
      cli::add_surface_command(app),
      cli::add_info_command(app),
      cli::add_render_command(app),
      cli::add_preview_command(app),
      cli::add_video_command(app),
      cli::add_run_command(app),
      cli::add_study_command(app),
      cli::add_bench_command(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return cli::kUsageError;
  }
  try {
    for (const cli::Command& command : commands)
      if (command.app->parsed()) return command.action();
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return cli::kUsageError;
  } catch (const CLI::ValidationError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return cli::kUsageError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return cli::kRuntimeError;
  }
  return cli::kUsageError;
}
