#include "apps/cli.h"

#include <fmt/format.h>
#include <omp.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

namespace vslsph::cli {

void set_threads(int n) {
  if (n <= 0) n = int(std::thread::hardware_concurrency());
  if (n <= 0) n = 1;
  omp_set_num_threads(n);
  static std::unique_ptr<tbb::global_control> tbb_limit;
  tbb_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(n));
}

void parse_frame_range(const std::string& text, int* first, int* last) {
  try {
    const auto dash = text.find('-');
    std::size_t used = 0;
    if (dash == std::string::npos) {
      *first = *last = std::stoi(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } else {
      *first = std::stoi(text.substr(0, dash), &used);
      if (used != dash) throw std::invalid_argument(text);
      const std::string rest = text.substr(dash + 1);
      *last = std::stoi(rest, &used);
      if (used != rest.size()) throw std::invalid_argument(text);
    }
  } catch (const std::logic_error&) {
    throw CLI::ValidationError("--frames", "expected A-B or A (frame numbers from 1), got \"" + text + "\"");
  }
  if (*first < 1 || *last < *first)
    throw CLI::ValidationError("--frames", "expected 1 <= A <= B, got \"" + text + "\"");
}

namespace {

std::string duration_text(double s) {
  if (s < 0) return "?";
  const long t = long(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

// The first SIGINT or SIGTERM is recorded and polled between steps and frames;
// a second one restores the default action and re-raises, so an impatient user
// (or a farm's kill escalation) still ends the process at once.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_stop_signal = sig;
}

class ConsoleProgress final : public Progress {
 public:
  ConsoleProgress() : tty_(::isatty(::fileno(stderr)) != 0) {
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = on_stop_signal;
    action.sa_flags = SA_RESTART;  // a blocking read or write (a pipe to ffmpeg) goes on instead of failing with EINTR
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &previous_int_);
    ::sigaction(SIGTERM, &action, &previous_term_);
  }
  ~ConsoleProgress() override {
    ::sigaction(SIGINT, &previous_int_, nullptr);
    ::sigaction(SIGTERM, &previous_term_, nullptr);
    if (tty_ && drawn_) std::fputc('\n', stderr);
  }
  bool cancelled() override { return g_stop_signal != 0; }
  void update(const ProgressInfo& p) override {
    std::string line = fmt::format("[{}] frame {}/{}", p.stage, p.frame, p.last_frame);
    if (p.sim_time_s >= 0) line += fmt::format("  t {:.3f} s", p.sim_time_s);
    if (p.steps_per_s > 0) line += fmt::format("  {:.1f} steps/s", p.steps_per_s);
    line += "  ETA " + duration_text(p.eta_s);
    if (tty_) {
      if (!p.message.empty()) fmt::print(stderr, "\r\033[K{}\n", p.message);
      fmt::print(stderr, "\r\033[K{}", line);
      drawn_ = true;
    } else if (!p.message.empty()) {
      // A log (file, pipe): one line per finished frame; within-frame updates only move a terminal's line.
      fmt::print(stderr, "{}  (ETA {})\n", p.message, duration_text(p.eta_s));
    }
    std::fflush(stderr);
  }

 private:
  bool tty_;
  bool drawn_ = false;
  struct sigaction previous_int_, previous_term_;
};

}  // namespace

std::unique_ptr<Progress> make_console_progress() { return std::make_unique<ConsoleProgress>(); }

int stop_signal() { return int(g_stop_signal); }

int report_stop(const char* stage) {
  const int sig = stop_signal();
  if (sig == 0) return 0;
  fmt::print(stderr,
             "\n{}: stopped by {}; every frame written so far is complete (no file is left half-written). Run the "
             "same command again to resume.\n",
             stage, sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal");
  return 128 + sig;
}

}  // namespace vslsph::cli
