#pragma once
// Checks the counts and sizes in a .vdb file that OpenVDB 10 allocates from,
// or reads elements by, before it has read what they describe (io::Archive's
// format, file versions 222 and later): the file-level metadata, the grid
// descriptors, each grid's metadata and transform and, for VDB Points grids
// (Tree_ptdataidx32_5_4_3), the whole tree: its nodes, the leaves' attribute
// descriptors and metadata, the pages and blocks of their attribute arrays.
// OpenVDB trusts them all: a 2.9 KB particle file with one corrupt metadata
// length made it allocate and copy 2.2 GB for 15 s, a corrupt child count or
// string length made it fill gigabytes, a raw block longer than its node's
// values overran the node, an array shorter than its length was read past its
// end (found by fuzz/particle_vdb_fuzzer.cpp, by flipping bytes, and by
// review). No OpenVDB include: a walk over the bytes of the mapped file, in
// the order OpenVDB reads them, which must end where each walked grid ends.

#include <cstdint>
#include <functional>
#include <string>

namespace vslsph {

/// The bytes OpenVDB reads for a metadata value of this registered type
/// whatever its size field says (a fixed-size type's), or -1 where the size
/// field decides (strings, types OpenVDB does not know). The reader answers
/// from OpenVDB's registry, so the walk needs no OpenVDB include.
using MetadataBytes = std::function<std::int64_t(const std::string& type)>;

/// Throws std::runtime_error "PATH: corrupt VDB file: [grid 'NAME': ]WHAT (at
/// byte B of N)" where a count or size exceeds the file or disagrees with what
/// OpenVDB will read, and "PATH: WHAT" for a layout this walk does not follow
/// (no grid offsets, an instanced Points grid, an unregistered attribute type)
/// or a file it cannot map. Files that do not start with the VDB magic number
/// are left to OpenVDB's own checks, and so are map types OpenVDB does not
/// register, which it refuses before allocating.
void check_vdb_sizes(const std::string& path, const MetadataBytes& metadata_bytes);

}  // namespace vslsph
