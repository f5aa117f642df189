#include "sim/io/vdb_size_check.h"

#include <fcntl.h>
#include <cerrno>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <blosc.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace vslsph {
namespace {

// The file, mapped read-only for the walk: it visits every leaf 2n + 4 times
// (n attributes) for a few bytes each, where a stream would seek each time.
// What cannot be mapped is refused: OpenVDB would read it unchecked.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    // O_NONBLOCK: a FIFO's open would wait for a writer (no effect on a regular file).
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw std::runtime_error(path + ": cannot open the VDB file: " + std::strerror(errno));
    struct stat st {};
    std::string failure;
    if (::fstat(fd, &st) != 0) {
      failure = std::strerror(errno);
    } else if (!S_ISREG(st.st_mode)) {
      failure = "not a regular file";
    } else if (st.st_size > 0) {
      void* p = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        failure = std::string("cannot map it: ") + std::strerror(errno);
      } else {
        data_ = static_cast<const unsigned char*>(p);
        size_ = std::uint64_t(st.st_size);
      }
    }
    ::close(fd);
    if (!failure.empty()) throw std::runtime_error(path + ": cannot read the VDB file: " + failure);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<unsigned char*>(data_), std::size_t(size_));
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  const unsigned char* data() const { return data_; }
  std::uint64_t size() const { return size_; }

 private:
  const unsigned char* data_ = nullptr;
  std::uint64_t size_ = 0;
};

// io::Compression.h's flags, the grid's compression (its first field).
constexpr std::uint32_t kCompressZip = 0x1, kCompressActiveMask = 0x2, kCompressBlosc = 0x4;
// A blosc block as OpenVDB writes it (LZ4, shuffled) expands about 255-fold at
// most; one claiming 4096-fold is corrupt, not well compressed.
constexpr std::uint64_t kMaxBloscExpansion = 4096;
constexpr std::uint32_t kBloscPadBytes = 128;  // points/StreamCompression.h

/// The bytes blosc 1 reads first in a compressed block: nbytes (the data once
/// decompressed, what OpenVDB sizes its buffer from) and cbytes (the block's
/// own length, which blosc trusts while it reads the block).
struct BloscHeader {
  std::uint32_t nbytes, cbytes;
};

