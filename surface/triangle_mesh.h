#pragma once
// Triangle meshes of the fluid surface and their PLY files, the format the
// render stage reads (with sim/mesh/ply_reader.h, not assimp):
//   binary_little_endian 1.0; element vertex: float x, y, z (metres, Y up);
//   element face: property list uchar int vertex_indices (triangles,
//   counter-clockwise seen from outside).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vslsph {

struct TriangleMesh {
  std::vector<std::array<float, 3>> vertices;      ///< m
  std::vector<std::array<std::int32_t, 3>> faces;  ///< vertex indices, counter-clockwise from outside
};

/// Writes `mesh` as a binary little-endian PLY, atomically, with `comments`
/// ("key value" lines, no newline) in its header. Throws std::runtime_error.
void write_mesh_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<std::string>& comments = {});

/// The value of header line "comment <key> <value>" of a PLY file; empty if
/// the file has no such line or cannot be read (only the header is read).
std::string read_ply_comment(const std::string& path, const std::string& key);

/// Reads a PLY written by write_mesh_ply, or any other ascii or binary PLY
/// mesh (sim/mesh/ply_reader.h; polygons fan-triangulated). Throws
/// std::runtime_error naming the file for a corrupt or truncated one.
TriangleMesh read_mesh_ply(const std::string& path);

/// Signed enclosed volume, m^3 (sum of origin tetrahedra; positive for a
/// closed mesh wound counter-clockwise seen from outside).
double mesh_signed_volume(const TriangleMesh& mesh);

}  // namespace vslsph
