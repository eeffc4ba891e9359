#include "perception/laser/scan_csv.h"

#include <gtest/gtest.h>

#include <sstream>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

const std::string kData = "../shared/data/laser2d/leg_tracker/";

TEST(ScanCsvTest, ReadsLegTrackersLabelledAndUnlabelledScans) {
  const auto positive = ReadScanCsvFile(kData + "positive_1_extracted.csv", true);
  ASSERT_EQ(positive.size(), 197u);
  EXPECT_EQ(positive[0].scan.ranges.size(), 768u);
  EXPECT_NEAR(positive[0].scan.angle_min, -2.3561945, 1e-7);
  EXPECT_NEAR(positive[0].scan.angle_increment, 0.00613592332, 1e-10);
  EXPECT_NEAR(positive[0].scan.t, 1393615837.429165250, 1e-6);
  ASSERT_EQ(positive[0].legs.size(), 1u);
  EXPECT_NEAR(positive[0].legs[0].x(), 1.9889, 1e-9);
  size_t legs = 0;
  for (const auto& s : positive) legs += s.legs.size();
  EXPECT_GT(legs, positive.size());  // 1.4-1.8 legs per scan

  const auto negative = ReadScanCsvFile(kData + "negative_2_right_scan.csv", false);
  EXPECT_EQ(negative.size(), 434u);
  EXPECT_TRUE(negative[0].legs.empty());
}

TEST(ScanCsvTest, WritesRowsItReadsBack) {
  LaserScan scan;
  scan.t = 1765000000.25;
  scan.angle_min = -1.5;
  scan.angle_increment = 0.01;
  scan.range_min = 0.05;
  scan.range_max = 20;
  scan.ranges = {1.5f, std::numeric_limits<float>::infinity(), 2.25f,
                 std::numeric_limits<float>::quiet_NaN()};
  std::istringstream in("# a comment\n" + FormatScanCsvRow(scan, "laser") + "\n");
  const auto back = ReadScanCsv(in, false);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].scan.t, scan.t, 1e-6);
  EXPECT_FLOAT_EQ(back[0].scan.ranges[0], 1.5f);
  EXPECT_TRUE(std::isinf(back[0].scan.ranges[1]));
  EXPECT_TRUE(std::isnan(back[0].scan.ranges[3]));
  EXPECT_FALSE(back[0].scan.Valid(1));
  EXPECT_TRUE(back[0].scan.Valid(2));
}

TEST(ScanCsvTest, MalformedRowsNameTheirLine) {
  const std::string head = "1,0,laser,-1,1,0.5,0,0,0.1,10,";
  for (const std::string& bad :
       std::vector<std::string>{head + "3,1,2", head + "2,1,2,3", head + "2,1,x",
                                std::string("1,0,laser,-1,1,0,0,0,0.1,10,1,1"), head + "-1",
                                head + "1e9,1", std::string("1,0"), head + "2,1,2,"}) {
    std::istringstream in("# header\n" + bad + "\n");
    try {
      ReadScanCsv(in, false);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
  }
  std::istringstream labelled(head + "2,1,1\n");  // says 2 legs, has one pair of numbers
  EXPECT_THROW(ReadScanCsv(labelled, true), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception
