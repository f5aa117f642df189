// Our OFF reader (sim/mesh/off_reader.h): the box with comments, a colour per
// face and counts on the header line; polygons fan-triangulated; corrupt
// counts, indices and values are errors that say on which line.
#include <gtest/gtest.h>

#include <string>

#include "sim/mesh/off_reader.h"

namespace vslsph {
namespace {

const char* kBox =
    "OFF # a box\n8 6 0\n0 0 0\n2 0 0\n0 1 0\n2 1 0\n0 0 0.5\n2 0 0.5\n0 1 0.5\n2 1 0.5\n"
    "4 0 2 3 1\n4 4 5 7 6 255 0 0\n# comment line\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

std::string error_of(const std::string& bytes) {
  try {
    parse_off_mesh(bytes);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(OffReader, ReadsTheBoxAndFanTriangulates) {
  const FileMesh m = parse_off_mesh(kBox);
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices[7], (std::array<double, 3>{2, 1, 0.5}));
  EXPECT_EQ(m.triangles[0], (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(m.triangles[1], (std::array<std::uint32_t, 3>{0, 3, 1}));
  EXPECT_EQ(m.triangles[3], (std::array<std::uint32_t, 3>{4, 7, 6})) << "the face colour was read as an index";
  const FileMesh same_line = parse_off_mesh(std::string("OFF 8 6 0\n") + (std::string(kBox).substr(std::string(kBox).find("0 0 0\n"))));
  EXPECT_EQ(same_line.triangles, m.triangles);
}

TEST(OffReader, CorruptFilesSayWhereTheyAreWrong) {
  std::string box = kBox;
  std::string index = box;
  index.replace(index.find("4 0 1 5 4"), 9, "4 0 1 5 8");
  EXPECT_NE(error_of(index).find("face 2 names vertex 8 of 8"), std::string::npos) << error_of(index);
  std::string stray = box;
  stray.replace(stray.find("4 0 1 5 4"), 9, "4\x95" "0 1 5 4");  // the byte that made assimp segfault
  EXPECT_NE(error_of(stray).find("expected a corner count, got"), std::string::npos) << error_of(stray);
  std::string corners = box;
  corners.replace(corners.find("4 0 1 5 4"), 9, "9 0 1 5 4");
  EXPECT_NE(error_of(corners).find("face 2 announces 9 corners and lists 4 numbers"), std::string::npos) << error_of(corners);
  std::string counts = box;
  counts.replace(counts.find("8 6 0"), 5, "8000000000 6 0");
  EXPECT_NE(error_of(counts).find("vertices, more than 2^32-1"), std::string::npos) << error_of(counts);
  counts = box;
  counts.replace(counts.find("8 6 0"), 5, "80000 6 0");
  EXPECT_NE(error_of(counts).find("truncated or corrupt: the counts announce 80000 vertices"), std::string::npos)
      << error_of(counts);
  EXPECT_NE(error_of(box.substr(0, box.find("4 2 6 7 3"))).find("truncated: the file ends at face 3 of 6"),
            std::string::npos);
  std::string nan = box;
  nan.replace(nan.find("2 1 0.5"), 7, "2 nan 0.5");
  EXPECT_NE(error_of(nan).find("vertex 7 is not finite"), std::string::npos) << error_of(nan);
  EXPECT_NE(error_of("ply\n").find("not an OFF file"), std::string::npos);
}

}  // namespace
}  // namespace vslsph
