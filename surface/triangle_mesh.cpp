#include "surface/triangle_mesh.h"

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/io/atomic_file.h"
#include "sim/io/byte_order.h"
#include "sim/mesh/ply_reader.h"

namespace vslsph {

static_assert(sizeof(float) == 4 && sizeof(std::int32_t) == 4, "PLY float/int are 4 bytes");

void write_mesh_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<std::string>& comments) {
  for (const std::string& c : comments)
    if (c.find('\n') != std::string::npos) throw std::invalid_argument(path + ": a PLY comment with a newline");
  if (!host_little_endian()) throw std::runtime_error(path + ": PLY writer supports little-endian hosts only");
  const std::int32_t nv = std::int32_t(mesh.vertices.size());
  for (const auto& f : mesh.faces)
    for (std::int32_t i : f)
      if (i < 0 || i >= nv) throw std::runtime_error(path + ": face index out of range (internal error)");
  write_file_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment vslsph fluid surface, metres, Y up\n";
    for (const std::string& c : comments) out << "comment " << c << "\n";
    out << "element vertex " << mesh.vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "element face " << mesh.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    out.write(reinterpret_cast<const char*>(mesh.vertices.data()),
              std::streamsize(mesh.vertices.size() * sizeof(mesh.vertices[0])));
    // One record per face: count byte 3, then three int32 indices (13 bytes).
    std::vector<char> buffer(mesh.faces.size() * 13);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      buffer[13 * f] = 3;
      std::memcpy(&buffer[13 * f + 1], mesh.faces[f].data(), 12);
    }
    out.write(buffer.data(), std::streamsize(buffer.size()));
  });
}

TriangleMesh read_mesh_ply(const std::string& path) {
  const FileMesh ply = read_ply_mesh(path);  // checks counts against the file and indices against the vertices
  if (ply.vertices.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::runtime_error(path + ": more than 2^31-1 vertices");
  TriangleMesh mesh;
  mesh.vertices.reserve(ply.vertices.size());
  for (const auto& v : ply.vertices) mesh.vertices.push_back({float(v[0]), float(v[1]), float(v[2])});
  mesh.faces.reserve(ply.triangles.size());
  for (const auto& t : ply.triangles) mesh.faces.push_back({std::int32_t(t[0]), std::int32_t(t[1]), std::int32_t(t[2])});
  return mesh;
}

std::string read_ply_comment(const std::string& path, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  const std::string prefix = "comment " + key + " ";
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    if (line == "end_header") break;
    if (line.compare(0, prefix.size(), prefix) == 0) return line.substr(prefix.size());
  }
  return "";
}

double mesh_signed_volume(const TriangleMesh& mesh) {
  double six_v = 0;
  for (const auto& f : mesh.faces) {
    const auto& a = mesh.vertices[std::size_t(f[0])];
    const auto& b = mesh.vertices[std::size_t(f[1])];
    const auto& c = mesh.vertices[std::size_t(f[2])];
    // a . (b x c)
    six_v += double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
             double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
             double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0]);
  }
  return six_v / 6;
}

}  // namespace vslsph
