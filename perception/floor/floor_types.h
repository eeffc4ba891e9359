// Images and camera model of the floor-facing RGB-D pipeline, without OpenCV in the interface.
//
// Camera frame (optical, as images are): x right, y down, z forward along the optical axis, metres.
// The camera's extrinsics are given for its body frame (x forward, y left, z up, the ROS
// `camera_link` convention, frames.h); the fixed rotation from optical to body is applied here.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace cleanmap::perception {

// Row-major, `channels` interleaved values per pixel.
template <typename T, int kChannels>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, T fill = T{})
      : width(w), height(h), data(static_cast<size_t>(w) * h * kChannels, fill) {}
  bool empty() const { return width == 0 || height == 0; }
  T* Row(int y) { return data.data() + static_cast<size_t>(y) * width * kChannels; }
  const T* Row(int y) const { return data.data() + static_cast<size_t>(y) * width * kChannels; }
  T& At(int x, int y, int c = 0) { return Row(y)[x * kChannels + c]; }
  T At(int x, int y, int c = 0) const { return Row(y)[x * kChannels + c]; }
};

using ColorImage = Image<uint8_t, 3>;   // 8-bit RGB
using DepthImage = Image<uint16_t, 1>;  // millimetres along the optical axis, 0 = no return
using MaskImage = Image<uint8_t, 1>;    // 0 or 255

struct CameraIntrinsics {
  double fx = 525.0, fy = 525.0;  // pixels
  double cx = 319.5, cy = 239.5;
};

// Axial depth noise, sigma(z) = a + b (z - z0)^2 metres: structured-light sensors by default.
struct DepthNoiseModel {
  double a = 0.0012, b = 0.0019, z0 = 0.4;
  double Sigma(double z) const { return a + b * (z - z0) * (z - z0); }
};

// Body-from-optical rotation: optical z (forward) is body x, optical x (right) is body -y,
// optical y (down) is body -z.
inline Eigen::Matrix3d BodyFromOptical() {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return r;
}

// The camera-frame point of pixel (u, v) at depth z (metres).
inline Eigen::Vector3d BackProject(const CameraIntrinsics& k, double u, double v, double z) {
  return {(u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z};
}

}  // namespace cleanmap::perception
