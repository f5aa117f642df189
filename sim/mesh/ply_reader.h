#pragma once
// The triangles of a PLY file (Turk's polygon file format, as specified in
// Bourke's "PLY - Polygon File Format"), read by our own code: ascii,
// binary_little_endian and binary_big_endian, any scalar type for the vertex
// positions x, y, z, any list type for the faces' vertex_indices (or
// vertex_index). Other elements and properties are walked over and ignored.
//
// Every count is checked against the bytes the file holds before anything is
// allocated from it, and every face index against the vertex count, so a
// corrupt file is an error and never a crash. It replaces assimp for PLY:
// assimp 5.2 crashed in its post-processing on an out-of-range face index of
// a corrupt binary PLY, hung on a truncated ascii one, and segfaulted on a
// valid 177k-face one. sim/ reads obstacle meshes with it (load_mesh), surface/
// and render/ the fluid meshes (read_mesh_ply).

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vslsph {

/// The triangles of a mesh file as stored, before welding (also what
/// off_reader.h gives).
struct FileMesh {
  std::vector<std::array<double, 3>> vertices;          ///< x y z as stored in the file (the caller's units)
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< faces fan-triangulated (corner 0, k, k + 1);
                                                        ///< faces of fewer than 3 corners dropped
};

/// Parses a whole PLY file held in `bytes`. Throws std::runtime_error whose
/// message says what is wrong and where (element, row, property), without
/// a file name. Vertices must be finite, indices below the vertex count.
FileMesh parse_ply_mesh(std::string_view bytes);

/// Reads `path` and parses it. Throws std::runtime_error "PATH: what".
FileMesh read_ply_mesh(const std::string& path);

/// True if `bytes` starts like a PLY file (the magic line "ply").
bool looks_like_ply(std::string_view bytes);

}  // namespace vslsph
