#include "perception/floor/image_io.h"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

cv::Mat Decode(const std::string& bytes, const std::string& what) {
  if (bytes.empty()) throw InvalidInput(what + " is empty");
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat image = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InvalidInput(what + " is not a readable image (PNG expected)");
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace cleanmap::perception
