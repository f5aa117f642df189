// Our PLY reader (sim/mesh/ply_reader.h): the same box in ascii, binary
// little- and big-endian with other types and extra elements gives the same
// triangles; polygons are fan-triangulated; corrupt counts, indices and
// values are errors that say where.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "sim/mesh/ply_reader.h"

namespace vslsph {
namespace {

const double kBox[8][3] = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 0}, {0, 0, 0.5}, {2, 0, 0.5}, {0, 1, 0.5}, {2, 1, 0.5}};
const int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

template <class T>
void put(std::string* out, T v, bool big_endian) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  for (std::size_t i = 0; i < sizeof v; ++i) out->push_back(b[big_endian ? sizeof v - 1 - i : i]);
}

// The box as binary PLY: double x y z and a uchar "quality" between y and z,
// an unrelated element before the faces, ushort-count uint index lists.
std::string binary_box(bool big_endian) {
  std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment made by a test\nelement vertex 8\nproperty double x\nproperty double y\n"
                  "property uchar quality\nproperty double z\nelement material 2\nproperty list uchar float rgb\n"
                  "element face 6\nproperty uchar flags\nproperty list ushort uint vertex_indices\nend_header\n";
  for (const auto& v : kBox) {
    put(&s, v[0], big_endian);
    put(&s, v[1], big_endian);
    put(&s, std::uint8_t(7), big_endian);
    put(&s, v[2], big_endian);
  }
  for (int m = 0; m < 2; ++m) {
    put(&s, std::uint8_t(3), big_endian);
    for (int c = 0; c < 3; ++c) put(&s, 0.5f, big_endian);
  }
  for (const auto& q : kQuads) {
    put(&s, std::uint8_t(1), big_endian);
    put(&s, std::uint16_t(4), big_endian);
    for (int i : q) put(&s, std::uint32_t(i), big_endian);
  }
  return s;
}

std::string ascii_box() {
  std::string s =
      "ply\r\nformat ascii 1.0\r\nelement vertex 8\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
      "element face 6\r\nproperty list uchar int vertex_index\r\nend_header\r\n";
  for (const auto& v : kBox) s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " +" + std::to_string(v[2]) + "\r\n";
  for (const auto& q : kQuads) s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + "\t" + std::to_string(q[2]) + " " + std::to_string(q[3]) + "\r\n";
  return s;
}

void expect_box(const FileMesh& m, const char* label) {
  ASSERT_EQ(m.vertices.size(), 8u) << label;
  ASSERT_EQ(m.triangles.size(), 12u) << label;
  for (int v = 0; v < 8; ++v)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(m.vertices[v][d], kBox[v][d]) << label;
  for (int q = 0; q < 6; ++q) {  // fan: (0, 1, 2), (0, 2, 3) of each quad
    const std::array<std::uint32_t, 3> a{std::uint32_t(kQuads[q][0]), std::uint32_t(kQuads[q][1]), std::uint32_t(kQuads[q][2])};
    const std::array<std::uint32_t, 3> b{std::uint32_t(kQuads[q][0]), std::uint32_t(kQuads[q][2]), std::uint32_t(kQuads[q][3])};
    EXPECT_EQ(m.triangles[2 * q], a) << label << " quad " << q;
    EXPECT_EQ(m.triangles[2 * q + 1], b) << label << " quad " << q;
  }
}

std::string error_of(const std::string& bytes) {
  try {
    parse_ply_mesh(bytes);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PlyReader, AsciiAndBothBinaryByteOrdersGiveTheSameBox) {
  expect_box(parse_ply_mesh(ascii_box()), "ascii");
  expect_box(parse_ply_mesh(binary_box(false)), "binary_little_endian");
  expect_box(parse_ply_mesh(binary_box(true)), "binary_big_endian");
}

TEST(PlyReader, CorruptFilesSayWhatIsWrong) {
  const std::string good = binary_box(false);
  const std::size_t data = good.find("end_header\n") + 11;
  const std::size_t faces = data + 8 * 25 + 2 * 13;
  std::string index = good;
  index[faces + 3 + 4 * 2 + 3] = char(0x40);  // face 0's third index, high byte
  EXPECT_NE(error_of(index).find("face 0 names vertex 1073741827 of 8"), std::string::npos) << error_of(index);
  std::string count = good;
  count[faces + 2] = char(0xff);  // face 0's corner count (ushort, high byte)
  EXPECT_NE(error_of(count).find("row 0 has a list \"vertex_indices\" of 65284 items"), std::string::npos) << error_of(count);
  EXPECT_NE(error_of(good.substr(0, good.size() - 1)).find("truncated: the data ends in element \"face\" row 5"),
            std::string::npos) << error_of(good.substr(0, good.size() - 1));
  std::string rows = good;
  rows.replace(rows.find("element vertex 8"), 16, "element vertex 4000000000");
  EXPECT_NE(error_of(rows).find("announces 4000000000 rows"), std::string::npos) << error_of(rows);
  EXPECT_NE(error_of(good.substr(0, 120)).find("no end_header"), std::string::npos);
  std::string nan = ascii_box();
  nan.replace(nan.find("2.000000"), 8, "nan");
  EXPECT_NE(error_of(nan).find("vertex 1 is not finite"), std::string::npos) << error_of(nan);
  std::string word = ascii_box();
  word.replace(word.rfind("4 "), 1, "x");
  EXPECT_NE(error_of(word).find("row 5, property \"vertex_index\": expected an integer, got \"x\""), std::string::npos)
      << error_of(word);
  std::string points = ascii_box();
  points.replace(points.find("element face"), 12, "element edge");
  EXPECT_NE(error_of(points).find("no \"element face\""), std::string::npos) << error_of(points);
  EXPECT_NE(error_of("solid x\n").find("not a PLY file"), std::string::npos);
}

TEST(PlyReader, FileErrorsNameTheFile) {
  try {
    read_ply_mesh("/nonexistent/mesh.ply");
    ADD_FAILURE() << "accepted a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mesh.ply: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vslsph
