// Detections reach the server out of order: detectors run at different rates and with different
// latencies, and HTTP requests overtake each other. The tracker wants them in time order, so
// frames wait here for a short window and leave sorted by time. A frame that arrives after later
// frames have already left is released at once (the tracker applies it at its current time)
// and counted as late.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cleanmap::perception {

// One frame of one detector: everything it saw at time t.
struct DetectionFrame {
  std::string detector;
  double t = 0;                                           // seconds
  std::vector<Eigen::Vector2d> z;                         // as the detector's model expects
  Eigen::Vector3d sensor_pose = Eigen::Vector3d::Zero();  // polar detectors: x, y, yaw
  std::vector<int64_t> tags;                              // optional, one per detection
};

struct ReorderConfig {
  double window_s = 0.5;     // a frame waits until a frame this much newer has arrived
  size_t max_frames = 4096;  // beyond this many waiting frames the oldest leave early
};

class ReorderBuffer {
 public:
  // Throws InvalidInput for a negative window or max_frames = 0.
  explicit ReorderBuffer(const ReorderConfig& config);

  // Adds a frame (merged with a waiting frame of the same detector and time) and returns the
  // frames that are due, oldest first.
  std::vector<DetectionFrame> Push(DetectionFrame frame);
  // Everything still waiting, oldest first (at the end of a mission).
  std::vector<DetectionFrame> Flush();

  size_t waiting() const { return frames_.size(); }
  int64_t late_frames() const { return late_; }

 private:
  std::vector<DetectionFrame> Release(double up_to);

  ReorderConfig config_;
  std::map<std::pair<double, std::string>, DetectionFrame> frames_;
  double newest_ = -1e300;    // newest time seen
  double released_ = -1e300;  // newest time released
  int64_t late_ = 0;
};

}  // namespace cleanmap::perception
