// stats.csv across versions: resuming an output folder whose stats.csv has
// other columns (an older version without potential_energy, or other effects)
// keeps its earlier rows, column by column, with "nan" for what it lacks.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "sim/io/stats_csv.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {
namespace fs = std::filesystem;

TEST(StatsCsv, RowsOfAFileWithOtherColumnsAreCarriedOver) {
  const fs::path file = vslsph::test::temp_path("stats.csv");
  std::ofstream(file) << "frame,time,steps,old_column\n1,0.04,10,7\n2,0.08,20,8\nbroken\n3,0.12\n";
  const auto rows = read_stats_rows(file.string(), "frame,steps,potential_energy,time");
  ASSERT_EQ(rows.size(), 2u) << "the broken rows are dropped, the others kept";
  EXPECT_EQ(rows[0], (std::pair<int, std::string>{1, "1,10,nan,0.04"}));
  EXPECT_EQ(rows[1], (std::pair<int, std::string>{2, "2,20,nan,0.08"}));
  // The same columns: the lines as they are.
  const auto same = read_stats_rows(file.string(), "frame,time,steps,old_column");
  ASSERT_EQ(same.size(), 2u);
  EXPECT_EQ(same[1].second, "2,0.08,20,8");
  // Not a stats.csv: nothing.
  std::ofstream(file) << "time,frame\n0.04,1\n";
  EXPECT_TRUE(read_stats_rows(file.string(), "frame,time").empty());
  fs::remove(file);
  EXPECT_TRUE(read_stats_rows(file.string(), "frame,time").empty()) << "a missing file";
}

}  // namespace
}  // namespace vslsph