class Walker {
 public:
  Walker(const std::string& path, const MappedFile& file) : path_(path), data_(file.data()), size_(file.size()) {}
  std::uint64_t size() const { return size_; }
  std::uint64_t pos() const { return pos_; }
  std::uint64_t left() const { return size_ - pos_; }
  /// Names the grid being walked in the messages ("grid 'points': ...").
  void set_grid(const std::string& name) { grid_ = name.empty() ? "" : "grid '" + name + "': "; }
  [[noreturn]] void corrupt(const std::string& what) const {
    throw std::runtime_error(path_ + ": corrupt VDB file: " + grid_ + what + " (read up to byte " +
                             std::to_string(pos_) + " of " + std::to_string(size_) + ")");
  }
  /// A file OpenVDB could read but this walk does not follow.
  [[noreturn]] void refuse(const std::string& what) const { throw std::runtime_error(path_ + ": " + grid_ + what); }
  template <typename T>
  T get(const char* what) {
    if (left() < sizeof(T)) corrupt(std::string("truncated in ") + what);
    T v;
    std::memcpy(&v, data_ + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  /// The next n bytes, stepped over.
  const unsigned char* bytes(std::uint64_t n, const std::string& what) {
    if (n > left()) corrupt(what + " of " + std::to_string(n) + " bytes");
    const unsigned char* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  void skip(std::uint64_t n, const std::string& what) { bytes(n, what); }
  void seek(std::uint64_t pos, const char* what) {
    if (pos > size_) corrupt(std::string(what) + " at byte " + std::to_string(pos));
    pos_ = pos;
  }
  /// A length-prefixed string (uint32 length, then the bytes: io::readString).
  std::string string(const char* what) {
    const std::uint32_t n = get<std::uint32_t>(what);
    const unsigned char* p = bytes(n, what);
    return std::string(reinterpret_cast<const char*>(p), n);
  }
  void skip_string(const char* what) { skip(get<std::uint32_t>(what), what); }
  /// The header of a blosc block of block_bytes at `block`, whose cbytes must
  /// lie within the block.
  BloscHeader blosc_header(const unsigned char* block, std::uint64_t block_bytes, const std::string& what) const {
    if (block_bytes < 16) corrupt(what + ": a blosc block of " + std::to_string(block_bytes) + " bytes");
    BloscHeader h;
    std::memcpy(&h.nbytes, block + 4, 4);
    std::memcpy(&h.cbytes, block + 12, 4);
    if (h.cbytes > block_bytes)
      corrupt(what + ": a blosc block of " + std::to_string(block_bytes) + " bytes claims " + std::to_string(h.cbytes));
    return h;
  }
  /// A MetaMap (MetaMap::readMeta): count, then (name, type name, uint32
  /// size + value) each. A registered type of fixed size is read at its size,
  /// whatever the size field says, so the two must agree for the walk to stay
  /// where OpenVDB reads.
  void meta_map(const char* what, const MetadataBytes& fixed_bytes) {
    const std::uint32_t count = get<std::uint32_t>(what);
    if (count > left() / 12) corrupt(std::string(what) + ": " + std::to_string(count) + " entries");
    for (std::uint32_t i = 0; i < count; ++i) {
      skip_string(what);
      const std::string type = string(what);
      const std::uint32_t n = get<std::uint32_t>(what);
      const unsigned char* value = bytes(n, what);
      if (type == "__delayedload") {
        delayed_load_metadata(value, n, what);
        continue;
      }
      const std::int64_t fixed = fixed_bytes(type);
      if (fixed >= 0 && std::uint64_t(fixed) != n)
        corrupt(std::string(what) + ": a '" + type + "' value of " + std::to_string(n) + " bytes, expected " +
                std::to_string(fixed));
    }
  }

 private:
  /// io::DelayedLoadMetadata::readValue, which reads its own counts inside the
  /// n bytes of its value: a mask of count bytes and, unless the size field is
  /// 0xFFFFFFFF, count 8-byte sizes, each raw (size field 0) or blosc-compressed.
  void delayed_load_metadata(const unsigned char* value, std::uint32_t n, const char* what) {
    if (n == 0) return;
    const std::string name = std::string(what) + ": delayed-load metadata";
    std::uint64_t at = 0;
    auto field = [&]() {
      if (n - at < 4) corrupt(name + " truncated");
      std::uint32_t v;
      std::memcpy(&v, value + at, 4);
      at += 4;
      return v;
    };
    const std::uint32_t count = field();
    // One entry per leaf of the grid, and each leaf takes at least its 64-byte mask in the file:
    // OpenVDB fills count bytes (and reserves from nbytes) before it decompresses anything.
    if (count > size_ / 64) corrupt(name + " for " + std::to_string(count) + " leaves");
    for (std::uint64_t element : {1, 8}) {
      const std::uint32_t stored = field();
      if (element == 8 && stored == 0xFFFFFFFFu) break;  // no sizes stored
      const std::uint64_t raw = std::uint64_t(count) * element;
      const std::uint64_t bytes = stored > 0 ? stored : raw;
      if (bytes > n - at) corrupt(name + " of " + std::to_string(bytes) + " bytes in " + std::to_string(n - at));
      if (stored > 0) {  // OpenVDB reserves from nbytes and decompresses count elements into it
        const BloscHeader h = blosc_header(value + at, stored, name);
        const bool padded = h.nbytes == kBloscPadBytes && raw <= kBloscPadBytes;  // short data is padded to 128
        if ((h.nbytes != raw && !padded) || h.nbytes > kMaxBloscExpansion * stored)
          corrupt(name + ": a blosc block of " + std::to_string(stored) + " bytes decompressing to " +
                  std::to_string(h.nbytes) + ", expected " + std::to_string(raw));
      }
      at += bytes;
    }
  }

  std::string path_, grid_;
  const unsigned char* data_;
  std::uint64_t size_;
  std::uint64_t pos_ = 0;
};

/// Bytes of one stored element of an attribute array of this value type and
/// codec, for the pairs OpenVDB 10 registers (openvdb.h's AttributeTypes); 0
/// for any other, which OpenVDB refuses (LookupError) once it has read the
/// descriptor.
std::uint64_t element_bytes(const std::string& type, const std::string& codec) {
  struct Registered {
    const char *type, *codec;
    std::uint64_t bytes;
  };
  static const Registered registered[] = {
      {"float", "null", 4},     {"double", "null", 8},    {"float", "trnc", 2},      {"float", "ufxpt8", 1},
      {"float", "ufxpt16", 2},  {"int8", "null", 1},      {"int16", "null", 2},      {"int32", "null", 4},
      {"int64", "null", 8},     {"vec3i", "null", 12},    {"vec3s", "null", 12},     {"vec3d", "null", 24},
      {"vec3s", "trnc", 6},     {"vec3s", "fxpt8", 3},    {"vec3s", "fxpt16", 6},    {"vec3s", "ufxpt8", 3},
      {"vec3s", "ufxpt16", 6},  {"vec3s", "uvec", 2},     {"mat3s", "null", 36},     {"mat3d", "null", 72},
      {"mat4s", "null", 64},    {"mat4d", "null", 128},   {"quats", "null", 16},     {"quatd", "null", 32},
      {"uint8", "grp", 1},      {"uint32", "str", 4},     {"bool", "null", 1}};  // groups; string indices
  for (const Registered& r : registered)
    if (type == r.type && codec == r.codec) return r.bytes;
  return 0;
}

/// The tree of a VDB Points grid (Tree_ptdataidx32_5_4_3: 4-byte values,
/// nodes of 32^3 and 16^3 children, leaves of 8^3 voxels), in OpenVDB 10's
/// order: the topology (tree/RootNode.h, InternalNode.h, LeafNode.h), then
/// the leaf buffers' passes (points/PointDataGrid.h, AttributeSet.cc,
/// AttributeArray.h, StreamCompression.cc).
class PointTreeWalk {
 public:
  PointTreeWalk(Walker& w, std::uint32_t compression, const MetadataBytes& metadata_bytes)
      : w_(w), compression_(compression), metadata_bytes_(metadata_bytes) {}

  void topology() {
    w_.get<std::int32_t>("the tree's buffer count");
    w_.get<std::uint32_t>("the tree's background value");
    const auto tiles = w_.get<std::uint32_t>("the root's tile count");
    const auto children = w_.get<std::uint32_t>("the root's child count");
    constexpr std::uint64_t tile_bytes = 12 + 4 + 1;  // origin, value, active
    if (tiles > w_.left() / tile_bytes) w_.corrupt(std::to_string(tiles) + " root tiles announced");
    const unsigned char* tile = w_.bytes(tiles * tile_bytes, "the root's tiles");
    for (std::uint32_t t = 0; t < tiles; ++t, tile += tile_bytes)  // OpenVDB reads the flag as a bool
      if (tile[16] > 1) w_.corrupt("a root tile whose active flag is " + std::to_string(tile[16]));
    // Each child is 264 KB in memory, allocated before its 8 KB of masks are read.
    if (children > w_.left() / (12 + kNodeBytes[2])) w_.corrupt(std::to_string(children) + " root children announced");
    std::set<std::array<std::int32_t, 3>> origins;
    for (std::uint32_t c = 0; c < children; ++c) {
      std::array<std::int32_t, 3> o;
      for (auto& x : o) x = w_.get<std::int32_t>("a root child's origin");
      // OpenVDB would keep the last and leak the first, and read the first's buffers into other leaves.
      if (!origins.insert(o).second)
        w_.corrupt("two root children at (" + std::to_string(o[0]) + ", " + std::to_string(o[1]) + ", " +
                   std::to_string(o[2]) + ")");
      internal_node(2);
    }
  }

  /// Returns false where OpenVDB itself refuses the data before allocating
  /// from it (unknown header or serialization flags): the walk stops there.
  bool buffers() {
    const auto passes = w_.get<std::uint16_t>("the number of leaf buffer passes");
    if (leaves_ == 0) return true;  // an empty tree counts no passes (0), and each reads nothing
    // Two passes per attribute (uniform values and page sizes, then the data) and four more.
    if (passes < 4 || passes % 2 != 0) w_.corrupt(std::to_string(passes) + " leaf buffer passes");
    const std::uint32_t attributes = (passes - 4) / 2;
    w_.skip(2 * leaves_, "the leaves' voxel buffer sizes");  // pass 0
    // Pass 1: each leaf's attribute descriptor (unless the first one is shared) and its arrays' metadata.
    bool shared = false;
    std::vector<std::uint64_t> element;  // bytes per stored element, by attribute (0: not known)
    for (std::uint64_t leaf = 0; leaf < leaves_; ++leaf) {
      if (!shared) {
        const auto header = w_.get<std::uint8_t>("a leaf's attribute header");
        element = descriptor();
        // Transient attributes count in the passes but are not written: their passes read nothing.
        if (element.size() > attributes)
          w_.corrupt("a leaf has " + std::to_string(element.size()) + " attributes, the grid's passes are for " +
                     std::to_string(attributes));
        shared = header & 1;
        if (header & 2) w_.skip(w_.get<std::uint64_t>("a leaf's skipped bytes"), "a leaf's skipped bytes");
        if (header > 3) return false;
      }
      first_array_.push_back(arrays_.size());
      for (std::size_t a = 0; a < element.size(); ++a) {
        const auto bytes = w_.get<std::uint64_t>("an attribute array's size");
        const auto flags = w_.get<std::uint8_t>("an attribute array's flags");
        const auto serialization = w_.get<std::uint8_t>("an attribute array's serialization flags");
        const auto length = w_.get<std::uint32_t>("an attribute array's length");
        if (serialization >= 0x10) return false;
        const std::uint32_t stride = (serialization & 0x1) ? w_.get<std::uint32_t>("an attribute array's stride") : 1;
        if (bytes < 6) w_.corrupt("an attribute array of " + std::to_string(bytes) + " bytes, less than its header");
        if ((flags & 0x8) && stride == 0) w_.corrupt("an attribute array of constant stride 0");  // OpenVDB makes none
        // dataSize(): length x stride with a constant stride (flag 0x8), else the stride field is the total.
        const std::uint64_t elements = (flags & 0x8) ? std::uint64_t(length) * stride : stride;
        if (elements > UINT32_MAX)  // OpenVDB's 32-bit Index would wrap, and the array be shorter than its reads
          w_.corrupt("an attribute array of " + std::to_string(elements) + " elements");
        Array x{bytes - 6, bool(serialization & 0x2), bool(serialization & 0x8), 0, 0};
        // OpenVDB reads a uniform array's one element, and any other's elements, from the bytes it
        // stored, without comparing their lengths.
        x.data_bytes = x.uniform ? element[a] : elements * element[a];
        if (x.uniform ? x.bytes < x.data_bytes : (x.paged && x.bytes != x.data_bytes))
          w_.corrupt("an attribute array of " + std::to_string(elements) + " elements in " + std::to_string(x.bytes) +
                     " bytes");
        arrays_.push_back(x);
      }
    }
    std::vector<PagedStream> streams(attributes);
    for (std::uint32_t a = 0; a < attributes; ++a) page_headers(a, streams[a]);  // passes 2 .. n+1
    for (std::uint64_t leaf = 0; leaf < leaves_; ++leaf) {                                   // pass n+2: voxels
      w_.skip(64, "a leaf's value mask");
      const auto stored = w_.get<std::uint16_t>("a leaf's voxel data size");
      if (stored == 0xFFFF) {
        w_.skip(512 * 4, "a leaf's voxel data");
      } else {
        const std::string what = "a leaf's voxel data";
        // OpenVDB allocates nbytes + 16 before it compares nbytes with the 2048 it expects.
        const BloscHeader h = w_.blosc_header(w_.bytes(stored, what), stored, what);
        if (h.nbytes > 0xFFFF) w_.corrupt(what + " decompressing to " + std::to_string(h.nbytes) + " bytes");
      }
    }
    for (std::uint32_t a = 0; a < attributes; ++a) array_data(a, streams[a]);  // passes n+3 .. 2n+2
    return true;                                                               // (2n+3 reads nothing)
  }

 private:
  struct Array {
    std::uint64_t bytes;  // on disk; for a paged array, its share of its page once decompressed
    bool uniform, paged;
    std::uint32_t page;       // a paged array's page in its attribute's stream
    std::uint64_t data_bytes;  // what its elements take in memory (a uniform one's first)
  };
  struct Page {
    std::int32_t stored;  // > 0: blosc-compressed bytes; < 0: minus the raw bytes
    std::uint32_t bytes;  // once decompressed
  };
  /// compression::PagedInputStream's position: the bytes used of the page read last.
  struct PagedStream {
    std::vector<Page> pages;
    std::uint64_t used = 0, size = 0;
  };

  // The on-disk minimum of a node: its two masks (and its values' flag byte), by level.
  static constexpr std::uint64_t kNodeBytes[3] = {64, 2 * 512 + 1, 2 * 4096 + 1};

  /// Leaf `leaf`'s array of attribute a, or null for a transient attribute it did not write.
  Array* array(std::uint64_t leaf, std::uint32_t a) {
    const std::size_t i = first_array_[leaf] + a;
    const std::size_t end = leaf + 1 < first_array_.size() ? first_array_[leaf + 1] : arrays_.size();
    return i < end ? &arrays_[i] : nullptr;
  }

  void internal_node(int level) {
    const int log2dim = level == 2 ? 5 : 4;
    const std::uint32_t values = 1u << (3 * log2dim);
    const unsigned char* child_mask = w_.bytes(values / 8, "a node's child mask");
    const unsigned char* value_mask = w_.bytes(values / 8, "a node's value mask");
    const std::uint32_t children = bits_on(child_mask, values / 8), active = bits_on(value_mask, values / 8);
    node_values(values, active);
    if (children > w_.left() / kNodeBytes[level - 1])
      w_.corrupt("a node with " + std::to_string(children) + " children in " + std::to_string(w_.left()) +
                 " bytes");
    for (std::uint32_t c = 0; c < children; ++c) {
      if (level == 2) {
        internal_node(1);
      } else {
        w_.skip(64, "a leaf's value mask");
        ++leaves_;
      }
    }
  }

  static std::uint32_t bits_on(const unsigned char* mask, std::uint32_t bytes) {
    std::uint32_t n = 0;
    for (std::uint32_t i = 0; i < bytes; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, mask + i, 8);
      n += std::uint32_t(__builtin_popcountll(word));
    }
    return n;
  }

  /// An internal node's values (io::readCompressedValues, readData).
  void node_values(std::uint32_t count, std::uint32_t active) {
    const auto flag = w_.get<std::int8_t>("a node's value compression");
    if (flag == 2 || flag == 4 || flag == 5) w_.skip(flag == 5 ? 8 : 4, "a node's inactive values");
    if (flag == 3 || flag == 4 || flag == 5) w_.skip(count / 8, "a node's selection mask");
    const std::uint32_t n = ((compression_ & kCompressActiveMask) && flag != 6) ? active : count;
    const std::uint64_t bytes = std::uint64_t(n) * 4;
    if (!(compression_ & (kCompressBlosc | kCompressZip))) {
      w_.skip(bytes, "a node's values");
      return;
    }
    const auto stored = w_.get<std::int64_t>("a node's compressed values");
    if (stored == INT64_MIN) w_.corrupt("a node's values of " + std::to_string(stored) + " bytes");
    if (stored <= 0) {
      // OpenVDB 10 reads the raw bytes into the node's values before comparing their count.
      if (std::uint64_t(-stored) != bytes)
        w_.corrupt("a node's " + std::to_string(bytes) + " bytes of values stored as " + std::to_string(-stored));
      w_.skip(bytes, "a node's values");
    } else {
      // A block that does not decompress to the node's values makes OpenVDB throw inside a root
      // child's read, which leaks the child and all below it (RootNode::readTopology inserts a child
      // only after reading it): so the walk decompresses it first, as OpenVDB would.
      const std::string what = "a node's compressed values";
      const unsigned char* block = w_.bytes(std::uint64_t(stored), what);
      scratch_.resize(bytes);
      bool whole;
      if (compression_ & kCompressBlosc) {
        w_.blosc_header(block, std::uint64_t(stored), what);
        whole = blosc_decompress_ctx(block, scratch_.data(), bytes, 1) == int(bytes);
      } else {
        uLongf n = uLongf(bytes);
        whole = uncompress(scratch_.data(), &n, block, uLong(stored)) == Z_OK && n == bytes;
      }
      if (!whole) w_.corrupt(what + " of " + std::to_string(stored) + " bytes do not decompress to " + std::to_string(bytes));
    }
  }

  /// An attribute descriptor (AttributeSet::Descriptor::read); returns the
  /// bytes of an element of each attribute (element_bytes), in array order.
  std::vector<std::uint64_t> descriptor() {
    const auto count = w_.get<std::uint64_t>("an attribute descriptor");
    // Each attribute has a type and a codec name, then a name and an index: at least 20 bytes.
    if (count > w_.left() / 20) w_.corrupt(std::to_string(count) + " attributes announced");
    std::vector<std::uint64_t> element(count);
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::string type = w_.string("an attribute's type");
      const std::string codec = w_.string("an attribute's codec");
      element[i] = element_bytes(type, codec);
      if (element[i] == 0)
        w_.refuse("an attribute of type '" + type + "' with codec '" + codec + "', which OpenVDB 10 does not register");
    }
    for (std::uint64_t i = 0; i < count; ++i) {
      w_.skip_string("an attribute's name");
      // OpenVDB looks its arrays up by this index without a bounds check.
      const auto index = w_.get<std::uint64_t>("an attribute's index");
      if (index >= count) w_.corrupt("attribute index " + std::to_string(index) + " of " + std::to_string(count));
    }
    const auto groups = w_.get<std::uint64_t>("an attribute descriptor's groups");
    if (groups > w_.left() / 12) w_.corrupt(std::to_string(groups) + " point groups announced");
    for (std::uint64_t i = 0; i < groups; ++i) {
      w_.skip_string("a point group's name");
      w_.skip(8, "a point group's offset");
    }
    w_.meta_map("an attribute descriptor's metadata", metadata_bytes_);
    return element;
  }

  /// Pass 2 + a: the page headers of attribute a's paged arrays
  /// (PagedInputStream::createHandle, Page::readHeader).
  void page_headers(std::uint32_t a, PagedStream& s) {
    for (std::uint64_t leaf = 0; leaf < leaves_; ++leaf) {
      Array* found = array(leaf, a);
      if (!found || !found->paged) continue;
      Array& x = *found;
      if (s.used == s.size) {
        const auto stored = w_.get<std::int32_t>("a page's size");
        if (stored == 0 || stored == INT32_MIN) w_.corrupt("a page of " + std::to_string(stored) + " bytes");
        const std::int64_t bytes = stored > 0 ? w_.get<std::int32_t>("a page's size") : -std::int64_t(stored);
        if (bytes <= 0 || (stored > 0 && std::uint64_t(bytes) > kMaxBloscExpansion * std::uint64_t(stored)))
          w_.corrupt("a page of " + std::to_string(stored) + " bytes decompressing to " + std::to_string(bytes));
        s.pages.push_back({stored, std::uint32_t(bytes)});
        s.used = 0;
        s.size = std::uint64_t(bytes);
      }
      // OpenVDB copies each array's share out of its page without a bounds check.
      if (x.bytes > s.size - s.used)
        w_.corrupt("an attribute array of " + std::to_string(x.bytes) + " bytes in a page with " +
                   std::to_string(s.size - s.used) + " left");
      x.page = std::uint32_t(s.pages.size() - 1);
      s.used += x.bytes;
    }
    if (s.used != s.size) w_.corrupt("a page of attribute " + std::to_string(a) + " is not filled by its arrays");
  }

  /// Pass n + 3 + a: attribute a's data, array by array: a paged array's page
  /// where the page before it is used up (PagedInputStream::read), an unpaged
  /// one's block (TypedAttributeArray::readBuffers).
  void array_data(std::uint32_t a, PagedStream& s) {
    for (std::uint64_t leaf = 0; leaf < leaves_; ++leaf) {
      const Array* found = array(leaf, a);
      if (!found) continue;
      const Array& x = *found;
      if (x.paged) {
        if (s.used == s.size) {
          const Page& p = s.pages[x.page];
          const std::string what = "a page of attribute " + std::to_string(a);
          const unsigned char* block = w_.bytes(std::uint64_t(p.stored > 0 ? p.stored : -std::int64_t(p.stored)), what);
          if (p.stored > 0) {
            // OpenVDB sizes the page from nbytes, and its arrays' copies from the page's header. A page
            // under 128 bytes was padded to 128 before it was compressed (BLOSC_PAD_BYTES).
            const BloscHeader h = w_.blosc_header(block, std::uint64_t(p.stored), what);
            if (h.nbytes < p.bytes || h.nbytes > std::max<std::uint32_t>(p.bytes, kBloscPadBytes))
              w_.corrupt(what + " decompressing to " + std::to_string(h.nbytes) + " bytes, its header says " +
                         std::to_string(p.bytes));
          }
          s.used = 0;
          s.size = p.bytes;
        }
        s.used += x.bytes;
      } else {
        const std::uint8_t compressed = x.uniform ? 0 : w_.get<std::uint8_t>("an attribute array's compression");
        const std::string what = "an attribute array";
        const unsigned char* block = w_.bytes(x.bytes, what);
        if (compressed == 1) {  // OpenVDB allocates nbytes + 16, then compares nbytes with the array's size
          const BloscHeader h = w_.blosc_header(block, x.bytes, what);
          if (h.nbytes > kMaxBloscExpansion * x.bytes)
            w_.corrupt(what + " of " + std::to_string(x.bytes) + " bytes decompressing to " +
                       std::to_string(h.nbytes));
        } else if (!x.uniform && x.bytes != x.data_bytes) {
          w_.corrupt(what + " of " + std::to_string(x.data_bytes) + " bytes stored in " + std::to_string(x.bytes));
        }
      }
    }
  }

  Walker& w_;
  std::uint32_t compression_;
  const MetadataBytes& metadata_bytes_;
  std::uint64_t leaves_ = 0;
  std::vector<Array> arrays_;              // leaf by leaf, then attribute by attribute
  std::vector<std::size_t> first_array_;  // each leaf's first in arrays_
  std::vector<unsigned char> scratch_;  // a node's values, decompressed to be checked
};

/// A grid's transform (math::Transform::read): false for a map type this walk
/// does not know, which OpenVDB refuses unless it is registered.
bool transform(Walker& w) {
  for (int depth = 0;; ++depth) {
    const std::string type = w.string("the transform's map type");
    if (type == "NonlinearFrustumMap") {  // its box, taper and depth, then its linear map
      // OpenVDB reads the inner map recursively (a chain of 20000 overflowed its stack) and only ever
      // writes an AffineMap there.
      if (depth > 0) w.corrupt("a frustum map inside a frustum map");
      w.skip(48 + 8 + 8, "a frustum map");
      continue;
    }
    std::uint64_t bytes = 0;
    if (type == "AffineMap" || type == "UnitaryMap") bytes = 16 * 8;  // a 4x4 matrix
    else if (type == "ScaleMap" || type == "UniformScaleMap") bytes = 5 * 24;  // five Vec3d
    else if (type == "ScaleTranslateMap" || type == "UniformScaleTranslateMap") bytes = 6 * 24;
    else if (type == "TranslationMap") bytes = 24;
    else return false;
    w.skip(bytes, "the transform");
    return true;
  }
}

constexpr char kPointTreeType[] = "Tree_ptdataidx32_5_4_3";
constexpr std::uint32_t kFirstMultipassVersion = 224;  // OPENVDB_FILE_VERSION_MULTIPASS_IO

}  // namespace

