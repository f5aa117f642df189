#include "surface/spray_points.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/io/atomic_file.h"
#include "sim/io/byte_order.h"

namespace vslsph {
namespace {

constexpr const char* kProperties[] = {"x", "y", "z", "pscale", "vx", "vy", "vz"};
constexpr std::size_t kFloatsPerPoint = 7;

}  // namespace

void write_spray_ply(const std::string& path, const SprayPoints& spray) {
  if (!host_little_endian()) throw std::runtime_error(path + ": PLY writer supports little-endian hosts only");
  const std::size_t n = spray.size();
  if (spray.radius.size() != n || spray.velocity.size() != n)
    throw std::runtime_error(path + ": spray points with mismatched attribute sizes (internal error)");
  std::vector<float> record(n * kFloatsPerPoint);
  for (std::size_t i = 0; i < n; ++i) {
    float* r = &record[i * kFloatsPerPoint];
    std::memcpy(r, spray.position[i].data(), 12);
    r[3] = spray.radius[i];
    std::memcpy(r + 4, spray.velocity[i].data(), 12);
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment vslsph spray points, metres, m/s, Y up\n"
        << "element vertex " << n << "\n";
    for (const char* p : kProperties) out << "property float " << p << "\n";
    out << "end_header\n";
    out.write(reinterpret_cast<const char*>(record.data()), std::streamsize(record.size() * sizeof(float)));
  });
}

SprayPoints read_spray_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the spray file");
  auto fail = [&](const std::string& what) { throw std::runtime_error(path + ": " + what); };
  std::string line;
  std::getline(in, line);
  if (line != "ply") fail("not a PLY file");
  std::size_t n = 0;
  bool have_vertex = false;
  std::vector<std::string> props;
  while (std::getline(in, line)) {
    if (line == "end_header") break;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian") fail("expected format binary_little_endian, got " + format);
    } else if (key == "element") {
      std::string name;
      words >> name >> n;
      if (name != "vertex" || have_vertex || !words) fail("expected one element vertex, got \"" + line + "\"");
      have_vertex = true;
    } else if (key == "property") {
      std::string type, name;
      words >> type >> name;
      if (type != "float") fail("property " + name + ": expected float, got " + type);
      props.push_back(name);
    }
  }
  if (line != "end_header") fail("no end_header");
  if (props != std::vector<std::string>(std::begin(kProperties), std::end(kProperties)))
    fail("expected vertex properties x y z pscale vx vy vz");
  // The count must fit in what is left of the file before anything is allocated from it.
  const auto data_begin = in.tellg();
  in.seekg(0, std::ios::end);
  const auto bytes_left = std::size_t(in.tellg() - data_begin);
  in.seekg(data_begin);
  if (n > bytes_left / (kFloatsPerPoint * sizeof(float)) || bytes_left != n * kFloatsPerPoint * sizeof(float))
    fail("holds " + std::to_string(bytes_left) + " data bytes, expected " + std::to_string(n) + " points of " +
         std::to_string(kFloatsPerPoint * sizeof(float)) + " bytes");
  std::vector<float> record(n * kFloatsPerPoint);
  in.read(reinterpret_cast<char*>(record.data()), std::streamsize(record.size() * sizeof(float)));
  if (!in) fail("truncated file");
  SprayPoints spray;
  spray.position.resize(n);
  spray.radius.resize(n);
  spray.velocity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float* r = &record[i * kFloatsPerPoint];
    for (std::size_t k = 0; k < kFloatsPerPoint; ++k)
      if (!std::isfinite(r[k])) fail("point " + std::to_string(i) + " has a non-finite value");
    if (!(r[3] > 0)) fail("point " + std::to_string(i) + " has radius " + std::to_string(r[3]) + ", expected > 0");
    std::memcpy(spray.position[i].data(), r, 12);
    spray.radius[i] = r[3];
    std::memcpy(spray.velocity[i].data(), r + 4, 12);
  }
  return spray;
}

}  // namespace vslsph
