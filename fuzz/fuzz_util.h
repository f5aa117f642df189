#pragma once
// Shared by the libFuzzer targets (fuzz/*_fuzzer.cpp) and their seed writer:
// the scene whose checkpoints the checkpoint target reads, and a scratch file
// for readers that take a path. See docs/reliability.md for how to run them.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace vslsph::fuzz {

/// The checkpoint test's tiny 2D dam break with an emitter, under VSLSPH
/// (carried per-particle attributes, solver state, emitter layers).
inline const char* kCheckpointScene = R"({"dimension": 2, "particle_radius": 0.01, "gravity": [0, -9.81],
  "domain": {"min": [0, 0], "max": [1.6, 0.8]},
  "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}],
  "emitters": [{"position": [1.0, 0.6], "direction": [0, -1], "speed": 1, "radius": 0.03}],
  "time": {"end": 0.2, "fps": 25, "dt_max": 0.002},
  "solver": {"method": "vslsph", "h_update": "incremental"}})";

/// Writes `data` to /tmp/vslsph_fuzz_<pid><suffix> (one per process, reused) and returns its path.
inline std::string scratch_file(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
  const std::string path = "/tmp/vslsph_fuzz_" + std::to_string(::getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

/// A finding: an exception of a type the reader's contract does not allow.
[[noreturn]] inline void unexpected(const char* what) {
  std::fprintf(stderr, "FUZZ FINDING: unexpected exception: %s\n", what);
  std::abort();
}

}  // namespace vslsph::fuzz
