#pragma once
// Checks the parts of a .vdb file that OpenVDB 10 sizes its allocations from
// before it reads them (io::Archive's format, file versions 222 and later):
// the file-level metadata, the grid descriptors and each grid's metadata.
// Every count and length must fit in the bytes the file holds. OpenVDB itself
// trusts them: a 2.9 KB particle file with one corrupt metadata length made it
// allocate and copy 2.2 GB for 15 s (found by fuzz/particle_vdb_fuzzer.cpp).
// No OpenVDB include: a walk over the bytes.

#include <string>

namespace vslsph {

/// Throws std::runtime_error "PATH: corrupt VDB file: ..." if a length or count
/// in those parts exceeds the file. Files that do not start with the VDB magic
/// number, or of other versions, are left to OpenVDB's own checks.
void check_vdb_header(const std::string& path);

}  // namespace vslsph
