#pragma once
// Solver state in checkpoints: a std::vector of trivially copyable values as
// a 64-bit count followed by the raw elements (host byte order: checkpoints
// resume a run on the machine kind that wrote them, they are not an exchange format).
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace vslsph {

template <typename T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::uint64_t n = v.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(n * sizeof(T)));
}

/// Throws std::runtime_error naming `what` on a corrupt or truncated stream.
template <typename T>
void read_vector(std::istream& in, std::vector<T>* v, const std::string& what) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || n > (std::uint64_t(1) << 34)) throw std::runtime_error(what + " checkpoint state is corrupt");
  v->resize(n);
  in.read(reinterpret_cast<char*>(v->data()), std::streamsize(n * sizeof(T)));
  if (!in) throw std::runtime_error(what + " checkpoint state is truncated");
}

}  // namespace vslsph
