#include "sim/io/vdb_header_check.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace vslsph {
namespace {

class Walker {
 public:
  Walker(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    std::error_code ec;
    size_ = std::filesystem::file_size(path, ec);
    if (ec || !in_) size_ = 0;
  }
  std::uint64_t size() const { return size_; }
  std::uint64_t left() { return size_ - std::uint64_t(in_.tellg()); }
  [[noreturn]] void corrupt(const std::string& what) {
    throw std::runtime_error(path_ + ": corrupt VDB file: " + what + " (the file holds " + std::to_string(size_) +
                             " bytes)");
  }
  template <typename T>
  T get(const char* what) {
    T v{};
    if (left() < sizeof v) corrupt(std::string("truncated in ") + what);
    in_.read(reinterpret_cast<char*>(&v), sizeof v);
    return v;
  }
  void skip(std::uint64_t n, const char* what) {
    if (n > left()) corrupt(std::string(what) + " of " + std::to_string(n) + " bytes");
    in_.seekg(std::streamoff(n), std::ios::cur);
  }
  void seek(std::uint64_t pos, const char* what) {
    if (pos > size_) corrupt(std::string(what) + " at byte " + std::to_string(pos));
    in_.seekg(std::streamoff(pos));
  }
  /// A length-prefixed string (int32 length, then the bytes).
  void string(const char* what) {
    const std::int32_t n = get<std::int32_t>(what);
    if (n < 0) corrupt(std::string(what) + " of length " + std::to_string(n));
    skip(std::uint64_t(n), what);
  }
  /// A MetaMap: count, then (name, type name, int32 size + value) each.
  void meta_map(const char* what) {
    const std::int32_t count = get<std::int32_t>(what);
    if (count < 0 || std::uint64_t(count) > left() / 12)
      corrupt(std::string(what) + ": " + std::to_string(count) + " entries");
    for (std::int32_t i = 0; i < count; ++i) {
      string(what);
      string(what);
      const std::int32_t n = get<std::int32_t>(what);
      if (n < 0) corrupt(std::string(what) + ": a value of " + std::to_string(n) + " bytes");
      skip(std::uint64_t(n), what);
    }
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

}  // namespace

void check_vdb_header(const std::string& path) {
  Walker w(path);
  if (w.size() < 8) return;  // OpenVDB says "not a VDB file"
  if (w.get<std::int64_t>("the magic number") != 0x56444220) return;
  const std::uint32_t version = w.get<std::uint32_t>("the file version");
  // 222 is OpenVDB 2.0's layout (compressed node masks), the oldest this walk
  // knows; every particle file (VDB Points, OpenVDB 3 and later) is newer. An
  // older or absurd version is refused here: OpenVDB 10 read a 293-byte file
  // claiming version 0 for over 10 s (fuzz_crash_openvdb_metadata_timeout).
  if (version < 222 || version > 1000)
    w.corrupt("file format version " + std::to_string(version) + ", expected 222 (OpenVDB 2.0) or later");
  w.skip(4 + 4 + 1 + 36, "the library version and UUID");
  w.meta_map("the file's metadata");
  const std::int32_t grids = w.get<std::int32_t>("the grid count");
  if (grids < 0 || std::uint64_t(grids) > w.left() / 36 + 1) w.corrupt(std::to_string(grids) + " grids announced");
  std::uint64_t grid_pos[64];
  const std::int32_t walked = grids < 64 ? grids : 64;
  for (std::int32_t g = 0; g < grids; ++g) {
    w.string("a grid name");
    w.string("a grid type");
    w.string("a grid's instance parent");
    const auto pos = w.get<std::int64_t>("a grid position");
    const auto block = w.get<std::int64_t>("a grid's block position");
    const auto end = w.get<std::int64_t>("a grid's end position");
    if (pos < 0 || block < pos || end < block || std::uint64_t(end) > w.size())
      w.corrupt("grid " + std::to_string(g) + " spans bytes " + std::to_string(pos) + " to " + std::to_string(end));
    if (g < walked) grid_pos[g] = std::uint64_t(pos);
    w.seek(std::uint64_t(end), "the next grid descriptor");  // each grid's data follows its descriptor
  }
  for (std::int32_t g = 0; g < walked; ++g) {  // each grid: compression flags, then its metadata
    w.seek(grid_pos[g], "a grid");
    w.skip(4, "a grid's compression flags");
    w.meta_map("a grid's metadata");
  }
}

}  // namespace vslsph
