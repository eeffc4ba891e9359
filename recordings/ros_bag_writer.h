// Writes ROS 1 bags with Debian's rosbag_storage and the ROS message headers: how cleanmap's
// simulator records a mission as a robot's bag (mission_bag.h), and how tests make bags of every
// message layout the reader takes. Compiled as C++17, like ros_bag_file.h. recordings-internal.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "perception/floor/floor_types.h"
#include "perception/laser/laser_scan.h"
#include "perception/lidar/lidar_types.h"
#include "recordings/ros_bag_file.h"

namespace cleanmap::recordings {

enum class BagCompression { kNone, kBz2, kLz4 };

struct NamedTransform {
  std::string parent, child;
  RosTransform transform;
};

// How a PointCloud2 lays out its points.
struct CloudLayout {
  bool intensity = true;
  bool float64 = false;  // x, y, z as float64
  int padding = 0;       // bytes after each point's fields, as drivers add for alignment
};

class RosBagWriter {
 public:
  // InvalidInput if the file cannot be created.
  RosBagWriter(const std::string& path, BagCompression compression);
  ~RosBagWriter();  // closes the bag if Close() was not called
  // Writes the bag's index; InvalidInput if it cannot.
  void Close();
  RosBagWriter(const RosBagWriter&) = delete;
  RosBagWriter& operator=(const RosBagWriter&) = delete;

  // Every message is recorded at its own time `t` (UTC seconds), which is also its header stamp.
  void String(const std::string& topic, double t, const std::string& text);
  void Transforms(const std::string& topic, double t, const std::vector<NamedTransform>& tf);
  void Odometry(const std::string& topic, double t, const std::string& frame,
                const std::string& child, double x, double y, double yaw);
  void Cloud(const std::string& topic, double t, const std::string& frame,
             const perception::LidarCloud& cloud, const CloudLayout& layout = {});
  void Scan(const std::string& topic, double t, const std::string& frame,
            const perception::LaserScan& scan);
  // 32FC1 metres when `metres`, else 16UC1 millimetres.
  void Depth(const std::string& topic, double t, const std::string& frame,
             const perception::DepthImage& depth, bool metres);
  // bgr8 when `bgr`, else rgb8.
  void Color(const std::string& topic, double t, const std::string& frame,
             const perception::ColorImage& color, bool bgr);
  void Compressed(const std::string& topic, double t, const std::string& frame,
                  const std::string& format, const std::string& bytes);
  void CameraInfo(const std::string& topic, double t, const std::string& frame,
                  const perception::CameraIntrinsics& k, int width, int height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cleanmap::recordings
