// A mission log written as the ROS 1 bag a robot would have recorded of the same mission: the
// simulator's `--bag` (`cleanmap sim --bag`), so that one simulated mission exists both ways and
// replaying either gives the same store. Topics and frames are BagTopics' defaults (the FLOBOT
// names): the lidar's PointCloud2, the laser's LaserScan, the floor camera's colour as PNG
// CompressedImage and depth as 16UC1 Image, the forward camera's depth as 32FC1 Image, camera_info
// for both, the mounts on /tf_static, the poses on /tf (world -> odom -> vehicle) and /odom, and
// the mission's record (site, zones, times) on /cleanmap/mission.
#pragma once

#include <string>

#include "missionlog/mission_log.h"

namespace cleanmap::recordings {

struct MissionBagOptions {
  std::string compression = "none";  // none, bz2 or lz4
  bool tf = true;                    // poses on /tf
  bool odometry = true;              // poses on /odom
  bool mission_record = true;        // /cleanmap/mission
};

// InvalidInput unless `compression` is none, bz2 or lz4.
void CheckBagCompression(const std::string& compression);

// InvalidInput for an unknown compression or a file that cannot be written.
void WriteMissionBag(const missionlog::MissionLog& log, const std::string& path,
                     const MissionBagOptions& options = {});

}  // namespace cleanmap::recordings
