// A mission-log folder (mission_log.h) as a Recording: the frames are read from their files when
// replay asks for them.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "missionlog/mission_log.h"
#include "missionlog/recording.h"

namespace cleanmap::missionlog {

class MissionLogRecording : public Recording {
 public:
  // The log must outlive this.
  explicit MissionLogRecording(const MissionLog& log);

  const MissionLogInfo& info() const override { return log_.info; }
  const std::vector<maps::Pose>& poses() const override { return log_.poses; }
  std::vector<RecordedFrame> Frames() const override;
  perception::LidarCloud ReadLidar(size_t index) override;
  perception::LaserScan ReadScan(size_t index) override;
  RecordedRgbdImages ReadRgbd(size_t index) override;
  RecordedFloorImages ReadFloor(size_t index, bool keep_png) override;
  std::string Name() const override { return log_.dir.string(); }

 private:
  const MissionLog& log_;
  std::mutex scans_mutex_;  // one file, read by offset
  std::unique_ptr<Scan2dReader> scans_;
};

}  // namespace cleanmap::missionlog
