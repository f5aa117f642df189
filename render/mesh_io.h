#pragma once
// Mesh and texture files: any format assimp reads (PLY from the surface stage,
// OBJ, STL, glTF, ...) into one welded TriangleMesh in the file's units (the
// scene's are metres), and image textures as linear RGB.

#include <string>

#include "render/image.h"
#include "render/mesh.h"

namespace vslsph::render {

/// Loads every mesh of the file, triangulated, vertices welded (OBJ/STL give
/// one vertex per corner), node transforms applied, first UV channel kept.
/// Throws std::runtime_error naming the file and assimp's reason.
TriangleMesh load_mesh(const std::string& path);

/// Writes a binary little-endian PLY (float x,y,z; list uchar int
/// vertex_indices): the surface stage's mesh format. Atomic.
void write_mesh_ply(const std::string& path, const TriangleMesh& mesh);

/// Loads an 8-bit image file (PNG, JPEG, ...) as linear RGB (sRGB decoded).
Image load_texture(const std::string& path);

}  // namespace vslsph::render
