#include "api/heatmap_png.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "common/errors.h"

namespace cleanmap::api {
namespace {

using geometry::GridGeometry;
using maps::TiledLayer;

cv::Mat Decode(const std::string& png) {
  std::vector<uint8_t> bytes(png.begin(), png.end());
  return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
}

TEST(HeatmapPngTest, OnePixelPerCellWithYUpAndTransparentUnknowns) {
  TiledLayer layer(std::nan(""));
  layer.At({-2, -1}) = 0.0;  // bottom-left, lowest value
  layer.At({1, 3}) = 10.0;   // top-right, highest value
  layer.At({0, 0}) = 5.0;
  const Heatmap map = RenderHeatmap(layer, GridGeometry(0.2));
  EXPECT_EQ(map.width_cells, 4);
  EXPECT_EQ(map.height_cells, 5);
  EXPECT_EQ(map.min_cell, (geometry::CellIndex{-2, -1}));
  EXPECT_EQ(map.known_cells, 3);
  const cv::Mat img = Decode(map.png);
  ASSERT_EQ(img.type(), CV_8UC4);
  ASSERT_EQ(img.cols, 4);
  ASSERT_EQ(img.rows, 5);
  const cv::Vec4b bottom_left = img.at<cv::Vec4b>(4, 0);
  const cv::Vec4b top_right = img.at<cv::Vec4b>(0, 3);
  EXPECT_EQ(bottom_left[3], 255);
  EXPECT_EQ(top_right[3], 255);
  EXPECT_EQ(img.at<cv::Vec4b>(0, 0)[3], 0);  // unknown
  // Viridis runs from dark purple (68, 1, 84 RGB) to yellow (253, 231, 37 RGB); OpenCV is BGR.
  EXPECT_NEAR(bottom_left[2], 68, 3);
  EXPECT_NEAR(bottom_left[0], 84, 3);
  EXPECT_NEAR(top_right[2], 253, 3);
  EXPECT_NEAR(top_right[1], 231, 3);
}

TEST(HeatmapPngTest, DefaultScaleIgnoresTheTopPercentOfOutliers) {
  TiledLayer layer(std::nan(""));
  for (int i = 0; i < 200; ++i) layer.At({i, 0}) = i % 10;  // a walked path, values 0..9
  layer.At({0, 1}) = 500.0;                                 // somebody stood here all slot
  layer.At({1, 1}) = 400.0;
  const Heatmap map = RenderHeatmap(layer, GridGeometry(0.2));
  EXPECT_DOUBLE_EQ(map.value_min, 0.0);
  EXPECT_DOUBLE_EQ(map.value_max, 9.0);
  HeatmapOptions fixed;
  fixed.value_max = 1000.0;
  EXPECT_DOUBLE_EQ(RenderHeatmap(layer, GridGeometry(0.2), fixed).value_max, 1000.0);
}

TEST(HeatmapPngTest, ScaleAndLimits) {
  TiledLayer layer(std::nan(""));
  layer.At({0, 0}) = 1.0;
  layer.At({2, 0}) = 2.0;
  HeatmapOptions options;
  options.scale = 4;
  const cv::Mat img = Decode(RenderHeatmap(layer, GridGeometry(0.2), options).png);
  EXPECT_EQ(img.cols, 12);
  EXPECT_EQ(img.rows, 4);
  options.scale = 0;
  EXPECT_THROW(RenderHeatmap(layer, GridGeometry(0.2), options), InvalidInput);
  options.scale = 1;
  options.max_pixels = 2;
  EXPECT_THROW(RenderHeatmap(layer, GridGeometry(0.2), options), InvalidInput);
}

TEST(HeatmapPngTest, LayersSpanningTheWholeIndexRangeAreRefusedNotRendered) {
  TiledLayer layer(std::nan(""));
  layer.At({-2'000'000'000, 0}) = 1.0;
  layer.At({2'000'000'000, 0}) = 2.0;
  EXPECT_THROW(RenderHeatmap(layer, GridGeometry(0.2)), InvalidInput);
}

TEST(HeatmapPngTest, EmptyLayerIsOneTransparentPixel) {
  const Heatmap map = RenderHeatmap(TiledLayer(std::nan("")), GridGeometry(0.2));
  const cv::Mat img = Decode(map.png);
  ASSERT_EQ(img.cols, 1);
  EXPECT_EQ(img.at<cv::Vec4b>(0, 0)[3], 0);
  EXPECT_EQ(map.known_cells, 0);
}

}  // namespace
}  // namespace cleanmap::api
