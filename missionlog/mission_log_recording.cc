#include "missionlog/mission_log_recording.h"

#include "perception/floor/image_io.h"
#include "perception/lidar/cloud_io.h"

namespace cleanmap::missionlog {

MissionLogRecording::MissionLogRecording(const MissionLog& log) : log_(log) {
  if (!log.scans.empty()) scans_ = std::make_unique<Scan2dReader>(log);
}

std::vector<RecordedFrame> MissionLogRecording::Frames() const {
  std::vector<RecordedFrame> frames;
  for (size_t k = 0; k < log_.lidar.size(); ++k)
    frames.push_back({log_.lidar[k].t, Sensor::kLidar, k});
  for (size_t k = 0; k < log_.floor.size(); ++k)
    frames.push_back({log_.floor[k].t, Sensor::kFloor, k});
  for (size_t k = 0; k < log_.scans.size(); ++k)
    frames.push_back({log_.scans[k].t, Sensor::kLaser, k});
  for (size_t k = 0; k < log_.rgbd.size(); ++k)
    frames.push_back({log_.rgbd[k].t, Sensor::kRgbd, k});
  return frames;
}

perception::LidarCloud MissionLogRecording::ReadLidar(size_t index) {
  return perception::ReadCloudFile(FramePath(log_, "lidar", log_.lidar.at(index).file));
}

perception::LaserScan MissionLogRecording::ReadScan(size_t index) {
  std::lock_guard lock(scans_mutex_);
  return scans_->Read(log_.scans.at(index));
}

RecordedRgbdImages MissionLogRecording::ReadRgbd(size_t index) {
  const std::string depth = FramePath(log_, "rgbd", log_.rgbd.at(index).depth);
  return {perception::DecodeDepth(perception::ReadFileBytes(depth), depth), {}};
}

RecordedFloorImages MissionLogRecording::ReadFloor(size_t index, bool keep_png) {
  const FloorFrameRef& ref = log_.floor.at(index);
  const std::string color = FramePath(log_, "floor", ref.color);
  const std::string depth = FramePath(log_, "floor", ref.depth);
  RecordedFloorImages images;
  images.color_png = perception::ReadFileBytes(color);
  images.depth_png = perception::ReadFileBytes(depth);
  images.color = perception::DecodeColor(images.color_png, color);
  images.depth = perception::DecodeDepth(images.depth_png, depth);
  if (!keep_png) {
    images.color_png.clear();
    images.depth_png.clear();
  }
  return images;
}

}  // namespace cleanmap::missionlog