void check_vdb_sizes(const std::string& path, const MetadataBytes& metadata_bytes) {
  const MappedFile file(path);
  Walker w(path, file);
  if (w.size() < 8) return;  // OpenVDB says "not a VDB file"
  if (w.get<std::int64_t>("the magic number") != 0x56444220) return;
  const std::uint32_t version = w.get<std::uint32_t>("the file version");
  // 222 is OpenVDB 2.0's layout (compressed node masks), the oldest this walk
  // knows; every particle file (VDB Points, OpenVDB 3 and later) is newer. An
  // older or absurd version is refused here: OpenVDB 10 read a 293-byte file
  // claiming version 0 for over 10 s (fuzz_crash_openvdb_metadata_timeout).
  if (version < 222 || version > 1000)
    w.corrupt("file format version " + std::to_string(version) + ", expected 222 (OpenVDB 2.0) or later");
  w.skip(4 + 4, "the library version");
  // Without grid offsets (what io::Stream writes) OpenVDB reads each grid where its descriptor
  // ends rather than at the descriptor's positions; the walk cannot follow a non-points grid there.
  if (w.get<std::uint8_t>("the grid offsets flag") == 0)
    w.refuse("written without grid offsets (as io::Stream writes); particle frames are read from .vdb files "
             "with them (io::File)");
  // OpenVDB reads the UUID with boost's operator>>, which skips white space: anything but the 36
  // characters it writes (hex digits, '-' at 8, 13, 18 and 23) could shift what it reads next.
  const unsigned char* uuid = w.bytes(36, "the UUID");
  for (int i = 0; i < 36; ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash ? uuid[i] != '-' : !std::isxdigit(uuid[i])) w.corrupt("a UUID that is not 36 hex digits and dashes");
  }
  w.meta_map("the file's metadata", metadata_bytes);
  const std::uint32_t grids = w.get<std::uint32_t>("the grid count");
  if (grids > w.left() / 36) w.corrupt(std::to_string(grids) + " grids announced");  // a descriptor is 36 bytes or more
  struct Grid {
    std::string name;
    std::uint64_t pos, block, end;
    bool points, instance;
  };
  std::vector<Grid> walk;
  for (std::uint32_t g = 0; g < grids; ++g) {
    const std::string name = w.string("a grid name");
    std::string type = w.string("a grid type");
    const std::string parent = w.string("a grid's instance parent");
    const auto pos = w.get<std::int64_t>("a grid position");
    const auto block = w.get<std::int64_t>("a grid's block position");
    const auto end = w.get<std::int64_t>("a grid's end position");
    const std::string half = "_HalfFloat";  // the suffix of grids saved as half floats
    if (type.size() > half.size() && type.compare(type.size() - half.size(), half.size(), half) == 0)
      type.resize(type.size() - half.size());
    const bool points = type == kPointTreeType, instance = !parent.empty();
    // An instance's tree is its parent's, whose type this walk cannot tie to it.
    if (points && instance)
      w.refuse("grid '" + name + "' is an instance of '" + parent + "': instanced VDB Points grids are not read");
    if (points && version < kFirstMultipassVersion)
      w.refuse("grid '" + name + "' is VDB Points in file format version " + std::to_string(version) +
               ", expected " + std::to_string(kFirstMultipassVersion) + " (OpenVDB 4) or later");
    // An instance has no tree of its own, and OpenVDB leaves its block position 0.
    if (pos < 0 || end < pos || std::uint64_t(end) > w.size() || (!instance && (block < pos || end < block)))
      w.corrupt("grid '" + name + "' spans bytes " + std::to_string(pos) + " to " + std::to_string(end));
    walk.push_back({name, std::uint64_t(pos), std::uint64_t(block), std::uint64_t(end), points, instance});
    w.seek(std::uint64_t(end), "the next grid descriptor");  // each grid's data follows its descriptor
  }
  // Every grid's metadata and transform: the reader's readGridMetadata reads them for each grid it
  // looks at; the tree only of VDB Points grids, the only ones it reads whole.
  std::set<std::uint64_t> walked;  // a descriptor repeated (each at its own end) is walked once
  for (const Grid& g : walk) {
    if (!walked.insert(g.pos).second) continue;
    w.set_grid(g.name);
    w.seek(g.pos, "a grid");
    const auto compression = w.get<std::uint32_t>("a grid's compression flags");
    w.meta_map("a grid's metadata", metadata_bytes);
    const bool known_map = transform(w);
    if (!g.points || !known_map) continue;
    PointTreeWalk tree(w, compression, metadata_bytes);
    tree.topology();
    // The walk must reach the grid's buffers where the descriptor says they start, and end where the
    // grid does: anything else means it read the file differently from OpenVDB, and its checks would
    // not hold.
    if (w.pos() != g.block)
      w.corrupt("a tree whose topology ends at byte " + std::to_string(w.pos()) + ", the descriptor's block starts at " +
                std::to_string(g.block));
    if (tree.buffers() && w.pos() != g.end)
      w.corrupt("a tree whose data ends at byte " + std::to_string(w.pos()) + ", the descriptor says " +
                std::to_string(g.end));
  }
}

}  // namespace vslsph
