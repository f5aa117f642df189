#include "surface/triangle_mesh.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/io/atomic_file.h"

namespace vslsph {

static_assert(sizeof(float) == 4 && sizeof(std::int32_t) == 4, "PLY float/int are 4 bytes");

namespace {

bool little_endian_host() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

void write_mesh_ply(const std::string& path, const TriangleMesh& mesh) {
  if (!little_endian_host()) throw std::runtime_error(path + ": PLY writer supports little-endian hosts only");
  const std::int32_t nv = std::int32_t(mesh.vertices.size());
  for (const auto& f : mesh.faces)
    for (std::int32_t i : f)
      if (i < 0 || i >= nv) throw std::runtime_error(path + ": face index out of range (internal error)");
  write_file_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment vslsph fluid surface, metres, Y up\n"
        << "element vertex " << mesh.vertices.size()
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the mesh file");
  auto fail = [&](const std::string& what) -> void { throw std::runtime_error(path + ": " + what); };
  std::string line;
  std::getline(in, line);
  if (line != "ply") fail("not a PLY file");
  std::size_t nv = 0, nf = 0;
  std::vector<std::string> vertex_props;
  std::string current, face_prop;
  while (std::getline(in, line)) {
    if (line == "end_header") break;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string fmt;
      words >> fmt;
      if (fmt != "binary_little_endian") fail("expected format binary_little_endian, got " + fmt);
    } else if (key == "element") {
      std::size_t count = 0;
      words >> current >> count;
      if (current == "vertex") nv = count;
      else if (current == "face") nf = count;
      else fail("unexpected element \"" + current + "\"");
    } else if (key == "property") {
      std::string type, name;
      words >> type;
      if (current == "vertex") {
        words >> name;
        if (type != "float") fail("vertex property " + name + ": expected float, got " + type);
        vertex_props.push_back(name);
      } else {
        face_prop = line;
      }
    }
  }
  if (line != "end_header") fail("no end_header");
  if (vertex_props != std::vector<std::string>{"x", "y", "z"}) fail("expected vertex properties x y z");
  if (nf && face_prop != "property list uchar int vertex_indices")
    fail("expected \"property list uchar int vertex_indices\", got \"" + face_prop + "\"");
  TriangleMesh mesh;
  mesh.vertices.resize(nv);
  in.read(reinterpret_cast<char*>(mesh.vertices.data()), std::streamsize(nv * 12));
  mesh.faces.resize(nf);
  for (std::size_t f = 0; f < nf && in; ++f) {
    unsigned char count = 0;
    in.read(reinterpret_cast<char*>(&count), 1);
    if (count != 3) fail("face " + std::to_string(f) + " has " + std::to_string(count) + " corners, expected 3");
    in.read(reinterpret_cast<char*>(mesh.faces[f].data()), 12);
  }
  if (!in) fail("truncated file");
  for (const auto& face : mesh.faces)
    for (std::int32_t i : face)
      if (i < 0 || std::size_t(i) >= nv) fail("face index out of range");
  return mesh;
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
