// A ROS 1 bag as a recorded mission (missionlog/recording.h), so `cleanmap replay FILE.bag` puts it
// through the same pipeline as a mission log or a live robot.
//
// Frames: the sensor topics of BagTopics, each message at its header's stamp. The robot's poses:
// the tf tree's map -> base transform at every time the robot's own link was published (tf2
// interpolates the other links in time), else nav_msgs/Odometry, else the robot stood at the map's
// origin. Sensor mounts: base -> the messages' frame in the tf tree (a camera's "*optical*" frame
// turned into its body frame, frames.h), else the mission's own record, else the configured mounts.
// The bag is read once in full when opened: a corrupt chunk fails then, before anything is stored.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "geometry/frames.h"
#include "missionlog/recording.h"
#include "perception/floor/floor_types.h"
#include "recordings/bag_topics.h"

namespace cleanmap::recordings {

class RosBagFile;

// What a bag cannot say for itself.
struct BagOptions {
  BagTopics topics;
  // For a bag without cleanmap's mission record: the site and robot, and the mission's id (the
  // file's name without .bag when empty).
  std::string site_id = "default";
  std::string robot = "robot";
  std::string mission_id;
  // Sensors the tf tree does not place, and cameras without camera_info: the server's settings.
  geometry::Extrinsics lidar_mount, laser_mount, floor_mount, rgbd_mount;
  perception::CameraIntrinsics floor_intrinsics, rgbd_intrinsics;
  double pairing_window_s = 0.05;  // a colour frame and a depth frame this close are one frame
  // Off for bag-info: a bag with no sensor topic cleanmap reads is still described.
  bool require_sensor_topic = true;
};

class BagRecording : public missionlog::Recording {
 public:
  // UnreadableRecording for a bag that cannot be read; InvalidInput for a bag with no sensor
  // topic cleanmap knows.
  BagRecording(const std::string& path, const BagOptions& options);
  ~BagRecording() override;

  const missionlog::MissionLogInfo& info() const override { return info_; }
  const std::vector<maps::Pose>& poses() const override { return poses_; }
  std::vector<missionlog::RecordedFrame> Frames() const override;
  perception::LidarCloud ReadLidar(size_t index) override;
  perception::LaserScan ReadScan(size_t index) override;
  missionlog::RecordedRgbdImages ReadRgbd(size_t index) override;
  missionlog::RecordedFloorImages ReadFloor(size_t index, bool keep_png) override;
  std::string Name() const override { return path_; }

  // `cleanmap bag-info`: the topics with their types, counts and times, and how this bag is read
  // (the topic of each sensor, the pose source, each mount's source), as JSON.
  std::string DescribeJson() const;

 private:
  struct Chosen {  // the topic used for each sensor, "" for none
    std::string lidar, laser, rgbd_depth, rgbd_color, rgbd_info, floor_color, floor_depth,
        floor_info, odometry, mission;
  };
  struct Pair {  // a frame made of two topics' messages; colour -1 for none
    double t;
    size_t depth;
    long color;
  };
  void ChooseTopics();
  void Index();
  void ReadInfo();
  void ReadPoses();
  void ReadMounts();
  void PairFrames();
  // The mount of a sensor whose messages are in `frame`, recorded where it came from.
  geometry::Extrinsics MountOf(const std::string& sensor, const std::string& frame,
                               const geometry::Extrinsics& recorded, bool has_record,
                               const geometry::Extrinsics& fallback);

  std::string path_;
  BagOptions options_;
  std::unique_ptr<RosBagFile> bag_;
  Chosen chosen_;
  std::string map_frame_, base_frame_, pose_source_;
  std::string problem_;  // why the bag would not replay, for bag-info
  std::vector<std::pair<std::string, std::string>> mount_sources_;  // sensor, where from
  missionlog::MissionLogInfo info_;
  bool has_mission_record_ = false;
  std::vector<maps::Pose> poses_;
  std::vector<Pair> floor_, rgbd_;
};

}  // namespace cleanmap::recordings
