// Corrupt particle frames (issue 16): lengths that OpenVDB would allocate from
// are checked first (sim/io/vdb_header_check.h).
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>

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
TEST(ParticleVdb, CorruptCountIsAnErrorNamingTheFile) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_vector_length", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: it gives a count larger than any array can hold"),
            std::string::npos)
      << message;
}

// Found by the fuzzer the same day: a frame whose leaf has no "P" attribute;
// OpenVDB's LookupError escaped the reader's leaf loop.
TEST(ParticleVdb, LeafWithoutPositionsIsAnErrorNamingTheFile) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_no_positions", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: "), std::string::npos) << message;
  EXPECT_NE(message.find("Attribute Not Found - P"), std::string::npos) << message;
}

// Found by the fuzzer: 293 bytes with the VDB magic number and file format
// version 0, which OpenVDB 10 kept reading (its metadata loop) for over 10 s.
TEST(ParticleVdb, ImpossibleFormatVersionIsRefusedBeforeOpenVdbReadsIt) {
  std::string path;
  const std::string message = refusal_of("fuzz_crash_openvdb_metadata_timeout", &path);
  EXPECT_NE(message.find(path + ": corrupt VDB file: file format version 0, expected 222"), std::string::npos)
      << message;
}

TEST(ParticleVdb, WrittenFrameStillReadsBack) {
  ParticleFrame f;
  for (int i = 0; i < 10; ++i) f.position.push_back({0.01f * float(i), 0.5f, 0.25f});
  const std::string path = test::temp_path("vdb_check.vdb").string();
  write_particle_frame_vdb(path, f);
  EXPECT_EQ(read_particle_frame_vdb(path).size(), 10u);
}

}  // namespace
}  // namespace vslsph
