#pragma once
// Writes a .vdb file through a stream we own. openvdb::io::File::write opens
// its own std::ofstream and never looks at its state, so a write that fails
// part-way (a full disk, a file-size limit) left a truncated file that was then
// renamed into place as a finished frame. Writing the same seekable archive
// through write_file_atomically's stream lets a failed write throw instead.

#include <openvdb/io/Archive.h>

#include <cstdint>
#include <ostream>

namespace vslsph {

/// The bytes openvdb::io::File::write produces (seekable, with grid offsets),
/// written to `out`; check `out` afterwards (write_file_atomically does).
inline void write_vdb_archive(std::ostream& out, const openvdb::GridCPtrVec& grids, const openvdb::MetaMap& meta,
                              std::uint32_t compression) {
  struct SeekableArchive : openvdb::io::Archive {
    void write_to(std::ostream& os, const openvdb::GridCPtrVec& g, const openvdb::MetaMap& m) const {
      openvdb::io::Archive::write(os, g, /*seekable=*/true, m);
    }
  };
  SeekableArchive archive;
  archive.setCompression(compression);
  archive.write_to(out, grids, meta);
}

}  // namespace vslsph
