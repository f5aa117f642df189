// Corrupt particle frames (issue 16): counts and sizes that OpenVDB would
// allocate from are checked first (sim/io/vdb_size_check.h).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/io/particle_frame.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {

// Found by fuzz/particle_vdb_fuzzer.cpp: 2.9 KB whose file-level metadata
// count is corrupt; OpenVDB 10 alone took 2.2 GB and 15 s on it.
TEST(ParticleVdb, CorruptMetadataCountIsRefusedBeforeOpenVdbReadsIt) {
  const std::string path = std::string(VSLSPH_SOURCE_DIR) + "/tests/reliability/data/fuzz_crash_openvdb_metadata_2gb";
  const auto t0 = std::chrono::steady_clock::now();
  try {
    read_particle_frame_vdb(path);
    ADD_FAILURE() << "a corrupt file was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ": corrupt VDB file: the file's metadata: 1946157056 entries"), std::string::npos)
        << what;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
}

// The message read_particle_frame_vdb gives for tests/reliability/data/<name>, a
// corrupt file the fuzzer found; a test failure if it is accepted or answered
// with anything but a std::runtime_error.
std::string refusal_of(const std::string& name, std::string* path) {
  *path = std::string(VSLSPH_SOURCE_DIR) + "/tests/reliability/data/" + name;
  try {
    read_particle_frame_vdb(*path);
    ADD_FAILURE() << name << ": a corrupt file was accepted";
  } catch (const std::runtime_error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": not an error naming the file: " << e.what();
  }
  return "";
}

// Also found by the fuzzer: a compressed block whose size field asks OpenVDB
// for 12.9 PB; std::bad_alloc escaped without the file's name.
TEST(ParticleVdb, CorruptBlockSizeIsAnErrorNamingTheFile) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_blosc_size", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file"), std::string::npos) << message;
}

// Found by the fuzzer (2026-12-24, the first run of the particle target past the
// block-size input): a 10.6 KB particle frame whose corrupt count makes OpenVDB
// size a std::vector beyond max_size(); std::length_error escaped the reader.
// The reader catches it, and since the tree walk the file is refused before
// OpenVDB reads it: its topology, walked, does not end where its descriptor
// says the tree's buffers begin.
TEST(ParticleVdb, CorruptCountIsAnErrorNamingTheFile) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_vector_length", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'points': a tree whose topology ends at byte 10549, "
                         "the descriptor's block starts at 9941"), std::string::npos)
      << message;
}

// Found by the fuzzer the same day: a frame whose leaf has no "P" attribute;
// OpenVDB's LookupError escaped the reader's leaf loop. The loop catches it,
// and since the tree walk the file is refused before: its node masks announce
// more leaves than the bytes left can hold (each leaf's mask is 64 bytes).
TEST(ParticleVdb, LeafWithoutPositionsIsAnErrorNamingTheFile) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_no_positions", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'points': a node with 12 children in 710 bytes"), std::string::npos)
      << message;
}

// What the reader's own leaf loop refuses, past the size walk: a well-formed
// file OpenVDB wrote whose points have no "P" (make_openvdb_samples.cpp
// renames it).
TEST(ParticleVdb, PointsWithoutPositionsAreAnErrorNamingTheFile) {
  std::string path;
  const std::string message = refusal_of("openvdb_points_without_p", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: LookupError: Attribute Not Found - P"), std::string::npos)
      << message;
}

// Found by the fuzzer after the header checks: a leaf's attribute descriptor
// whose codec name claims 1 GiB; OpenVDB fills a std::string of that length
// before it reads the name (2 GiB resident in the fuzz build).
TEST(ParticleVdb, CorruptDescriptorStringIsRefusedBeforeOpenVdbReadsIt) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_descriptor_string", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'points': an attribute's codec of 1073741828 bytes"), std::string::npos)
      << message;
}

// Found by the fuzzer: 293 bytes with the VDB magic number and file format
// version 0, which OpenVDB 10 kept reading (its metadata loop) for over 10 s.
TEST(ParticleVdb, ImpossibleFormatVersionIsRefusedBeforeOpenVdbReadsIt) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_metadata_timeout", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: file format version 0, expected 222"), std::string::npos)
      << message;
}

// Found by the fuzzer after the tree walk: a grid's 'vec2s' metadata whose
// size field says 12 bytes. OpenVDB reads 8 (the type's size) whatever the
// field says, so from there on it read other bytes than the walk had checked,
// and took the next string's length from the middle of a value (1.7 GB).
TEST(ParticleVdb, MetadataSizeThatDisagreesWithItsTypeIsRefused) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_metadata_size", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'points': a grid's metadata: a 'vec2s' value of 12 bytes, expected 8"),
            std::string::npos)
      << message;
}

