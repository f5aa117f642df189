#include "sim/mesh/ply_reader.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "sim/io/byte_order.h"

namespace vslsph {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, None };

Type type_of(const std::string& t) {
  if (t == "char" || t == "int8") return Type::Int8;
  if (t == "uchar" || t == "uint8") return Type::UInt8;
  if (t == "short" || t == "int16") return Type::Int16;
  if (t == "ushort" || t == "uint16") return Type::UInt16;
  if (t == "int" || t == "int32") return Type::Int32;
  if (t == "uint" || t == "uint32") return Type::UInt32;
  if (t == "float" || t == "float32") return Type::Float32;
  if (t == "double" || t == "float64") return Type::Float64;
  return Type::None;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
    case Type::None: break;
  }
  return 0;
}

bool is_integer(Type t) { return t != Type::Float32 && t != Type::Float64; }

struct Property {
  std::string name;
  Type type = Type::None;        ///< the value's (a list's items') type
  Type count_type = Type::None;  ///< a list's count type; None for a scalar
};

struct Element {
  std::string name;
  std::uint64_t rows = 0;
  std::vector<Property> properties;
};

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

/// Reads values in sequence from the data part of the file, ascii or binary.
class Cursor {
 public:
  Cursor(std::string_view data, bool ascii, bool swap) : data_(data), ascii_(ascii), swap_(swap) {}

  std::size_t left() const { return data_.size() - at_; }

  /// The next value of type `t`; `where` names it in errors.
  double next(Type t, const char* where_element, std::uint64_t row, const std::string& property) {
    return ascii_ ? next_ascii(t, where_element, row, property) : next_binary(t, where_element, row, property);
  }

 private:
  [[noreturn]] void truncated(const char* element, std::uint64_t row, const std::string& property) const {
    fail("truncated: the data ends in element \"" + std::string(element) + "\" row " + std::to_string(row) +
         ", property \"" + property + "\"");
  }

  double next_binary(Type t, const char* element, std::uint64_t row, const std::string& property) {
    const std::size_t n = size_of(t);
    if (left() < n) truncated(element, row, property);
    unsigned char b[8];
    for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(data_[at_ + (swap_ ? n - 1 - i : i)]);
    at_ += n;
    auto as = [&](auto v) {
      std::memcpy(&v, b, sizeof v);
      return double(v);
    };
    switch (t) {
      case Type::Int8: return as(std::int8_t{});
      case Type::UInt8: return as(std::uint8_t{});
      case Type::Int16: return as(std::int16_t{});
      case Type::UInt16: return as(std::uint16_t{});
      case Type::Int32: return as(std::int32_t{});
      case Type::UInt32: return as(std::uint32_t{});
      case Type::Float32: return as(float{});
      case Type::Float64: return as(double{});
      case Type::None: break;
    }
    return 0;
  }

  double next_ascii(Type t, const char* element, std::uint64_t row, const std::string& property) {
    auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; };
    while (at_ < data_.size() && space(data_[at_])) ++at_;
    if (at_ == data_.size()) truncated(element, row, property);
    std::size_t end = at_;
    while (end < data_.size() && !space(data_[end])) ++end;
    const char* first = data_.data() + at_;
    const char* last = data_.data() + end;
    const std::string token(first, last);
    at_ = end;
    if (*first == '+') ++first;
    double v = 0;
    std::from_chars_result r{};
    if (is_integer(t)) {
      long long i = 0;
      r = std::from_chars(first, last, i);
      v = double(i);
    } else {
      r = std::from_chars(first, last, v);
    }
    if (r.ec != std::errc() || r.ptr != last || first == last)
      fail("element \"" + std::string(element) + "\" row " + std::to_string(row) + ", property \"" + property +
           "\": expected " + (is_integer(t) ? "an integer" : "a number") + ", got \"" + token.substr(0, 40) + "\"");
    return v;
  }

  std::string_view data_;
  std::size_t at_ = 0;
  bool ascii_, swap_;
};

}  // namespace

bool looks_like_ply(std::string_view bytes) {
  return bytes.size() >= 4 && bytes.substr(0, 3) == "ply" && (bytes[3] == '\n' || bytes[3] == '\r');
}

