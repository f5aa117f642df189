// Spray point files (surface/spray_points.h): written and read back exactly;
// a truncated, resized or non-finite file is refused naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <cstring>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "surface/spray_points.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {
namespace fs = std::filesystem;

SprayPoints three_points() {
  SprayPoints s;
  s.position = {{0.1f, 0.2f, 0.3f}, {-1.f, 2.5f, 0.f}, {4.f, 5.f, 6.f}};
  s.radius = {0.01f, 0.02f, 0.005f};
  s.velocity = {{0.f, -9.81f, 0.f}, {1.f, 1.f, 1.f}, {0.f, 0.f, 0.f}};
  return s;
}

fs::path temp_dir() {
  const fs::path d = vslsph::test::temp_path("spray_test");
  fs::create_directories(d);
  return d;
}

TEST(SprayPoints, RoundTrip) {
  const fs::path file = temp_dir() / "spray_0001.ply";
  const SprayPoints a = three_points();
  write_spray_ply(file.string(), a);
  const SprayPoints b = read_spray_ply(file.string());
  EXPECT_EQ(b.position, a.position);
  EXPECT_EQ(b.radius, a.radius);
  EXPECT_EQ(b.velocity, a.velocity);
  write_spray_ply(file.string(), SprayPoints());
  EXPECT_EQ(read_spray_ply(file.string()).size(), 0u);
  fs::remove_all(file.parent_path());
}

TEST(SprayPoints, BrokenFilesAreRefusedNamingTheFile) {
  const fs::path dir = temp_dir();
  const fs::path good = dir / "good.ply";
  write_spray_ply(good.string(), three_points());
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t header = bytes.find("end_header\n") + 11;
  auto refused = [&](const std::string& content, const std::string& what) {
    const fs::path bad = dir / "bad.ply";
    std::ofstream(bad, std::ios::binary) << content;
    try {
      read_spray_ply(bad.string());
      ADD_FAILURE() << what << ": accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << what << ": " << e.what();
    }
  };
  refused(bytes.substr(0, bytes.size() - 1), "one byte short");
  refused(bytes + "x", "one byte too many");
  refused(bytes.substr(0, header - 5), "cut in the header");
  std::string huge = bytes;
  huge.replace(huge.find("vertex 3"), 8, "vertex 999999999999");
  refused(huge, "a count beyond the file");
  std::string nan = bytes;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan[header + 4], &q, 4);
  refused(nan, "a NaN coordinate");
  std::string zero = bytes;
  const float z = 0;
  std::memcpy(&zero[header + 12], &z, 4);
  refused(zero, "a zero radius");
  refused("ply\nformat ascii 1.0\nelement vertex 0\nend_header\n", "ASCII");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vslsph
