#pragma once
// Scratch paths for tests, one set per test process and removed when it exits:
// the suite run from two clones on one machine (a developer's beside CI's) must
// neither share nor delete each other's files, and runs must not pile up
// folders in the temp dir. (Children forked by a test leave with _exit, which
// runs no exit handlers, so they do not remove their parent's files.)
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace vslsph::test {

namespace detail {
inline std::vector<std::filesystem::path>& temp_paths() {
  static std::vector<std::filesystem::path> paths;
  return paths;
}
inline void remove_temp_paths() {
  std::error_code ignored;
  for (const auto& p : temp_paths()) std::filesystem::remove_all(p, ignored);
}
}  // namespace detail

/// temp_directory_path() / "vslsph_<stem>_<pid><extension>" for name
/// "<stem><extension>" (the extension kept last: readers pick a format by it):
/// a file or folder name of this process's own, removed (with what is inside)
/// when the process exits.
inline std::filesystem::path temp_path(const std::string& name) {
  // The list is made before the handler is registered, so it outlives it.
  static const bool registered = (detail::temp_paths(), std::atexit(detail::remove_temp_paths) == 0);
  (void)registered;
  const std::filesystem::path n(name);
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("vslsph_" + n.stem().string() + "_" + std::to_string(::getpid()) +
                                   n.extension().string());
  auto& paths = detail::temp_paths();
  if (std::find(paths.begin(), paths.end(), p) == paths.end()) paths.push_back(p);
  return p;
}

/// temp_path(name) as an empty, existing folder.
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const std::filesystem::path dir = temp_path(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vslsph::test
