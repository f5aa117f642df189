// Malformed meshes (issue 16): truncated, bit-flipped and count-corrupted OBJ,
// PLY and STL files (ascii and binary) made from the repository's meshes, each
// read through load_mesh: a valid mesh or an InputError naming the scene file,
// the field and the mesh file, never a crash or another exception.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "sim/json_reader.h"
#include "sim/mesh/mesh_loader.h"
#include "tests/reliability/memory_cap.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(MeshCorpus, MalformedMeshesAreRefusedClearly) {
  ASSERT_EQ(test::cap_address_space(rlim_t(6) << 30), "");
  const fs::path dir = vslsph::test::temp_path("meshes");
  fs::create_directories(dir);
  const TriMesh tank = load_mesh(std::string(VSLSPH_SOURCE_DIR) + "/assets/tank/tank.obj", "s.json", "m");
  std::vector<std::pair<std::string, std::string>> originals;  // (extension, bytes)
  for (const auto& [format, ext] : std::vector<std::pair<std::string, std::string>>{
           {"obj", "obj"}, {"stl", "stl"}, {"stlb", "stl"}, {"ply", "ply"}, {"plyb", "ply"}}) {
    const fs::path p = dir / ("tank_" + format + "." + ext);
    export_mesh(tank, p.string(), format);
    originals.emplace_back(ext, slurp(p));
  }
  {  // OFF (no assimp exporter): written here
    std::ostringstream off;
    off << "OFF\n" << tank.vertex_count() << " " << tank.triangle_count() << " 0\n";
    for (const Vec3& v : tank.vertices) off << v[0] << " " << v[1] << " " << v[2] << "\n";
    for (const auto& t : tank.triangles) off << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    originals.emplace_back("off", off.str());
  }
  std::vector<std::pair<std::string, std::string>> cases;  // (label, bytes) per original
  std::mt19937_64 rng(16);
  std::size_t tried = 0, refused = 0;
  for (std::size_t o = 0; o < originals.size(); ++o) {
    const auto& [ext, bytes] = originals[o];
    cases.clear();
    for (int k = 0; k < 40; ++k) cases.emplace_back("truncated " + std::to_string(k), bytes.substr(0, bytes.size() * k / 40));
    // Flipped bytes in a binary PLY's data crashed assimp 5.2 (an out-of-range
    // face index in its post-processing); PLY is now read by ply_reader.cpp.
    for (int k = 0; k < 40; ++k) {
      std::string c = bytes;
      for (int f = 0; f < 1 + k % 4; ++f) c[rng() % c.size()] ^= char(1 << (rng() % 8));
      cases.emplace_back("bit flips " + std::to_string(k), c);
    }
    for (int k = 0; k < 20; ++k) {
      std::string c = bytes;
      for (std::size_t i = rng() % c.size(), n = 0; n < 64 && i < c.size(); ++i, ++n) c[i] = char(rng());
      cases.emplace_back("garbage run " + std::to_string(k), c);
    }
    // Counts: every number in a text header, and binary STL's triangle count.
    for (const char* big : {"4294967295", "2147483648", "0", "-1", "99999999999999999999"}) {
      std::string c = bytes;
      for (const char* key : {"element vertex ", "element face "}) {
        const auto at = c.find(key);
        if (at == std::string::npos) continue;
        const auto from = at + std::strlen(key), to = c.find('\n', from);
        c.replace(from, to - from, big);
        cases.emplace_back(std::string(key) + big, c);
      }
      if (ext == "stl" && bytes.rfind("solid", 0) != 0 && bytes.size() > 84) {
        std::string b = bytes;
        const std::uint32_t n = std::uint32_t(std::strtoull(big, nullptr, 10));
        std::memcpy(b.data() + 80, &n, 4);
        cases.emplace_back(std::string("stl count ") + big, b);
      }
      if (ext == "obj") cases.emplace_back(std::string("obj face index ") + big, bytes + "\nf 1 2 " + big + "\n");
    }
    if (ext == "obj") {
      cases.emplace_back("obj nan vertex", "v nan nan nan\nv 0 0 0\nv 1 0 0\nf 1 2 3\n");
      cases.emplace_back("obj inf vertex", "v 1e400 0 0\nv 0 0 0\nv 1 0 0\nf 1 2 3\n");
      cases.emplace_back("obj faces only", "f 1 2 3\nf 4 5 6\n");
      cases.emplace_back("obj huge index", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4000000000\n");
    }
    if (ext == "ply" && bytes.find("format binary") != std::string::npos) {
      // Every byte of the first faces flipped in turn: counts and indices.
      const std::size_t data = bytes.find("end_header\n") + 11;
      for (std::size_t i = bytes.size() - 13 * 40; i < bytes.size() - 13 * 20; ++i) {
        std::string c = bytes;
        c[i] = char(~c[i]);
        cases.emplace_back("face byte " + std::to_string(i - data) + " inverted", c);
      }
      std::string big = bytes;
      big.replace(big.find("binary_little_endian"), 20, "binary_big_endian");
      cases.emplace_back("little-endian data read as big-endian", big);
    }
    if (ext == "off") {  // found by fuzz/mesh_fuzzer.cpp: assimp 5.2 segfaulted on it
      cases.emplace_back("fuzz: assimp's OFF segfault",
                         slurp(std::string(VSLSPH_SOURCE_DIR) + "/tests/reliability/data/assimp_off_segfault.off"));
      std::string c = bytes;
      const auto counts = c.find('\n') + 1;
      c.replace(counts, c.find(' ', counts) - counts, "4294967295");
      cases.emplace_back("off vertex count 2^32-1", c);
    }
    cases.emplace_back("non-UTF-8 junk", std::string("\xff\xfe\x00\x01junk", 8));
    for (const auto& [label, c] : cases) {
      const fs::path p = dir / ("case." + ext);
      std::ofstream(p, std::ios::binary | std::ios::trunc) << c;
      ++tried;
      if (std::getenv("VSLSPH_CORPUS_VERBOSE")) std::fprintf(stderr, "%s (%zu): %s\n", ext.c_str(), o, label.c_str());
      try {
        const TriMesh m = load_mesh(p.string(), "scene.json", "obstacles[0].mesh");
        for (const Vec3& v : m.vertices) ASSERT_TRUE(v.allFinite()) << label;
        for (const auto& t : m.triangles)
          for (Index i : t) ASSERT_LT(i, m.vertex_count()) << ext << ": " << label;
      } catch (const InputError& e) {
        ++refused;
        EXPECT_EQ(e.file(), "scene.json") << label;
        EXPECT_EQ(e.field(), "obstacles[0].mesh") << label;
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << label << ": " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << ext << " (" << o << "): " << label << ": not an InputError: " << e.what();
      }
    }
  }
  std::printf("malformed meshes tried: %zu, refused with an InputError: %zu\n", tried, refused);
  EXPECT_GE(refused, 200u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vslsph
