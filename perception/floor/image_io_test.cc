#include "perception/floor/image_io.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

ColorImage Gradient(int width, int height) {
  ColorImage image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.At(x, y, 0) = static_cast<uint8_t>(x);
      image.At(x, y, 1) = static_cast<uint8_t>(y);
      image.At(x, y, 2) = 200;
    }
  }
  return image;
}

void PutBigEndian(std::string& bytes, size_t at, uint32_t value, int n) {
  for (int i = n - 1; i >= 0; --i, value >>= 8) bytes[at + i] = static_cast<char>(value & 0xFF);
}

std::string Jpeg(int width, int height) {
  std::vector<uint8_t> out;
  cv::imencode(".jpg", cv::Mat(height, width, CV_8UC3, cv::Scalar(40, 90, 160)), out);
  return std::string(out.begin(), out.end());
}

TEST(ImageIoTest, PngRoundTripsColourDepthAndMask) {
  const ColorImage color = Gradient(64, 48);
  EXPECT_EQ(DecodeColor(EncodePng(color), "color").data, color.data);
  DepthImage depth(32, 24, 1234);
  depth.At(3, 4) = 0;
  EXPECT_EQ(DecodeDepth(EncodePng(depth), "depth").data, depth.data);
  MaskImage mask(16, 8);
  mask.At(5, 5) = 255;
  EXPECT_EQ(DecodeMask(EncodePng(mask), "mask").data, mask.data);
}

TEST(ImageIoTest, JpegColourIsAccepted) {
  const ColorImage decoded = DecodeColor(Jpeg(40, 30), "color");
  EXPECT_EQ(decoded.width, 40);
  EXPECT_EQ(decoded.height, 30);
  EXPECT_NEAR(decoded.At(10, 10, 0), 160, 3);  // RGB order, from OpenCV's BGR
}

// Found by fuzz_images in CI: a Sun raster header declaring 1.5 billion columns made OpenCV throw
// out of DecodeColor (and, with other fields, allocate gigabytes).
TEST(ImageIoTest, OtherFormatsAreRefusedBeforeDecoding) {
  const std::string sun_raster("\x59\xa6\x6a\x95\x59\xa6\x6a\x95\x00\x00\x0a\x00\x00\x00\x00\x01",
                               16);
  EXPECT_THROW(DecodeColor(sun_raster + std::string(18, '\0'), "color"), InvalidInput);
  EXPECT_THROW(DecodeColor("P6\n100000 100000\n255\n", "color"), InvalidInput);
  EXPECT_THROW(DecodeDepth("BM" + std::string(60, '\x7f'), "depth"), InvalidInput);
}

TEST(ImageIoTest, DeclaredSizesBeyondTheBoundAreRefused) {
  std::string png = EncodePng(Gradient(8, 8));
  PutBigEndian(png, 16, 60000, 4);  // IHDR width
  try {
    DecodeColor(png, "color");
    FAIL() << "a 60000-column PNG was decoded";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("60000 x 8"), std::string::npos) << e.what();
  }
  std::string jpeg = Jpeg(16, 16);
  const size_t sof = jpeg.find("\xFF\xC0");
  ASSERT_NE(sof, std::string::npos);
  PutBigEndian(jpeg, sof + 5, 5000, 2);  // height
  PutBigEndian(jpeg, sof + 7, 5000, 2);  // width
  EXPECT_THROW(DecodeColor(jpeg, "color"), InvalidInput);
}

TEST(ImageIoTest, TruncatedAndMislabelledImagesAreInvalidInput) {
  const std::string png = EncodePng(Gradient(32, 32));
  EXPECT_THROW(DecodeColor(png.substr(0, 40), "color"), InvalidInput);
  EXPECT_THROW(DecodeColor("", "color"), InvalidInput);
  std::string shrunk = png;
  PutBigEndian(shrunk, 16, 2, 4);  // IHDR says 2 wide, the CRC no longer matches
  EXPECT_THROW(DecodeColor(shrunk, "color"), InvalidInput);
  EXPECT_THROW(DecodeDepth(png, "depth"), InvalidInput);  // 8-bit colour is not depth
}

}  // namespace
}  // namespace cleanmap::perception
