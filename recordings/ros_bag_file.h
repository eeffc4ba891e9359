// A ROS 1 bag opened for reading, through Debian's ROS 1 libraries (rosbag_storage reads the file,
// its chunks and their bz2 or lz4 compression; roscpp_serialization and the sensor_msgs,
// nav_msgs, tf2_msgs and std_msgs headers decode the messages; tf2's BufferCore keeps the
// transform tree and interpolates it in time; cv_bridge converts raw image encodings). What is
// left here is turning those messages into cleanmap's own types.
//
// Compiled as C++17, like everything that includes ROS 1 message headers (their allocator
// rebinding is gone from C++20's standard library), so this header holds only types that build
// in both. recordings-internal.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "perception/floor/floor_types.h"
#include "perception/laser/laser_scan.h"
#include "perception/lidar/lidar_types.h"

namespace cleanmap::recordings {

struct RosTransform {
  double x = 0, y = 0, z = 0;
  double qx = 0, qy = 0, qz = 0, qw = 1;
};

struct BagTopicStats {
  std::string topic, type;
  size_t count = 0;
  double first = 0, last = 0;  // record times, UTC seconds
};

// A message of a sensor topic: its header's time (the record time if the header has none) and
// frame.
struct BagMessage {
  double t = 0;
  std::string frame;
};

struct BagPose {
  double t = 0, x = 0, y = 0, yaw = 0;
};

// What to read in full when the bag is indexed.
struct BagIndexRequest {
  std::set<std::string> sensor_topics;  // headers read, bytes checked
  std::set<std::string> tf_topics, static_tf_topics, odometry_topics, camera_info_topics;
  std::set<std::string> string_topics;  // std_msgs/String: the first message kept
};

class RosBagFile {
 public:
  // UnreadableRecording (missionlog/recording.h) for a missing, truncated, unindexed or corrupt
  // bag.
  explicit RosBagFile(const std::string& path);
  ~RosBagFile();
  RosBagFile(const RosBagFile&) = delete;
  RosBagFile& operator=(const RosBagFile&) = delete;

  const std::string& path() const { return path_; }
  std::vector<BagTopicStats> Topics() const;
  std::string TypeOf(const std::string& topic) const;  // "" for a topic the bag lacks

  // Reads every message of the requested topics once: a corrupt chunk is found now, before
  // anything is stored (UnreadableRecording).
  void Index(const BagIndexRequest& request);
  const std::vector<BagMessage>& Messages(const std::string& topic) const;
  std::optional<std::string> FirstString(const std::string& topic) const;
  std::optional<perception::CameraIntrinsics> Intrinsics(const std::string& topic) const;
  std::vector<BagPose> Odometry(const std::string& topic) const;

  // The tf tree as the bag published it.
  bool HasFrame(const std::string& frame) const;
  // `frame`'s parent in the tf tree, if it has one.
  std::optional<std::string> Parent(const std::string& frame) const;
  // Times at which `child`'s transform to its parent was published (not a static one).
  std::vector<double> TfTimes(const std::string& child) const;
  // At `t`, or the latest when `t` is 0.
  std::optional<RosTransform> Lookup(const std::string& target, const std::string& source,
                                     double t) const;

  // One message of a sensor topic, decoded; safe from several threads. InvalidInput for a
  // message that cannot be used (an unknown encoding, fields that do not fit), UnreadableRecording
  // when the bag cannot be read.
  perception::LidarCloud ReadCloud(const std::string& topic, size_t index);
  perception::LaserScan ReadScan(const std::string& topic, size_t index);
  perception::DepthImage ReadDepth(const std::string& topic, size_t index);
  // The colour, and the PNG or JPEG bytes it was recorded as (empty for a raw Image).
  perception::ColorImage ReadColor(const std::string& topic, size_t index, std::string* compressed);

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cleanmap::recordings