FileMesh parse_ply_mesh(std::string_view bytes) {
  if (!looks_like_ply(bytes)) fail("not a PLY file (its first line is not \"ply\")");
  // Header: lines up to "end_header".
  std::size_t at = 0;
  std::string format;
  std::vector<Element> elements;
  bool ended = false;
  for (int number = 1; at < bytes.size(); ++number) {
    std::size_t eol = bytes.find('\n', at);
    if (eol == std::string_view::npos) break;
    std::string line(bytes.substr(at, eol - at));
    at = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) continue;  // "ply"
    std::istringstream words(line);
    std::string key;
    words >> key;
    auto bad = [&](const std::string& what) { fail("header line " + std::to_string(number) + " \"" + line.substr(0, 80) + "\": " + what); };
    if (key == "end_header") {
      ended = true;
      break;
    } else if (key.empty() || key == "comment" || key == "obj_info") {
      continue;
    } else if (key == "format") {
      std::string version;
      words >> format >> version;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        bad("expected format ascii, binary_little_endian or binary_big_endian");
    } else if (key == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      std::uint64_t rows = 0;
      const auto r = std::from_chars(count.data(), count.data() + count.size(), rows);
      if (e.name.empty() || count.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
        bad("expected \"element NAME COUNT\" with a count from 0 to 2^64-1");
      e.rows = rows;
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) bad("a property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.count_type = type_of(count_type);
        p.type = type_of(item_type);
        if (p.count_type == Type::None || !is_integer(p.count_type) || p.type == Type::None)
          bad("expected \"property list COUNT_TYPE ITEM_TYPE NAME\" with an integer count type");
      } else {
        words >> p.name;
        p.type = type_of(type);
        if (p.type == Type::None) bad("unknown property type \"" + type + "\"");
      }
      if (p.name.empty()) bad("the property has no name");
      elements.back().properties.push_back(std::move(p));
    } else {
      bad("unknown header keyword \"" + key + "\"");
    }
  }
  if (!ended) fail("truncated or corrupt: the header has no end_header line");
  if (format.empty()) fail("the header has no format line");
  const bool ascii = format == "ascii";
  const bool swap = !ascii && ((format == "binary_little_endian") != host_little_endian());

  // Which element holds what, and the least bytes each needs (ascii: a digit
  // and a separator per value; lists count their count alone).
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int axis_property[3] = {-1, -1, -1};
  int index_property = -1;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !vertex) {
      vertex = &e;
      for (std::size_t k = 0; k < e.properties.size(); ++k)
        for (int d = 0; d < 3; ++d)
          if (e.properties[k].name == std::string(1, char('x' + d)) && e.properties[k].count_type == Type::None &&
              axis_property[d] < 0)
            axis_property[d] = int(k);
    } else if (e.name == "face" && !face) {
      face = &e;
      for (std::size_t k = 0; k < e.properties.size(); ++k)
        if ((e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index") &&
            e.properties[k].count_type != Type::None && is_integer(e.properties[k].type) && index_property < 0)
          index_property = int(k);
    }
  }
  if (!vertex) fail("the header has no \"element vertex\"");
  if (axis_property[0] < 0 || axis_property[1] < 0 || axis_property[2] < 0)
    fail("element vertex has no scalar properties x, y and z");
  if (!face) fail("the header has no \"element face\" (a point cloud, not a mesh)");
  if (index_property < 0) fail("element face has no integer list property vertex_indices (or vertex_index)");
  if (vertex->rows > std::numeric_limits<std::uint32_t>::max())
    fail("element vertex announces " + std::to_string(vertex->rows) + " vertices, more than 2^32-1");

  Cursor data(bytes.substr(at), ascii, swap);
  for (const Element& e : elements) {
    std::uint64_t least_row = 0;
    for (const Property& p : e.properties) least_row += ascii ? 2 : size_of(p.count_type != Type::None ? p.count_type : p.type);
    if (e.rows > 0 && least_row > 0 && e.rows > (data.left() + 1) / least_row)
      fail("truncated or corrupt: element \"" + e.name + "\" announces " + std::to_string(e.rows) +
           " rows, which need at least " + std::to_string(least_row) + " bytes each; " +
           std::to_string(data.left()) + " bytes are left");
  }

  FileMesh mesh;
  mesh.vertices.reserve(std::size_t(vertex->rows));
  mesh.triangles.reserve(std::size_t(face->rows));  // both bounded by the file's size (checked above)
  for (const Element& e : elements) {
    if (e.properties.empty()) continue;  // rows of nothing take no bytes
    const bool is_vertex = &e == vertex, is_face = &e == face;
    for (std::uint64_t row = 0; row < e.rows; ++row) {
      std::array<double, 3> x{};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (p.count_type == Type::None) {
          const double v = data.next(p.type, e.name.c_str(), row, p.name);
          if (is_vertex)
            for (int d = 0; d < 3; ++d)
              if (axis_property[d] == int(k)) x[std::size_t(d)] = v;
          continue;
        }
        const double count = data.next(p.count_type, e.name.c_str(), row, p.name);
        const std::size_t item = ascii ? 2 : size_of(p.type);
        if (count < 0 || count > double(data.left() + 1) / double(item))
          fail("truncated or corrupt: element \"" + e.name + "\" row " + std::to_string(row) + " has a list \"" +
               p.name + "\" of " + std::to_string(static_cast<long long>(count)) + " items; " +
               std::to_string(data.left()) + " bytes are left");
        const std::uint64_t n = std::uint64_t(count);
        const bool indices = is_face && int(k) == index_property;
        std::uint32_t first = 0, previous = 0;
        for (std::uint64_t j = 0; j < n; ++j) {
          const double v = data.next(p.type, e.name.c_str(), row, p.name);
          if (!indices) continue;
          if (v < 0 || v >= double(vertex->rows))
            fail("corrupt: face " + std::to_string(row) + " names vertex " + std::to_string(static_cast<long long>(v)) +
                 " of " + std::to_string(vertex->rows));
          const std::uint32_t i = std::uint32_t(v);
          if (j == 0) first = i;
          if (j >= 2) mesh.triangles.push_back({first, previous, i});
          previous = i;
        }
      }
      if (is_vertex) {
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
          fail("vertex " + std::to_string(row) + " is not finite");
        mesh.vertices.push_back(x);
      }
    }
  }
  return mesh;
}

FileMesh read_ply_mesh(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path + ": cannot open the file");
  std::string bytes(std::size_t(in.tellg()), '\0');  // the file's own size
  in.seekg(0);
  if (!in.read(bytes.data(), std::streamsize(bytes.size()))) fail(path + ": cannot read the file");
  try {
    return parse_ply_mesh(bytes);
  } catch (const std::runtime_error& e) {
    fail(path + ": " + e.what());
  }
}

}  // namespace vslsph
