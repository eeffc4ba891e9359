#include "recordings/mission_bag.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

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

// Messages to write, each at its time: a robot's recorder writes them as they come, so a bag is
// in time order and a reader in time order decompresses each chunk once.
class TimeOrderedMessages {
 public:
  void Add(double t, std::function<void(RosBagWriter&)> write) {
    messages_.push_back({t, std::move(write)});
  }
  void WriteAll(RosBagWriter& bag) {
    std::stable_sort(messages_.begin(), messages_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [t, write] : messages_) write(bag);
  }

 private:
  std::vector<std::pair<double, std::function<void(RosBagWriter&)>>> messages_;
};

void AddMounts(const missionlog::MissionLog& log, TimeOrderedMessages& out) {
  const missionlog::MissionLogInfo& info = log.info;
  std::vector<NamedTransform> mounts = {
      {kBase, kLidarFrame, FromIsometry(geometry::RobotFromSensor(info.lidar_mount))},
      {kBase, kFloorFrame, OpticalMount(info.floor_mount)}};
  if (info.laser_mount) {
    mounts.push_back(
        {kBase, kLaserFrame, FromIsometry(geometry::RobotFromSensor(*info.laser_mount))});
  }
  if (info.rgbd_mount) mounts.push_back({kBase, kForwardFrame, OpticalMount(*info.rgbd_mount)});
  out.Add(info.start_t, [mounts, t = info.start_t](RosBagWriter& bag) {
    bag.Transforms(BagTopics{}.tf_static.front(), t, mounts);
  });
}

void AddPoses(const missionlog::MissionLog& log, const MissionBagOptions& options,
              TimeOrderedMessages& out) {
  const std::string tf = BagTopics{}.tf.front(), odometry = BagTopics{}.odometry.front();
  if (options.tf && !log.poses.empty()) {
    // The localisation's world -> odom, once a second over the mission, and odometry's
    // odom -> vehicle at every pose (here the map is the odometry frame).
    const double first = std::min(log.info.start_t, log.poses.front().t);
    const double last = std::max(log.info.end_t, log.poses.back().t);
    for (double t = first;; t = std::min(t + 1.0, last)) {
      out.Add(t, [=](RosBagWriter& bag) {
        bag.Transforms(tf, t, {{kMap, kOdom, Planar(0, 0, 0)}});
      });
      if (t >= last) break;
    }
  }
  for (const maps::Pose& p : log.poses) {
    if (options.tf) {
      out.Add(p.t, [=](RosBagWriter& bag) {
        bag.Transforms(tf, p.t, {{kOdom, kBase, Planar(p.x, p.y, p.yaw)}});
      });
    }
    if (options.odometry) {
      out.Add(p.t, [=](RosBagWriter& bag) {
        bag.Odometry(odometry, p.t, kOdom, kBase, p.x, p.y, p.yaw);
      });
    }
  }
}

perception::DepthImage ReadDepth(const missionlog::MissionLog& log, const std::string& folder,
                                 const std::string& file) {
  const std::string path = missionlog::FramePath(log, folder, file);
  return perception::DecodeDepth(perception::ReadFileBytes(path), path);
}

void AddFloor(const missionlog::MissionLog& log, TimeOrderedMessages& out) {
  if (log.floor.empty()) return;
  const perception::DepthImage first = ReadDepth(log, "floor", log.floor.front().depth);
  out.Add(log.floor.front().t, [&log, w = first.width, h = first.height](RosBagWriter& bag) {
    bag.CameraInfo("/floor_camera/rgb/camera_info", log.floor.front().t, kFloorFrame,
                   log.info.floor_intrinsics, w, h);
  });
  for (const missionlog::FloorFrameRef& f : log.floor) {
    out.Add(f.t, [&log, &f](RosBagWriter& bag) {
      const std::string color =
          perception::ReadFileBytes(missionlog::FramePath(log, "floor", f.color));
      bag.Compressed("/floor_camera/rgb/image_raw/compressed", f.t, kFloorFrame, "png", color);
      bag.Depth("/floor_camera/depth/image_raw", f.t, kFloorFrame, ReadDepth(log, "floor", f.depth),
                /*metres=*/false);
    });
  }
}

void AddForwardCamera(const missionlog::MissionLog& log, TimeOrderedMessages& out) {
  if (log.rgbd.empty()) return;
  const BagTopics topics;
  const perception::DepthImage first = ReadDepth(log, "rgbd", log.rgbd.front().depth);
  out.Add(log.rgbd.front().t, [&log, info = topics.rgbd_info.front(), w = first.width,
                               h = first.height](RosBagWriter& bag) {
    bag.CameraInfo(info, log.rgbd.front().t, kForwardFrame, log.info.rgbd_intrinsics, w, h);
  });
  for (const missionlog::RgbdFrameRef& f : log.rgbd) {
    out.Add(f.t, [&log, &f, topic = topics.rgbd_depth.front()](RosBagWriter& bag) {
      bag.Depth(topic, f.t, kForwardFrame, ReadDepth(log, "rgbd", f.depth), /*metres=*/true);
    });
  }
}

void AddLidarAndLaser(const missionlog::MissionLog& log, TimeOrderedMessages& out) {
  const BagTopics topics;
  for (const missionlog::LidarFrameRef& f : log.lidar) {
    out.Add(f.t, [&log, &f, topic = topics.lidar.front()](RosBagWriter& bag) {
      bag.Cloud(topic, f.t, kLidarFrame,
                perception::ReadCloudFile(missionlog::FramePath(log, "lidar", f.file)));
    });
  }
  if (log.scans.empty()) return;
  auto scans = std::make_shared<missionlog::Scan2dReader>(log);
  for (const missionlog::Scan2dRef& ref : log.scans) {
    out.Add(ref.t, [scans, &ref, topic = topics.laser.front()](RosBagWriter& bag) {
      bag.Scan(topic, ref.t, kLaserFrame, scans->Read(ref));
    });
  }
}

}  // namespace

void CheckBagCompression(const std::string& compression) { ParseCompression(compression); }

void WriteMissionBag(const missionlog::MissionLog& log, const std::string& path,
                     const MissionBagOptions& options) {
  RosBagWriter bag(path, ParseCompression(options.compression));
  TimeOrderedMessages messages;
  if (options.mission_record) {
    messages.Add(log.info.start_t, [&log](RosBagWriter& b) {
      b.String(BagTopics{}.mission.front(), log.info.start_t,
               missionlog::MissionInfoJson(log.info));
    });
  }
  AddMounts(log, messages);
  AddPoses(log, options, messages);
  AddLidarAndLaser(log, messages);
  AddFloor(log, messages);
  AddForwardCamera(log, messages);
  messages.WriteAll(bag);
  bag.Close();
}

}  // namespace cleanmap::recordings
