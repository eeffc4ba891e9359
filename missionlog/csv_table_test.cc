#include "missionlog/csv_table.h"

#include <gtest/gtest.h>

#include <sstream>

#include "common/errors.h"

namespace cleanmap::missionlog {
namespace {

CsvTable Parse(const std::string& text) {
  std::istringstream in(text);
  return CsvTable::Read(in, "tracks.csv");
}

std::string ErrorOf(const std::string& text) {
  try {
    const CsvTable csv = Parse(text);
    for (size_t r = 0; r < csv.row_count(); ++r) {
      csv.Instant(r, csv.Column("t"));
      csv.Number(r, csv.Column("x"));
    }
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(CsvTableTest, ReadsColumnsByNameSkippingCommentsAndBlankLines) {
  const CsvTable csv = Parse(
      "# exported\n\ntrack_id, t ,x,y\n\"a,1\",2026-12-07T10:00:00Z,1.5,-2\r\n"
      "b,1797154518.5, 0 ,3e2\n");
  ASSERT_EQ(csv.row_count(), 2u);
  EXPECT_EQ(csv.Field(0, csv.Column("track_id")), "a,1");
  EXPECT_DOUBLE_EQ(csv.Number(1, csv.Column("y")), 300.0);
  EXPECT_DOUBLE_EQ(csv.Instant(1, csv.Column("t")), 1797154518.5);
  EXPECT_EQ(csv.Line(1), 5);
}

TEST(CsvTableTest, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(ErrorOf("t,x\n1,2\n3,abc\n"), "tracks.csv:3: column x: 'abc' is not a number");
  EXPECT_EQ(ErrorOf("t,x\nyesterday,2\n"),
            "tracks.csv:2: column t: 'yesterday' is neither an RFC 3339 time nor Unix seconds");
  EXPECT_EQ(ErrorOf("t,x\n1,2,3\n"), "tracks.csv:2: expected 2 fields as in the header, got 3");
  EXPECT_EQ(ErrorOf("t,x\n1,nan\n"), "tracks.csv:2: column x: 'nan' is not finite");
  EXPECT_EQ(ErrorOf("t,y\n1,2\n"), "tracks.csv:1: missing column 'x' (header is 't,y')");
  EXPECT_EQ(ErrorOf(""), "tracks.csv: empty file (no header row)");
  EXPECT_EQ(ErrorOf("t,x\n\"1,2\n"), "tracks.csv:2: unterminated quote");
}

}  // namespace
}  // namespace cleanmap::missionlog
