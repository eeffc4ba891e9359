#include "api/report_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "tests/testing/markup_scan.h"

namespace cleanmap::api {
namespace {

std::map<std::string, std::pair<double, double>> Labels(const std::string& svg,
                                                        const std::string& cls) {
  return testing::TextLabels(svg, cls);
}

// The dot each marker puts on its spot: number -> (x, y).
std::map<int, std::pair<double, double>> SpotDots(const std::string& svg) {
  std::map<int, std::pair<double, double>> out;
  for (const auto& [number, marker] : testing::SpotMarkers(svg)) out[number] = {marker.x, marker.y};
  return out;
}

TEST(ReportMapTest, TicksAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(40, 8), 5);
  EXPECT_DOUBLE_EQ(NiceStep(40, 4), 10);
  EXPECT_DOUBLE_EQ(NiceStep(40, 3), 20);
  EXPECT_DOUBLE_EQ(NiceStep(3, 6), 0.5);
  EXPECT_DOUBLE_EQ(NiceStep(0.9, 3), 0.5);
  EXPECT_DOUBLE_EQ(NiceStep(250, 5), 50);
  EXPECT_DOUBLE_EQ(NiceStep(10, 10), 1);
}

TEST(ReportMapTest, AxesInMetresAndMarkersOnTheirSpots) {
  MapFigure f;
  f.label = "test";
  f.bounds = {-5, 0, 35, 20};  // 40 m x 20 m
  f.markers = {{1, {10, 5}}, {2, {30, 15}}};
  const std::string svg = MapFigureSvg(f);
  const auto x = Labels(svg, "tick-x"), y = Labels(svg, "tick-y");
  // Every 5 m across (at most one per 70 px of about 610), every 5 m up.
  for (const char* label : {"-5", "0", "5", "10", "15", "20", "25", "30", "35"}) {
    EXPECT_EQ(x.count(label), 1u) << label;
  }
  EXPECT_EQ(x.size(), 9u);
  for (const char* label : {"0", "5", "10", "15", "20"}) EXPECT_EQ(y.count(label), 1u) << label;
  // Metres to pixels from the axes alone: the marker dots must sit at their map positions.
  const double kx = (x.at("30").first - x.at("0").first) / 30;
  const double ky = (y.at("0").second - y.at("20").second) / 20;  // +y up: smaller pixel y
  EXPECT_GT(kx, 10);
  EXPECT_NEAR(kx, ky, 1e-6 * kx + 0.01);
  const auto dots = SpotDots(svg);
  ASSERT_EQ(dots.size(), 2u);
  EXPECT_NEAR(dots.at(1).first, x.at("0").first + 10 * kx, 0.1);
  EXPECT_NEAR(dots.at(1).second, y.at("0").second - 5 * ky, 0.1);
  EXPECT_NEAR(dots.at(2).first, x.at("0").first + 30 * kx, 0.1);
  EXPECT_NEAR(dots.at(2).second, y.at("0").second - 15 * ky, 0.1);
  // The scale bar: 10 m (the largest 1-2-5 length within a quarter of the 40 m), drawn that long.
  const size_t bar = svg.find("data-metres=\"10\"><rect ");
  ASSERT_NE(bar, std::string::npos) << svg.substr(0, 400);
  const auto rect = testing::Elements(svg, "<rect ", bar);
  ASSERT_FALSE(rect.empty());
  EXPECT_NEAR(std::stod(testing::Attribute(rect.front().tag, "width")), 10 * kx, 0.01);
  EXPECT_NE(svg.find(">10 m</text>"), std::string::npos);
  EXPECT_NE(svg.find(">x (m)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">y (m)</text>"), std::string::npos);
}

TEST(ReportMapTest, RastersAndZonesArePlacedInMetresAndNamesEscaped) {
  MapFigure f;
  f.bounds = {0, 0, 40, 20};
  f.rasters = {{"not a real png", {2, 4, 12, 10}}};
  f.outlines = {{"<aisle & 7>", {{1, 1}, {9, 1}, {9, 6}}}};
  const std::string svg = MapFigureSvg(f);
  // The nested SVG's viewBox is the bounds, y negated; the image covers x 2..12, y 4..10.
  EXPECT_NE(svg.find("viewBox=\"0.000 -20.000 40.000 20.000\""), std::string::npos);
  EXPECT_NE(svg.find("<image x=\"2.000\" y=\"-10.000\" width=\"10.000\" height=\"6.000\""),
            std::string::npos);
  EXPECT_NE(svg.find("points=\"1.000,-1.000 9.000,-1.000 9.000,-6.000 \""), std::string::npos);
  EXPECT_NE(svg.find("&lt;aisle &amp; 7&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("<aisle"), std::string::npos);
  EXPECT_EQ(MapFigureSvg(MapFigure{}), "");
}

TEST(ReportMapTest, LabelsKeepClearOfEachOtherAndOfTheSpotsAndInsideThePlot) {
  const double r = 8;
  const LabelPlacement first = PlaceLabel(100, 100, {}, {{100, 100}}, r, 0, 0, 400, 300);
  EXPECT_GT(first.x, 100);  // up and to the right of its spot
  EXPECT_LT(first.y, 100);
  EXPECT_LT(std::hypot(first.x - 100, first.y - 100), 3 * r);  // and near it
  // Spots in a row 6 px apart (as dirt along the robot's path): no two labels overlap, and no
  // label covers a spot's dot.
  std::vector<LabelPlacement> dots, placed;
  for (int k = 0; k < 8; ++k) dots.push_back({100.0 + 6 * k, 100.0});
  for (const auto& d : dots)
    placed.push_back(PlaceLabel(d.x, d.y, placed, dots, r, 0, 0, 400, 300));
  for (size_t a = 0; a < placed.size(); ++a) {
    for (size_t b = a + 1; b < placed.size(); ++b) {
      EXPECT_GE(std::hypot(placed[a].x - placed[b].x, placed[a].y - placed[b].y), 2 * r) << a << b;
    }
    for (const auto& d : dots) {
      EXPECT_GE(std::hypot(placed[a].x - d.x, placed[a].y - d.y), r + 3) << a;
    }
  }
  // In the top-right corner the label goes where it fits.
  const LabelPlacement corner = PlaceLabel(398, 2, {}, {}, r, 0, 0, 400, 300);
  EXPECT_LE(corner.x + r, 400);
  EXPECT_GE(corner.y - r, 0);
}

TEST(ReportMapTest, BoundsGrowToHoldBoth) {
  MapBounds b;
  EXPECT_TRUE(b.empty());
  b.Include({1, 2, 3, 4});
  b.Include({});
  b.Include({-1, 3, 2, 8});
  EXPECT_EQ(b.x0, -1);
  EXPECT_EQ(b.y0, 2);
  EXPECT_EQ(b.x1, 3);
  EXPECT_EQ(b.y1, 8);
}

}  // namespace
}  // namespace cleanmap::api
