#include "render/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstring>
#include <ostream>
#include <stdexcept>

#include "sim/io/atomic_file.h"

namespace vslsph::render {

namespace {

void add_node(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, TriangleMesh* out) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
    const auto base = std::uint32_t(out->vertices.size());
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      const aiVector3D p = transform * m->mVertices[i];
      out->vertices.emplace_back(p.x, p.y, p.z);
      if (m->HasTextureCoords(0)) out->uv.emplace_back(m->mTextureCoords[0][i].x, m->mTextureCoords[0][i].y);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines after triangulation
      out->triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) add_node(scene, node->mChildren[c], transform, out);
}

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  Assimp::Importer importer;
  // Drop normals so that STL's per-face normals do not keep corners apart while welding.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices |
                aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw std::runtime_error(path + ": cannot read mesh (" + std::string(importer.GetErrorString()) + ")");
  TriangleMesh mesh;
  add_node(scene, scene->mRootNode, aiMatrix4x4(), &mesh);
  if (mesh.uv.size() != mesh.vertices.size()) mesh.uv.clear();
  compute_vertex_normals(&mesh);
  return mesh;
}

void write_mesh_ply(const std::string& path, const TriangleMesh& mesh) {
  write_file_atomically(path, [&](std::ostream& os) {
    os << "ply\nformat binary_little_endian 1.0\ncomment vslsph render mesh (metres, Y up)\n"
       << "element vertex " << mesh.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
       << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const Vec3f& v : mesh.vertices) os.write(reinterpret_cast<const char*>(v.data()), 3 * sizeof(float));
    for (const auto& t : mesh.triangles) {
      const unsigned char n = 3;
      os.write(reinterpret_cast<const char*>(&n), 1);
      const std::int32_t idx[3] = {std::int32_t(t[0]), std::int32_t(t[1]), std::int32_t(t[2])};
      os.write(reinterpret_cast<const char*>(idx), sizeof idx);
    }
  });
}

Image load_texture(const std::string& path) {
  const Image8 raw = read_png(path);  // stbi_load reads PNG, JPEG, BMP, TGA, ...
  Image img(raw.width, raw.height);
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) img.pixels[i][c] = srgb_decode(raw.rgb[3 * i + c] / 255.0f);
  return img;
}

}  // namespace vslsph::render
