#include "recordings/pcap_recording.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::recordings {

PcapRecording::PcapRecording(const std::string& path, const PcapOptions& options)
    : path_(path), options_(options) {
  DecodeVlp16Capture(path, options.calibration, options.decoder,
                     [&](Revolution&& r) { times_.push_back(r.t_end); });
  if (times_.empty()) throw InvalidInput(path + ": the capture holds no VLP-16 data packet");
  info_.site.id = info_.site.name = options.site_id;
  info_.robot = options.robot;
  info_.mission_id =
      options.mission_id.empty() ? std::filesystem::path(path).stem().string() : options.mission_id;
  info_.start_t = times_.front();
  info_.end_t = times_.back();
  info_.lidar_mount = options.lidar_mount;
  poses_ = {{info_.start_t, 0, 0, 0}, {info_.end_t, 0, 0, 0}};
  Rewind();
}

PcapRecording::~PcapRecording() = default;

void PcapRecording::Rewind() {
  reader_ = std::make_unique<PcapReader>(path_);
  decoder_ = std::make_unique<Vlp16Decoder>(options_.calibration, options_.decoder);
  pending_.clear();
  decoded_ = 0;
  flushed_ = false;
}

std::vector<missionlog::RecordedFrame> PcapRecording::Frames() const {
  std::vector<missionlog::RecordedFrame> frames;
  for (size_t k = 0; k < times_.size(); ++k) {
    frames.push_back({times_[k], missionlog::Sensor::kLidar, k});
  }
  return frames;
}

perception::LidarCloud PcapRecording::ReadLidar(size_t index) {
  constexpr size_t kMaxPending = 64;
  std::lock_guard lock(mutex_);
  if (index >= times_.size())
    throw InvalidInput(path_ + ": no revolution " + std::to_string(index));
  if (index < decoded_ && !pending_.count(index)) Rewind();  // asked for again
  while (decoded_ <= index) {
    if (flushed_) throw UnreadableRecording(path_ + ": the capture changed while replayed");
    std::vector<Revolution> done;
    try {
      if (auto packet = reader_->NextVelodynePacket()) {
        done = decoder_->AddPacket(packet->payload, packet->t);
      } else if (auto last = decoder_->Flush()) {
        done.push_back(std::move(*last));
        flushed_ = true;
      } else {
        flushed_ = true;
      }
    } catch (const InvalidInput& e) {
      // The capture read whole when it was opened: it cannot be read any further now.
      throw UnreadableRecording(e.what());
    }
    for (Revolution& r : done) pending_.emplace(decoded_++, std::move(r));
    while (pending_.size() > kMaxPending) pending_.erase(pending_.begin());
  }
  const auto found = pending_.find(index);
  if (found == pending_.end()) {
    throw UnreadableRecording(path_ + ": revolution " + std::to_string(index) + " is gone");
  }
  perception::LidarCloud cloud = ToLidarCloud(found->second);
  pending_.erase(found);
  return cloud;
}

perception::LaserScan PcapRecording::ReadScan(size_t) {
  throw InvalidInput(path_ + ": a lidar capture has no laser scans");
}

missionlog::RecordedRgbdImages PcapRecording::ReadRgbd(size_t) {
  throw InvalidInput(path_ + ": a lidar capture has no camera frames");
}

missionlog::RecordedFloorImages PcapRecording::ReadFloor(size_t, bool) {
  throw InvalidInput(path_ + ": a lidar capture has no camera frames");
}

std::string DescribeCaptureJson(const std::string& path, const PcapOptions& options) {
  using nlohmann::json;
  json revolutions = json::array();
  std::map<int, std::pair<double, int64_t>> rings;  // id -> elevation sum, points
  std::vector<float> ranges;
  const CaptureSummary summary =
      DecodeVlp16Capture(path, options.calibration, options.decoder, [&](Revolution&& r) {
        revolutions.push_back({{"start", FormatRfc3339(r.t_start)},
                               {"seconds", r.t_end - r.t_start},
                               {"points", r.points.size()},
                               {"azimuth_span_deg", r.azimuth_span_deg},
                               {"complete", r.complete}});
        for (const VelodynePoint& p : r.points) {
          auto& [sum, n] = rings[p.ring];
          sum += std::atan2(p.z, std::hypot(p.x, p.y));
          ++n;
          ranges.push_back(p.range);
        }
      });
  json ring_list = json::array();
  for (const auto& [id, stats] : rings) {
    const double degrees = stats.first / static_cast<double>(stats.second) * 180.0 / M_PI;
    ring_list.push_back({{"ring", id}, {"points", stats.second}, {"elevation_deg", degrees}});
  }
  double median = 0;
  if (!ranges.empty()) {
    std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
    median = ranges[ranges.size() / 2];
  }
  return json{{"capture", path},
              {"data_packets", summary.velodyne_packets},
              {"other_packets", summary.skipped_packets},
              {"points", summary.decoder.points},
              {"return_mode", summary.decoder.return_mode},
              {"product_id", summary.decoder.product_id},
              {"range_median_m", median},
              {"revolutions", revolutions},
              {"rings", ring_list}}
      .dump(2);
}

}  // namespace cleanmap::recordings
