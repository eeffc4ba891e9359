#include "perception/floor/image_io.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "common/errors.h"
#include "common/input_files.h"

namespace cleanmap::perception {
namespace {

struct ImageSize {
  uint32_t width = 0, height = 0;
};

uint32_t BigEndian(const std::string& b, size_t at, int n) {
  uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = v << 8 | static_cast<uint8_t>(b[at + i]);
  return v;
}

// The first chunk of a PNG is IHDR (width, height big-endian at bytes 16 and 20).
std::optional<ImageSize> PngSize(const std::string& b) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  if (b.size() < 24 || b.compare(0, 8, kSignature) != 0 || b.compare(12, 4, "IHDR") != 0) {
    return std::nullopt;
  }
  return ImageSize{BigEndian(b, 16, 4), BigEndian(b, 20, 4)};
}

// A JPEG's size is in its start-of-frame segment (SOF0..SOF15 but DHT C4, JPG C8, DAC CC):
// walk the segments from SOI until one is found.
std::optional<ImageSize> JpegSize(const std::string& b) {
  if (b.size() < 4 || static_cast<uint8_t>(b[0]) != 0xFF || static_cast<uint8_t>(b[1]) != 0xD8) {
    return std::nullopt;
  }
  size_t at = 2;
  while (at + 4 <= b.size()) {
    if (static_cast<uint8_t>(b[at]) != 0xFF) return std::nullopt;
    const uint8_t marker = static_cast<uint8_t>(b[at + 1]);
    const uint32_t length = BigEndian(b, at + 2, 2);
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof && at + 9 <= b.size())
      return ImageSize{BigEndian(b, at + 7, 2), BigEndian(b, at + 5, 2)};
    if (length < 2) return std::nullopt;
    at += 2 + length;
  }
  return std::nullopt;
}

// Only PNG and JPEG are accepted, and their declared size is checked before OpenCV allocates:
// OpenCV's other decoders (Sun raster, PxM, TIFF, ...) trust header fields an upload controls.
ImageSize CheckedSize(const std::string& bytes, const std::string& what) {
  std::optional<ImageSize> size = PngSize(bytes);
  if (!size) size = JpegSize(bytes);
  if (!size) throw InvalidInput(what + " is not a PNG or JPEG image");
  if (size->width == 0 || size->height == 0 || size->width > kMaxImageSide ||
      size->height > kMaxImageSide ||
      uint64_t{size->width} * size->height > uint64_t{kMaxImagePixels}) {
    throw InvalidInput(what + " is " + std::to_string(size->width) + " x " +
                       std::to_string(size->height) + " pixels; at most " +
                       std::to_string(kMaxImageSide) + " a side and " +
                       std::to_string(kMaxImagePixels) + " pixels are accepted");
  }
  return *size;
}

cv::Mat Decode(const std::string& bytes, const std::string& what) {
  if (bytes.empty()) throw InvalidInput(what + " is empty");
  const ImageSize declared = CheckedSize(bytes, what);
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat image;
  try {
    image = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InvalidInput(what + " could not be decoded: " + e.what());
  }
  if (image.empty()) throw InvalidInput(what + " is not a readable PNG or JPEG image");
  if (static_cast<uint32_t>(image.cols) != declared.width ||
      static_cast<uint32_t>(image.rows) != declared.height) {
    throw InvalidInput(what + " decoded to a size its header does not declare");
  }
  return image;
}

std::string Encode(const cv::Mat& image) {
  std::vector<uint8_t> out;
  cv::imencode(".png", image, out);
  return std::string(out.begin(), out.end());
}

}  // namespace

ColorImage DecodeColor(const std::string& bytes, const std::string& what) {
  cv::Mat m = Decode(bytes, what);
  if (m.depth() != CV_8U) throw InvalidInput(what + " must be an 8-bit colour image");
  if (m.channels() == 1) {
    cv::cvtColor(m, m, cv::COLOR_GRAY2RGB);
  } else if (m.channels() == 3) {
    cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
  } else if (m.channels() == 4) {
    cv::cvtColor(m, m, cv::COLOR_BGRA2RGB);
  } else {
    throw InvalidInput(what + " has " + std::to_string(m.channels()) + " channels");
  }
  ColorImage c(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) std::memcpy(c.Row(y), m.ptr(y), static_cast<size_t>(m.cols) * 3);
  return c;
}

DepthImage DecodeDepth(const std::string& bytes, const std::string& what) {
  const cv::Mat m = Decode(bytes, what);
  if (m.depth() != CV_16U || m.channels() != 1) {
    throw InvalidInput(what + " must be a 16-bit single-channel image of millimetres (got " +
                       std::to_string(8 * static_cast<int>(m.elemSize1())) + "-bit, " +
                       std::to_string(m.channels()) + " channel(s))");
  }
  DepthImage d(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) {
    std::memcpy(d.Row(y), m.ptr(y), static_cast<size_t>(m.cols) * sizeof(uint16_t));
  }
  return d;
}

MaskImage DecodeMask(const std::string& bytes, const std::string& what) {
  cv::Mat m = Decode(bytes, what);
  if (m.channels() > 1)
    cv::cvtColor(m, m, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  MaskImage mask(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      const bool on = m.depth() == CV_16U ? m.at<uint16_t>(y, x) != 0 : m.at<uint8_t>(y, x) != 0;
      mask.At(x, y) = on ? 255 : 0;
    }
  }
  return mask;
}

std::string EncodePng(const MaskImage& mask) {
  return Encode(cv::Mat(mask.height, mask.width, CV_8U, const_cast<uint8_t*>(mask.data.data())));
}

std::string EncodePng(const ColorImage& color) {
  cv::Mat bgr;
  cv::cvtColor(cv::Mat(color.height, color.width, CV_8UC3, const_cast<uint8_t*>(color.data.data())),
               bgr, cv::COLOR_RGB2BGR);
  return Encode(bgr);
}

std::string EncodePng(const DepthImage& depth) {
  return Encode(
      cv::Mat(depth.height, depth.width, CV_16U, const_cast<uint16_t*>(depth.data.data())));
}

std::string ReadFileBytes(const std::string& path) {
  RequireInputFile(path, kMaxFrameFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace cleanmap::perception
