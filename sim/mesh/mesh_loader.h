#pragma once
// Reading triangle meshes from the files DCC tools export, through assimp
// (OBJ, PLY, STL, OFF, glTF/GLB, FBX, Collada, 3DS and whatever else assimp
// 5.2 reads). The only header of the project that stands between assimp and
// the rest: assimp is included by mesh_loader.cpp alone. PLY and OFF files
// (by extension or by their first line) never reach assimp: our own readers
// (ply_reader.h, off_reader.h) check them, since assimp crashed on corrupt ones.
//
// Units and axes: coordinates are taken as they are in the file (the scene's
// scale/rotation/translation then apply), read as metres with Y up. Node
// transforms of scene formats (glTF, FBX, Collada) are applied. A Z-up file
// (Blender's STL/PLY/OBJ exports without "Y up") needs "rotation": [-90, 0, 0].

#include <string>

#include "sim/mesh/triangle_mesh.h"

namespace vslsph {

/// Loads every triangle of every mesh in `path`, welded into one vertex array
/// (vertices at exactly the same position are merged, so that per-corner
/// formats such as STL and OBJ give the mesh's true vertex count). Points and
/// lines are dropped; polygons are triangulated.
/// Throws InputError(scene_file, field, ...) naming `path` when the file is
/// missing, empty, unreadable, not a mesh, or holds no triangle.
TriMesh load_mesh(const std::string& path, const std::string& scene_file, const std::string& field);

/// Writes `mesh` through assimp's exporters, for tools and tests; `format` is
/// an assimp export id: "obj", "stl", "stlb", "ply", "plyb", "gltf2", "glb2",
/// "fbx", "fbxa", "collada", ... Throws std::runtime_error naming the file.
void export_mesh(const TriMesh& mesh, const std::string& path, const std::string& format);

/// FNV-1a digest of a file's bytes (hex), for cache keys and checkpoint
/// guards. Throws InputError like load_mesh if the file cannot be read.
std::string file_digest(const std::string& path, const std::string& scene_file, const std::string& field);

}  // namespace vslsph
