#include "sim/mesh/mesh_loader.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sim/json_reader.h"
#include "sim/mesh/off_reader.h"
#include "sim/mesh/ply_reader.h"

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

std::string read_file(const std::string& path, const std::string& scene_file, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  if (!in || !(bytes << in.rdbuf())) throw InputError(scene_file, field, "cannot read mesh file \"" + path + "\"");
  return bytes.str();
}

// "ply" or "off" when our own reader takes the file (by extension or by its
// first line), else "" (assimp).
std::string own_format(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  const std::string_view head(magic, std::size_t(in.gcount()));
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".ply" || looks_like_ply(head)) return "ply";
  if (ext == ".off" || looks_like_off(head)) return "off";
  return "";
}

// Welds `ply`'s vertices by exact position (as assimp's JoinIdenticalVertices
// does for the other formats) and drops the triangles that welding collapses.
TriMesh welded(const FileMesh& ply) {
  TriMesh mesh;
  std::map<std::array<Real, 3>, Index> index_of;
  std::vector<Index> remap(ply.vertices.size());
  for (std::size_t v = 0; v < ply.vertices.size(); ++v) {
    const std::array<Real, 3> key{Real(ply.vertices[v][0]), Real(ply.vertices[v][1]), Real(ply.vertices[v][2])};
    auto [it, added] = index_of.emplace(key, Index(mesh.vertices.size()));
    if (added) mesh.vertices.emplace_back(key[0], key[1], key[2]);
    remap[v] = it->second;
  }
  for (const auto& t : ply.triangles) {
    const std::array<Index, 3> w{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (w[0] != w[1] && w[1] != w[2] && w[0] != w[2]) mesh.triangles.push_back(w);
  }
  return mesh;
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
  if (const std::string format = own_format(path); !format.empty()) {
    // Our own readers: assimp 5.2 crashes, hangs or aborts on corrupt PLY and OFF files (ply_reader.h, off_reader.h).
    TriMesh mesh;
    const std::string bytes = read_file(path, scene_file, field);
    try {
      mesh = welded(format == "ply" ? parse_ply_mesh(bytes) : parse_off_mesh(bytes));
    } catch (const std::runtime_error& e) {
      throw InputError(scene_file, field, "cannot read mesh file \"" + path + "\" (" + format + "): " + e.what());
    }
    if (mesh.triangles.empty()) throw InputError(scene_file, field, "mesh file \"" + path + "\" holds no triangles");
    return mesh;
  }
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
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= am->mNumVertices)  // a corrupt file: assimp does not check every format
          throw InputError(scene_file, field,
                           "mesh file \"" + path + "\" is corrupt: face " + std::to_string(f) + " names vertex " +
                               std::to_string(face.mIndices[k]) + " of " + std::to_string(am->mNumVertices));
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

void export_mesh(const TriMesh& mesh, const std::string& path, const std::string& format) {
  aiScene scene;  // its destructor frees everything allocated below
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene.mNumMaterials = 1;
  aiMesh* m = new aiMesh();
  scene.mMeshes = new aiMesh*[1]{m};
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = unsigned(mesh.vertices.size());
  m->mVertices = new aiVector3D[mesh.vertices.size()];
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    m->mVertices[i] = aiVector3D(float(mesh.vertices[i][0]), float(mesh.vertices[i][1]), float(mesh.vertices[i][2]));
  m->mNumFaces = unsigned(mesh.triangles.size());
  m->mFaces = new aiFace[mesh.triangles.size()];
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    m->mFaces[t].mNumIndices = 3;
    m->mFaces[t].mIndices = new unsigned[3]{mesh.triangles[t][0], mesh.triangles[t][1], mesh.triangles[t][2]};
  }
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format, path) != aiReturn_SUCCESS)
    throw std::runtime_error(path + ": cannot export the mesh as \"" + format + "\": " + exporter.GetErrorString());
}

}  // namespace vslsph
