// A raw VLP-16 capture (libpcap) as a recorded mission: each revolution of the head is one lidar
// frame, at the time of its last firing (as the ROS velodyne driver stamps its scans). A capture
// has no robot poses: the sensor stood still, so the robot stands at the map origin with the lidar
// on its configured mount. Revolutions are decoded again as replay asks for them, in order, so a
// long capture never sits in memory decoded.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "geometry/frames.h"
#include "missionlog/recording.h"
#include "recordings/pcap_capture.h"
#include "recordings/velodyne_decoder.h"

namespace cleanmap::recordings {

struct PcapOptions {
  VelodyneCalibration calibration = DefaultVlp16Calibration();
  Vlp16DecoderOptions decoder;
  std::string site_id = "default", robot = "robot";
  std::string mission_id;  // the file's name without .pcap when empty
  geometry::Extrinsics lidar_mount;
};

class PcapRecording : public missionlog::Recording {
 public:
  // InvalidInput for a file that is not a capture or holds no VLP-16 data packet.
  PcapRecording(const std::string& path, const PcapOptions& options);
  ~PcapRecording() override;

  const missionlog::MissionLogInfo& info() const override { return info_; }
  const std::vector<maps::Pose>& poses() const override { return poses_; }
  std::vector<missionlog::RecordedFrame> Frames() const override;
  perception::LidarCloud ReadLidar(size_t index) override;
  perception::LaserScan ReadScan(size_t index) override;
  missionlog::RecordedRgbdImages ReadRgbd(size_t index) override;
  missionlog::RecordedFloorImages ReadFloor(size_t index, bool keep_png) override;
  std::string Name() const override { return path_; }

 private:
  // Decodes from the start of the capture again (a frame asked for out of order).
  void Rewind();

  std::string path_;
  PcapOptions options_;
  missionlog::MissionLogInfo info_;
  std::vector<maps::Pose> poses_;
  std::vector<double> times_;  // of each revolution
  std::mutex mutex_;
  std::unique_ptr<PcapReader> reader_;
  std::unique_ptr<Vlp16Decoder> decoder_;
  // Revolutions decoded but not yet asked for: replay's workers ask a few frames ahead and not
  // quite in order. Bounded: the oldest go first.
  std::map<size_t, Revolution> pending_;
  size_t decoded_ = 0;  // revolutions decoded since the start
  bool flushed_ = false;
};

// `cleanmap pcap-info`: the capture's packets, its revolutions (times, points, azimuth span,
// completeness), the ring ids seen with each ring's measured elevation, as JSON.
std::string DescribeCaptureJson(const std::string& path, const PcapOptions& options);

}  // namespace cleanmap::recordings
