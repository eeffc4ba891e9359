#include "api/png_writer.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace cleanmap::api {
namespace {

cv::Mat Decode(const std::string& png) {
  return cv::imdecode(std::vector<uint8_t>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
}

TEST(PngWriterTest, PaletteImageDecodesWithAnIndependentDecoder) {
  const std::vector<PaletteEntry> palette = {{0, 0, 0, 0}, {255, 0, 0, 255}, {0, 128, 255, 255}};
  const std::vector<uint8_t> indices = {1, 2, 0,   // top row
                                        2, 1, 1};  // bottom row
  const cv::Mat img = Decode(EncodePalettePng(3, 2, indices, palette));
  ASSERT_EQ(img.type(), CV_8UC4);
  ASSERT_EQ(img.cols, 3);
  ASSERT_EQ(img.rows, 2);
  EXPECT_EQ(img.at<cv::Vec4b>(0, 0), cv::Vec4b(0, 0, 255, 255));    // red, in BGRA
  EXPECT_EQ(img.at<cv::Vec4b>(0, 1), cv::Vec4b(255, 128, 0, 255));  // orange-blue entry
  EXPECT_EQ(img.at<cv::Vec4b>(0, 2)[3], 0);                         // transparent
  EXPECT_EQ(img.at<cv::Vec4b>(1, 0), cv::Vec4b(255, 128, 0, 255));
}

TEST(PngWriterTest, OpaquePaletteHasNoAlphaAndLargeImagesRoundTrip) {
  std::vector<PaletteEntry> grey(256);
  for (int k = 0; k < 256; ++k) grey[k] = {uint8_t(k), uint8_t(k), uint8_t(k), 255};
  std::vector<uint8_t> indices(640 * 480);
  for (size_t k = 0; k < indices.size(); ++k) indices[k] = static_cast<uint8_t>((k * 7919) % 256);
  const cv::Mat img = Decode(EncodePalettePng(640, 480, indices, grey, 6));
  ASSERT_EQ(img.channels(), 3);
  for (int y = 0; y < 480; y += 37) {
    for (int x = 0; x < 640; x += 41) {
      EXPECT_EQ(img.at<cv::Vec3b>(y, x)[0], indices[size_t(y) * 640 + size_t(x)]);
    }
  }
  EXPECT_THROW(EncodePalettePng(2, 2, {1, 2, 3}, grey), std::invalid_argument);
}

}  // namespace
}  // namespace cleanmap::api
