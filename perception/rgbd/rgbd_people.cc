#include "perception/rgbd/rgbd_people.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/errors.h"

namespace cleanmap::perception {

std::vector<ColouredPoint> ColouredPoints(const RgbdFrame& frame) {
  const DepthImage& depth = frame.depth;
  const bool colour = !frame.color.empty();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<ColouredPoint> points;
  points.reserve(depth.data.size());
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const uint16_t mm = depth.At(u, v);
      ColouredPoint q{nan, nan, nan};
      if (mm > 0) {
        const Eigen::Vector3d p = BackProject(frame.intrinsics, u, v, mm / 1000.0);
        q = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
      }
      if (colour) {
        q.r = frame.color.At(u, v, 0);
        q.g = frame.color.At(u, v, 1);
        q.b = frame.color.At(u, v, 2);
      }
      points.push_back(q);
    }
  }
  return points;
}

RgbdFrame FrameFromOrganisedCloud(std::span<const ColouredPoint> points, int width, int height,
                                  bool colour) {
  if (width < 2 || height < 2 ||
      points.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    throw InvalidInput("an organised cloud of width x height points is needed (an RGB-D frame)");
  }
  RgbdFrame frame{DepthImage(width, height), colour ? ColorImage(width, height) : ColorImage(), {}};
  Eigen::Matrix2d au = Eigen::Matrix2d::Zero(), av = au;
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = bu;
  int with_depth = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const ColouredPoint& p = points[static_cast<size_t>(v) * width + u];
      if (colour) {
        frame.color.At(u, v, 0) = p.r;
        frame.color.At(u, v, 1) = p.g;
        frame.color.At(u, v, 2) = p.b;
      }
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && p.z > 0 && p.z < 65.0f)) continue;
      frame.depth.At(u, v) = static_cast<uint16_t>(std::lround(p.z * 1000));
      const Eigen::Vector2d xu(p.x / p.z, 1), xv(p.y / p.z, 1);
      au += xu * xu.transpose();
      bu += xu * u;
      av += xv * xv.transpose();
      bv += xv * v;
      ++with_depth;
    }
  }
  if (with_depth < 100) throw InvalidInput("the cloud has too few points with depth");
  const Eigen::Vector2d fu = au.ldlt().solve(bu), fv = av.ldlt().solve(bv);
  frame.intrinsics = {fu[0], fv[0], fu[1], fv[1]};
  if (!(frame.intrinsics.fx > 0 && frame.intrinsics.fy > 0)) {
    throw InvalidInput("the cloud's points are not those of a camera's pixels");
  }
  return frame;
}

ColorImage DrawRgbdPeople(const RgbdFrame& frame, const RgbdPeople& people) {
  const DepthImage& depth = frame.depth;
  cv::Mat picture(depth.height, depth.width, CV_8UC3);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const uint16_t mm = depth.At(u, v);  // 0.5 m white to 8 m dark grey; none black
      const int grey = mm == 0 ? 0 : std::clamp(255 - (static_cast<int>(mm) - 500) / 38, 40, 255);
      picture.at<cv::Vec3b>(v, u) = cv::Vec3b::all(static_cast<uint8_t>(grey));
    }
  }
  const auto& k = frame.intrinsics;
  for (const UpperBody& b : people.upper_bodies.detections) {
    cv::rectangle(picture, cv::Rect(b.u, b.v, b.side, b.side), cv::Scalar(40, 220, 40), 2);
    char label[48];
    std::snprintf(label, sizeof label, "%.2f  %.1f m", b.score, b.position.z());
    cv::putText(picture, label, cv::Point(b.u + 3, std::max(12, b.v + 16)),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 160, 255), 2);
  }
  for (const LegPair& p : people.legs.pairs) {
    const cv::Point at(static_cast<int>(k.fx * p.position.x() / p.position.z() + k.cx),
                       static_cast<int>(k.fy * p.position.y() / p.position.z() + k.cy));
    cv::drawMarker(picture, at, cv::Scalar(255, 60, 60), cv::MARKER_CROSS, 20, 3);
  }
  ColorImage out(depth.width, depth.height);
  std::memcpy(out.data.data(), picture.data, out.data.size());  // RGB order as drawn
  return out;
}

RgbdPeople DetectRgbdPeople(const RgbdFrame& frame, const DepthTemplate& upper_body,
                            const RgbdPeopleConfig& config) {
  if (frame.depth.empty()) throw InvalidInput("the depth image is empty");
  if (!frame.color.empty() &&
      (frame.color.width != frame.depth.width || frame.color.height != frame.depth.height)) {
    throw InvalidInput("the colour image must have the depth image's size (" +
                       std::to_string(frame.depth.width) + "x" +
                       std::to_string(frame.depth.height) + "), registered to it");
  }
  RgbdPeople people;
  people.upper_bodies =
      DetectUpperBodies(frame.depth, frame.intrinsics, upper_body, config.upper_body);
  if (config.find_legs) people.legs = DetectRgbdLegs(ColouredPoints(frame), config.legs);
  return people;
}

}  // namespace cleanmap::perception
