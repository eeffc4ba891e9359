#include "recordings/mission_bag.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "common/errors.h"
#include "perception/floor/image_io.h"
#include "perception/lidar/cloud_io.h"
#include "recordings/bag_topics.h"
#include "recordings/ros_bag_writer.h"

namespace cleanmap::recordings {
namespace {

constexpr const char* kMap = "world";
constexpr const char* kOdom = "odom";
constexpr const char* kBase = "vehicle";
constexpr const char* kLidarFrame = "velodyne";
constexpr const char* kLaserFrame = "laser";
constexpr const char* kFloorFrame = "floor_camera_optical_frame";
constexpr const char* kForwardFrame = "camera_2_depth_optical_frame";

RosTransform FromIsometry(const Eigen::Isometry3d& m) {
  const Eigen::Quaterniond q(m.linear());
  const Eigen::Vector3d& p = m.translation();
  return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
}

// A camera's image frame is its optical frame (z forward), as camera drivers publish it.
RosTransform OpticalMount(const geometry::Extrinsics& body) {
  Eigen::Isometry3d m = geometry::RobotFromSensor(body);
  m.linear() = m.linear() * perception::BodyFromOptical();
  return FromIsometry(m);
}

RosTransform Planar(double x, double y, double yaw) {
  return {x, y, 0, 0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
}

BagCompression ParseCompression(const std::string& name) {
  if (name == "none") return BagCompression::kNone;
  if (name == "bz2") return BagCompression::kBz2;
  if (name == "lz4") return BagCompression::kLz4;
  throw InvalidInput("bag compression must be none, bz2 or lz4, not \"" + name + "\"");
}

void WriteMounts(const missionlog::MissionLog& log, RosBagWriter& bag) {
  const missionlog::MissionLogInfo& info = log.info;
  std::vector<NamedTransform> mounts = {
      {kBase, kLidarFrame, FromIsometry(geometry::RobotFromSensor(info.lidar_mount))},
      {kBase, kFloorFrame, OpticalMount(info.floor_mount)}};
  if (info.laser_mount) {
    mounts.push_back(
        {kBase, kLaserFrame, FromIsometry(geometry::RobotFromSensor(*info.laser_mount))});
  }
  if (info.rgbd_mount) mounts.push_back({kBase, kForwardFrame, OpticalMount(*info.rgbd_mount)});
  bag.Transforms(BagTopics{}.tf_static.front(), info.start_t, mounts);
}

void WritePoses(const missionlog::MissionLog& log, const MissionBagOptions& options,
                RosBagWriter& bag) {
  const BagTopics topics;
  if (options.tf && !log.poses.empty()) {
    // The localisation's world -> odom, once a second over the mission, and odometry's
    // odom -> vehicle at every pose (here the map is the odometry frame).
    const double first = std::min(log.info.start_t, log.poses.front().t);
    const double last = std::max(log.info.end_t, log.poses.back().t);
    for (double t = first;; t = std::min(t + 1.0, last)) {
      bag.Transforms(topics.tf.front(), t, {{kMap, kOdom, Planar(0, 0, 0)}});
      if (t >= last) break;
    }
  }
  for (const maps::Pose& p : log.poses) {
    if (options.tf)
      bag.Transforms(topics.tf.front(), p.t, {{kOdom, kBase, Planar(p.x, p.y, p.yaw)}});
    if (options.odometry) bag.Odometry(topics.odometry.front(), p.t, kOdom, kBase, p.x, p.y, p.yaw);
  }
}

void WriteFloor(const missionlog::MissionLog& log, RosBagWriter& bag) {
  bool first = true;
  for (const missionlog::FloorFrameRef& f : log.floor) {
    const std::string color =
        perception::ReadFileBytes(missionlog::FramePath(log, "floor", f.color));
    const std::string depth_path = missionlog::FramePath(log, "floor", f.depth);
    const perception::DepthImage depth =
        perception::DecodeDepth(perception::ReadFileBytes(depth_path), depth_path);
    if (first) {
      bag.CameraInfo("/floor_camera/rgb/camera_info", f.t, kFloorFrame, log.info.floor_intrinsics,
                     depth.width, depth.height);
      first = false;
    }
    bag.Compressed("/floor_camera/rgb/image_raw/compressed", f.t, kFloorFrame, "png", color);
    bag.Depth("/floor_camera/depth/image_raw", f.t, kFloorFrame, depth, /*metres=*/false);
  }
}

void WriteForwardCamera(const missionlog::MissionLog& log, RosBagWriter& bag) {
  const BagTopics topics;
  bool first = true;
  for (const missionlog::RgbdFrameRef& f : log.rgbd) {
    const std::string path = missionlog::FramePath(log, "rgbd", f.depth);
    const perception::DepthImage depth =
        perception::DecodeDepth(perception::ReadFileBytes(path), path);
    if (first) {
      bag.CameraInfo(topics.rgbd_info.front(), f.t, kForwardFrame, log.info.rgbd_intrinsics,
                     depth.width, depth.height);
      first = false;
    }
    bag.Depth(topics.rgbd_depth.front(), f.t, kForwardFrame, depth, /*metres=*/true);
  }
}

}  // namespace

void CheckBagCompression(const std::string& compression) { ParseCompression(compression); }

void WriteMissionBag(const missionlog::MissionLog& log, const std::string& path,
                     const MissionBagOptions& options) {
  RosBagWriter bag(path, ParseCompression(options.compression));
  const BagTopics topics;
  if (options.mission_record) {
    bag.String(topics.mission.front(), log.info.start_t, missionlog::MissionInfoJson(log.info));
  }
  WriteMounts(log, bag);
  WritePoses(log, options, bag);
  for (const missionlog::LidarFrameRef& f : log.lidar) {
    bag.Cloud(topics.lidar.front(), f.t, kLidarFrame,
              perception::ReadCloudFile(missionlog::FramePath(log, "lidar", f.file)));
  }
  if (!log.scans.empty()) {
    missionlog::Scan2dReader scans(log);
    for (const missionlog::Scan2dRef& ref : log.scans) {
      bag.Scan(topics.laser.front(), ref.t, kLaserFrame, scans.Read(ref));
    }
  }
  WriteFloor(log, bag);
  WriteForwardCamera(log, bag);
  bag.Close();
}

}  // namespace cleanmap::recordings
