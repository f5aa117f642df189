#include "sim/mesh/off_reader.h"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vslsph {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

/// The file's lines without comments, split into words, with their line numbers.
class Lines {
 public:
  explicit Lines(std::string_view bytes) : bytes_(bytes) {}

  /// The next line that holds a word; false at the end.
  bool next(std::vector<std::string_view>* words) {
    while (at_ < bytes_.size()) {
      std::size_t eol = bytes_.find('\n', at_);
      if (eol == std::string_view::npos) eol = bytes_.size();
      std::string_view line = bytes_.substr(at_, eol - at_);
      at_ = eol + 1;
      ++number_;
      if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
      words->clear();
      std::size_t i = 0;
      auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
      while (i < line.size()) {
        while (i < line.size() && space(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !space(line[i])) ++i;
        if (i > start) words->push_back(line.substr(start, i - start));
      }
      if (!words->empty()) return true;
    }
    return false;
  }
  int number() const { return number_; }
  std::size_t left() const { return at_ < bytes_.size() ? bytes_.size() - at_ : 0; }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
  int number_ = 0;
};

template <typename T>
T parse(std::string_view word, const Lines& lines, const char* what) {
  T v{};
  const char* first = word.data() + (!word.empty() && word[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(first, word.data() + word.size(), v);
  if (r.ec != std::errc() || r.ptr != word.data() + word.size() || first == word.data() + word.size())
    fail("line " + std::to_string(lines.number()) + ": expected " + what + ", got \"" +
         std::string(word.substr(0, 40)) + "\"");
  return v;
}

bool is_header(std::string_view w) { return w == "OFF" || w == "COFF" || w == "NOFF" || w == "CNOFF"; }

}  // namespace

bool looks_like_off(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t')) ++i;
  std::size_t end = i;
  while (end < bytes.size() && bytes[end] >= 'A' && bytes[end] <= 'Z') ++end;
  return is_header(bytes.substr(i, end - i));
}

FileMesh parse_off_mesh(std::string_view bytes) {
  Lines lines(bytes);
  std::vector<std::string_view> w;
  if (!lines.next(&w) || !is_header(w[0])) fail("not an OFF file (its first line is not OFF, COFF, NOFF or CNOFF)");
  if (w.size() == 1 && !lines.next(&w)) fail("truncated: no \"vertices faces edges\" counts line");
  const std::size_t first = w.size() > 1 && is_header(w[0]) ? 1 : 0;  // counts on the header line
  if (w.size() < first + 2) fail("line " + std::to_string(lines.number()) + ": expected \"vertices faces edges\" counts");
  const auto nv = parse<std::uint64_t>(w[first], lines, "a vertex count");
  const auto nf = parse<std::uint64_t>(w[first + 1], lines, "a face count");
  if (nv > 0xffffffffull) fail("the counts announce " + std::to_string(nv) + " vertices, more than 2^32-1");
  // Each vertex takes at least 6 bytes ("0 0 0\n"), each face 8 ("3 0 1 2\n" less one digit).
  if (nv > lines.left() / 6 + 1 || nf > lines.left() / 7 + 1)
    fail("truncated or corrupt: the counts announce " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
         " faces; " + std::to_string(lines.left()) + " bytes are left");
  FileMesh mesh;
  mesh.vertices.reserve(std::size_t(nv));
  for (std::uint64_t v = 0; v < nv; ++v) {
    if (!lines.next(&w)) fail("truncated: the file ends at vertex " + std::to_string(v) + " of " + std::to_string(nv));
    if (w.size() < 3) fail("line " + std::to_string(lines.number()) + ": vertex " + std::to_string(v) + " has fewer than 3 numbers");
    std::array<double, 3> x{};
    for (int d = 0; d < 3; ++d) x[std::size_t(d)] = parse<double>(w[std::size_t(d)], lines, "a number");
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      fail("line " + std::to_string(lines.number()) + ": vertex " + std::to_string(v) + " is not finite");
    mesh.vertices.push_back(x);
  }
  mesh.triangles.reserve(std::size_t(nf));
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!lines.next(&w)) fail("truncated: the file ends at face " + std::to_string(f) + " of " + std::to_string(nf));
    const auto n = parse<std::uint64_t>(w[0], lines, "a corner count");
    if (n + 1 > w.size())
      fail("line " + std::to_string(lines.number()) + ": face " + std::to_string(f) + " announces " + std::to_string(n) +
           " corners and lists " + std::to_string(w.size() - 1) + " numbers");
    std::uint32_t first_index = 0, previous = 0;
    for (std::uint64_t k = 0; k < n; ++k) {
      const auto i = parse<std::uint64_t>(w[std::size_t(k + 1)], lines, "a vertex index");
      if (i >= nv)
        fail("line " + std::to_string(lines.number()) + ": face " + std::to_string(f) + " names vertex " +
             std::to_string(i) + " of " + std::to_string(nv));
      if (k == 0) first_index = std::uint32_t(i);
      if (k >= 2) mesh.triangles.push_back({first_index, previous, std::uint32_t(i)});
      previous = std::uint32_t(i);
    }
  }
  return mesh;
}

}  // namespace vslsph
