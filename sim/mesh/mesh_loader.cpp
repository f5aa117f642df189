#include "sim/mesh/mesh_loader.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "sim/json_reader.h"

namespace vslsph {
namespace fs = std::filesystem;
namespace {

void check_readable(const std::string& path, const std::string& scene_file, const std::string& field) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(scene_file, field, "mesh file \"" + path + "\" does not exist");
  if (fs::is_directory(st)) throw InputError(scene_file, field, "mesh file \"" + path + "\" is a directory");
  if (fs::file_size(path, ec) == 0 || ec)
    throw InputError(scene_file, field, "mesh file \"" + path + "\" is empty");
}

}  // namespace

std::string file_digest(const std::string& path, const std::string& scene_file, const std::string& field) {
  check_readable(path, scene_file, field);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(scene_file, field, "cannot open mesh file \"" + path + "\"");
  std::uint64_t h = 1469598103934665603ull;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

TriMesh load_mesh(const std::string& path, const std::string& scene_file, const std::string& field) {
  check_readable(path, scene_file, field);
  Assimp::Importer importer;
  // Drop everything but positions so that JoinIdenticalVertices welds by position
  // (STL and OBJ store one vertex per face corner, with per-corner normals).
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                          aiComponent_TEXTURES | aiComponent_LIGHTS |
                                                          aiComponent_CAMERAS | aiComponent_MATERIALS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_PreTransformVertices;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (!scene) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    throw InputError(scene_file, field, "cannot read mesh file \"" + path + "\" (not a mesh, or corrupt): " + why);
  }
  TriMesh mesh;
  // Weld across assimp's meshes too, by exact position.
  std::map<std::array<Real, 3>, Index> index_of;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    std::vector<Index> remap(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      const std::array<Real, 3> key{Real(p.x), Real(p.y), Real(p.z)};
      auto [it, added] = index_of.emplace(key, Index(mesh.vertices.size()));
      if (added) mesh.vertices.emplace_back(key[0], key[1], key[2]);
      remap[v] = it->second;
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<Index, 3> t{remap[face.mIndices[0]], remap[face.mIndices[1]], remap[face.mIndices[2]]};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // collapsed by welding
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty())
    throw InputError(scene_file, field, "mesh file \"" + path + "\" holds no triangles");
  for (const Vec3& v : mesh.vertices)
    if (!v.allFinite()) throw InputError(scene_file, field, "mesh file \"" + path + "\" has non-finite vertices");
  return mesh;
}

}  // namespace vslsph
