#pragma once
// The host's byte order, for the binary file formats (PLY) that name theirs.

#include <cstdint>
#include <cstring>

namespace vslsph {

/// True on a little-endian host.
inline bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace vslsph
