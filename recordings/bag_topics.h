// Which topics of a ROS 1 bag are which of cleanmap's sensors, and which tf frames are the map and
// the robot. Each entry lists candidates, the first one the bag has wins. The defaults are the
// names the FLOBOT launch files use (flobot_tracker.launch: the lidar's cloud remapped to
// /scan_float_intensity, the laser's /scan, the forward RGB-D camera under /camera_2, the tracker's
// target frame "world" and base frame "vehicle"), then the common ROS names. FLOBOT publishes no
// floor-camera topic in those files, so its defaults are cleanmap's own (/floor_camera/...).
//
// A topics file (JSON) replaces any of them: {"lidar": "/points", "base_frames": ["base_link"]}.
#pragma once

#include <string>
#include <vector>

namespace cleanmap::recordings {

struct BagTopics {
  std::vector<std::string> lidar{"/scan_float_intensity", "/velodyne_points"};
  std::vector<std::string> laser{"/scan"};
  std::vector<std::string> rgbd_depth{"/camera_2/depth/image", "/camera_2/depth/image_raw",
                                      "/camera_2/depth/image_raw/compressedDepth"};
  std::vector<std::string> rgbd_color{"/camera_2/rgb/image_rect_color", "/camera_2/rgb/image_raw"};
  std::vector<std::string> rgbd_info{"/camera_2/depth/camera_info"};
  std::vector<std::string> floor_color{"/floor_camera/rgb/image_raw",
                                       "/floor_camera/rgb/image_raw/compressed"};
  std::vector<std::string> floor_depth{"/floor_camera/depth/image_raw",
                                       "/floor_camera/depth/image_raw/compressedDepth"};
  std::vector<std::string> floor_info{"/floor_camera/rgb/camera_info"};
  std::vector<std::string> odometry{"/odom"};
  std::vector<std::string> tf{"/tf"};
  std::vector<std::string> tf_static{"/tf_static"};
  // std_msgs/String with the mission's mission.json (missionlog/mission_log.h), as cleanmap's
  // simulator records it; a robot that publishes none gets the site and mission named by options.
  std::vector<std::string> mission{"/cleanmap/mission"};
  std::vector<std::string> map_frames{"world", "map", "odom"};
  std::vector<std::string> base_frames{"vehicle", "base_link", "base_footprint"};
};

// InvalidInput naming the file and the member for a file that is not such an object.
BagTopics ReadBagTopics(const std::string& path);
std::string BagTopicsJson(const BagTopics& topics);

}  // namespace cleanmap::recordings
