#pragma once
// Files that appear whole or not at all: write to a temporary name in the same
// folder, flush, then rename over the target. A killed run leaves at most a
// stray "<name>.tmp-<host>-<pid>" file, never a half-written frame, and the
// next run that writes into that folder on the same host removes the strays of
// processes that are gone. (Another host's strays are left alone: on a farm's
// shared disk that process may still be writing.)

#include <functional>
#include <iosfwd>
#include <string>

namespace vslsph {

/// Writes `path` atomically through `write` (binary stream). Creates parent
/// folders. Throws std::runtime_error naming the file on any failure; the
/// previous content of `path` is then untouched.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// The temporary name used for `path` (for writers that need a file name,
/// such as OpenVDB's); rename it into place with commit_temporary().
std::string temporary_path(const std::string& path);
void commit_temporary(const std::string& temporary, const std::string& path);

}  // namespace vslsph
