#include "perception/rgbd/rgbd_people.h"

#include <limits>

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
