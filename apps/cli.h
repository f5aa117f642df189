#pragma once
// Shared pieces of the vslsph subcommands: exit codes, thread control,
// frame ranges and progress reporting.

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>

#include "sim/progress.h"

namespace vslsph::cli {

enum ExitCode { kOk = 0, kRuntimeError = 1, kUsageError = 2 };

/// A registered subcommand and its action, run after parsing; the action
/// returns an ExitCode.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> action;
};

/// Limits OpenMP and TBB to n threads (n <= 0: all cores).
void set_threads(int n);

/// Parses "A-B" or "A" into [first, last]; throws CLI::ValidationError.
void parse_frame_range(const std::string& text, int* first, int* last);

/// A carriage-return progress line on a terminal; otherwise (a log file or pipe) one line per finished frame.
/// While it exists, SIGINT and SIGTERM ask the stage to stop (Progress::cancelled): simulate abandons the
/// frame it is stepping, surface and render finish theirs; every file written is complete. A second signal
/// ends the process at once.
std::unique_ptr<Progress> make_console_progress();

/// The signal (SIGINT, SIGTERM) that asked the running stage to stop, or 0.
int stop_signal();

/// If a signal stopped `stage`, prints how to resume and returns the exit code 128 + signal (the shell's
/// convention: 130 for SIGINT, 143 for SIGTERM); otherwise returns 0.
int report_stop(const char* stage);

// Each subcommand registers itself and returns its action.
Command add_check_command(CLI::App& app);
Command add_simulate_command(CLI::App& app);
Command add_surface_command(CLI::App& app);
Command add_info_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_preview_command(CLI::App& app);
Command add_video_command(CLI::App& app);
Command add_run_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_bench_command(CLI::App& app);

}  // namespace vslsph::cli
