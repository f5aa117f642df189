#pragma once
// The triangles of an OFF file (Geomview's Object File Format, as in the
// Princeton Shape Benchmark and CGAL's data: the dragon scene's mesh), read by
// our own code: a header line OFF (or COFF, NOFF, CNOFF), "nv nf ne", nv lines
// whose first three numbers are x y z, nf lines "n i_1 ... i_n" (anything after
// the indices, such as a colour, ignored); '#' starts a comment. Counts are
// checked against the file's size before anything is allocated, every index
// against nv. It replaces assimp for OFF: assimp 5.2 segfaulted on a face line
// with a stray byte (found by fuzz/mesh_fuzzer.cpp).

#include <string_view>

#include "sim/mesh/ply_reader.h"

namespace vslsph {

/// Parses a whole OFF file. Throws std::runtime_error saying what is wrong
/// and on which line, without a file name.
FileMesh parse_off_mesh(std::string_view bytes);

/// True if `bytes` starts with an OFF header line.
bool looks_like_off(std::string_view bytes);

}  // namespace vslsph
