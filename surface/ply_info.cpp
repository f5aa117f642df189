// PLY files for `vslsph info`: header elements and properties, and the
// bounds of the vertex positions (ascii, binary little- or big-endian).
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/io/byte_order.h"
#include "surface/file_info.h"

namespace vslsph {
namespace {

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double decode(const unsigned char* bytes, const std::string& t, bool swap) {
  unsigned char b[8];
  const int n = type_size(t);
  for (int i = 0; i < n; ++i) b[i] = swap ? bytes[n - 1 - i] : bytes[i];
  auto as = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return double(v);
  };
  if (t == "char" || t == "int8") return as(std::int8_t{});
  if (t == "uchar" || t == "uint8") return as(std::uint8_t{});
  if (t == "short" || t == "int16") return as(std::int16_t{});
  if (t == "ushort" || t == "uint16") return as(std::uint16_t{});
  if (t == "int" || t == "int32") return as(std::int32_t{});
  if (t == "uint" || t == "uint32") return as(std::uint32_t{});
  if (t == "float" || t == "float32") return as(float{});
  return as(double{});
}

struct Property {
  std::string name, type, count_type;  // count_type non-empty: a list
};

}  // namespace

FileInfo inspect_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  auto fail = [&](const std::string& what) { throw std::runtime_error(path + ": " + what); };
  FileInfo info;
  info.path = path;
  info.format = "ply";
  info.bytes = std::filesystem::file_size(path);
  std::string line;
  std::getline(in, line);
  if (line != "ply") fail("not a PLY file (no \"ply\" magic line)");
  std::vector<std::vector<Property>> props;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") break;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      words >> info.ply_format;
    } else if (key == "comment" || key == "obj_info") {
      info.comments.push_back(line.size() > key.size() + 1 ? line.substr(key.size() + 1) : "");
    } else if (key == "element") {
      PlyElementInfo e;
      words >> e.name >> e.count;
      info.elements.push_back(e);
      props.emplace_back();
    } else if (key == "property") {
      if (info.elements.empty()) fail("property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        words >> p.count_type >> p.type >> p.name;
        info.elements.back().properties.push_back("list " + p.count_type + " " + p.type + " " + p.name);
      } else {
        p.type = type;
        words >> p.name;
        info.elements.back().properties.push_back(type + " " + p.name);
      }
      if (type_size(p.type) == 0 || (!p.count_type.empty() && type_size(p.count_type) == 0))
        fail("unknown property type in \"" + line + "\"");
      props.back().push_back(p);
    }
  }
  if (line != "end_header") fail("no end_header line");
  const bool ascii = info.ply_format == "ascii";
  const bool binary = info.ply_format == "binary_little_endian" || info.ply_format == "binary_big_endian";
  if (!ascii && !binary) fail("unknown format \"" + info.ply_format + "\"");
  const bool swap = binary && ((info.ply_format == "binary_little_endian") != host_little_endian());

  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t e = 0; e < info.elements.size(); ++e) {
    const bool vertex = info.elements[e].name == "vertex";
    int axis_of[64];
    for (std::size_t k = 0; k < props[e].size() && k < 64; ++k) {
      const std::string& n = props[e][k].name;
      axis_of[k] = vertex && props[e][k].count_type.empty() ? (n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1) : -1;
    }
    for (std::uint64_t i = 0; i < info.elements[e].count; ++i) {
      for (std::size_t k = 0; k < props[e].size(); ++k) {
        const Property& p = props[e][k];
        auto read_value = [&](const std::string& type) {
          if (ascii) {
            double v;
            if (!(in >> v)) fail("truncated ascii data in element " + info.elements[e].name);
            return v;
          }
          unsigned char b[8];
          if (!in.read(reinterpret_cast<char*>(b), type_size(type)))
            fail("truncated binary data in element " + info.elements[e].name);
          return decode(b, type, swap);
        };
        if (!p.count_type.empty()) {
          const double count = read_value(p.count_type);
          for (long j = 0; j < long(count); ++j) read_value(p.type);
          continue;
        }
        const double v = read_value(p.type);
        const int axis = k < 64 ? axis_of[k] : -1;
        if (axis >= 0) {
          lo[axis] = std::min(lo[axis], v);
          hi[axis] = std::max(hi[axis], v);
          info.has_bounds = true;
        }
      }
    }
    if (vertex && info.has_bounds) break;  // bounds known; later elements need not be read
  }
  info.bounds_min = lo;
  info.bounds_max = hi;
  return info;
}

}  // namespace vslsph