// Found by the fuzzer with the tree walk in place: a frame whose header says
// it has no grid offsets (as io::Stream writes), so OpenVDB read the grid
// where its descriptor ends, not where the walk had checked it, and leaked a
// root child (264 KB) when its values did not decompress.
TEST(ParticleVdb, FileWithoutGridOffsetsIsRefused) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_no_grid_offsets", &path);
  EXPECT_NE(message.find(path + ": written without grid offsets"), std::string::npos) << message;
}

// Found by flipping the bytes of a written frame one at a time: one flip (byte
// 10173 of an 18 KB frame, ^0xFF) gives the density array a variable stride,
// so that OpenVDB's handle read past its one stored element; Debian's OpenVDB
// aborted on its own assertion ("n < this->dataSize()").
TEST(ParticleVdb, VariableStrideIsAnErrorNamingTheFile) {
  std::string path;
  const std::string message = refusal_of("flip_crash_openvdb_variable_stride", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: attribute 'density' has a variable stride"), std::string::npos)
      << message;
}

// A frame with every attribute the simulation writes, of n particles at random.
ParticleFrame random_frame(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  ParticleFrame f;
  for (int i = 0; i < n; ++i) {
    f.position.push_back({u(rng), 0.5f * u(rng), 0.2f * u(rng)});
    f.velocity.push_back({u(rng) - 0.5f, -u(rng), 0.f});
    f.pscale.push_back(0.005f);
    f.h.push_back(0.02f * (1.f + u(rng)));
    f.density.push_back(1000.f + u(rng));
    f.neighbors.push_back(int(40 * u(rng)));
    f.id.push_back(i);
  }
  return f;
}

// Crafted by a review (2026-12-24) from frames OpenVDB 10 wrote, with one
// field edited and the offsets kept (a helper's byte-level editor of the VDB
// format, not kept): each passed an earlier version of the
// size walk. A constant stride of 0 made Debian's OpenVDB abort on its
// assertion "n < this->dataSize()"; a float array with the 16-bit fixed-point
// codec holding 0 bytes for 5 points gave the reader garbage from past the end
// of its allocation; a blank in the UUID, which OpenVDB's boost::uuid reading
// skips, made OpenVDB read everything after it shifted (a 3.75 GB string).
TEST(ParticleVdb, CraftedArrayAndHeaderFieldsAreRefused) {
  std::string path;
  std::string message = refusal_of("crafted_constant_stride_0", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'points': an attribute array of constant stride 0"),
            std::string::npos)
      << message;
  message = refusal_of("crafted_ufxpt16_array_too_short", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'points': an attribute array of 10 bytes stored in 0"),
            std::string::npos)
      << message;

  const std::string base = test::temp_path("vdb_uuid_base.vdb").string();
  write_particle_frame_vdb(base, random_frame(20, 5));
  std::ifstream in(base, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes.at(8 + 4 + 8 + 1) = ' ';  // the UUID's first character: after the magic, versions and offsets flag
  const std::string blank = test::temp_path("vdb_uuid_blank.vdb").string();
  std::ofstream(blank, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  try {
    read_particle_frame_vdb(blank);
    ADD_FAILURE() << "a UUID with a blank was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(blank + ": corrupt VDB file: a UUID that is not 36 hex digits and dashes"),
              std::string::npos)
        << e.what();
  }
}

// Crafted by the review's second reading, each past the version of the walk
// it read: a level set ("a", before the points) whose transform's map type
// claims 3.75 GB (the reader's readGridMetadata reads every grid's transform
// it looks at; OpenVDB took 22.8 s and 6 GB); a frustum map inside a frustum
// map (OpenVDB recurses: 20000 deep overflowed its stack); file metadata with
// delayed-load counts for 268 million leaves in an 82 KB file (OpenVDB fills
// that many bytes before it decompresses anything).
TEST(ParticleVdb, CraftedTransformsAndMetadataAreRefused) {
  std::string path;
  std::string message = refusal_of("crafted_level_set_transform_4gb", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'a': the transform's map type of 4026531840 bytes"),
            std::string::npos)
      << message;
  message = refusal_of("crafted_nested_frustum_map", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: grid 'points': a frustum map inside a frustum map"),
            std::string::npos)
      << message;
  message = refusal_of("crafted_delayed_load_count", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: the file's metadata: delayed-load metadata for 268435456 leaves"),
            std::string::npos)
      << message;
}

// Files OpenVDB 10 wrote itself (tests/reliability/data/make_openvdb_samples.cpp):
// each compression setting; a level set and an instance of it (block position
// 0) before the points; attributes with the truncating and 16-bit fixed-point
// codecs, a uniform one, a group and a transient one (counted in the passes,
// not written). The walk must follow each to its grids' ends, and the values
// come back.
TEST(ParticleVdb, FilesOpenVdbWritesReadBack) {
  for (const char* compression : {"none", "zip", "active_mask", "zip_active_mask", "blosc", "blosc_active_mask"}) {
    const std::string path =
        std::string(VSLSPH_SOURCE_DIR) + "/tests/reliability/data/openvdb_points_" + compression;
    const ParticleFrame f = read_particle_frame_vdb(path);
    ASSERT_EQ(f.size(), 40u) << path;
    ASSERT_EQ(f.id.size(), 40u) << path;
    ASSERT_EQ(f.h.size(), 40u) << path;
    std::vector<bool> seen(40, false);
    for (std::size_t k = 0; k < f.size(); ++k) {
      const std::int32_t i = f.id[k];
      ASSERT_TRUE(i >= 0 && i < 40 && !seen[std::size_t(i)]) << path << ": id " << i;
      seen[std::size_t(i)] = true;
      EXPECT_NEAR(f.position[k][0], 0.003 * i + 0.001, 1e-6) << path;
      EXPECT_EQ(f.density[k], 1000.f + float(i)) << path;
      EXPECT_NEAR(f.h[k], 0.25f, 1e-4) << path;  // 16 bits over [0, 1]
      EXPECT_EQ(f.velocity[k][1], -1.f) << path;  // a half float, exactly
      EXPECT_EQ(f.pscale[k], 0.005f) << path;
    }
  }
}

// The size walk follows OpenVDB's reading order to the end of each grid, or
// refuses the file: empty frames (no leaf buffer passes), one particle, and
// 150000 (1.8 MB of positions: two of OpenVDB's 1 MB pages) must all read back.
TEST(ParticleVdb, WrittenFramesOfEverySizeReadBack) {
  for (int n : {0, 1, 10, 150000}) {
    const ParticleFrame f = random_frame(n, 7);
    const std::string path = test::temp_path("vdb_check.vdb").string();
    write_particle_frame_vdb(path, f);
    const ParticleFrame g = read_particle_frame_vdb(path);
    ASSERT_EQ(g.size(), f.size()) << n;
    ASSERT_EQ(g.id.size(), f.id.size()) << n;
    double id_sum = 0;  // the points come back in the grid's order
    for (std::int32_t i : g.id) id_sum += i;
    EXPECT_EQ(id_sum, double(n) * (n - 1) / 2) << n;
  }
}

// A written frame (20 KB, 300 particles) with one byte flipped in three ways,
// every 13th byte (4632 files: 2053 read, 2579 refused): each file reads, or
// is an error naming it; none crashes, hangs or throws anything else. (By hand,
// every byte of an 18 KB frame: 54942 files, 20543 read, 34399 refused; one
// flip of the density array's flags aborted OpenVDB before the stride check.)
TEST(ParticleVdb, FlippedBytesAreReadOrRefusedNamingTheFile) {
  const std::string base = test::temp_path("vdb_flip_base.vdb").string();
  write_particle_frame_vdb(base, random_frame(300, 3));
  std::ifstream in(base, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = test::temp_path("vdb_flip.vdb").string();
  int read = 0, refused = 0;
  for (std::size_t at = 0; at < bytes.size(); at += 13) {
    for (unsigned char flip : {0xFF, 0x01, 0x80}) {
      std::vector<char> b = bytes;
      b[at] = char(b[at] ^ flip);
      std::ofstream(path, std::ios::binary | std::ios::trunc).write(b.data(), std::streamsize(b.size()));
      try {
        read_particle_frame_vdb(path);
        ++read;
      } catch (const std::runtime_error& e) {
        ++refused;
        if (std::string(e.what()).find(path + ": ") != 0) ADD_FAILURE() << "byte " << at << ": " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "byte " << at << " ^" << int(flip) << ": not an error naming the file: " << e.what();
      }
    }
  }
  EXPECT_GT(refused, 0);  // the flips reach the structure, not only the values
  EXPECT_GT(read, 0);
}

}  // namespace
}  // namespace vslsph
