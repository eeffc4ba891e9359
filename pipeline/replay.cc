#include "pipeline/replay.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "common/errors.h"
#include "common/progress.h"
#include "common/time_format.h"
#include "geometry/pose.h"
#include "missionlog/mission_log_recording.h"

namespace cleanmap::pipeline {
namespace {

using SteadyClock = std::chrono::steady_clock;

std::vector<maps::Pose> PosesUntil(const missionlog::Recording& recording, double until) {
  std::vector<maps::Pose> poses;
  for (const auto& p : recording.poses()) {
    if (p.t <= until) poses.push_back(p);
  }
  std::sort(poses.begin(), poses.end(),
            [](const maps::Pose& a, const maps::Pose& b) { return a.t < b.t; });
  if (poses.empty()) throw InvalidInput(recording.Name() + ": no robot poses before --until");
  return poses;
}

std::vector<missionlog::RecordedFrame> FramesInTimeOrder(const missionlog::Recording& recording,
                                                         double until, int max_frames) {
  std::vector<missionlog::RecordedFrame> frames;
  for (const auto& f : recording.Frames()) {
    if (f.t <= until) frames.push_back(f);
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  if (static_cast<int>(frames.size()) > max_frames) frames.resize(static_cast<size_t>(max_frames));
  return frames;
}

// What one frame became, whichever sensor it came from.
struct Perceived {
  std::optional<PerceivedLidarFrame> lidar;
  std::optional<PerceivedScan> scan;
  std::optional<PerceivedFloorFrame> floor;
  std::optional<PerceivedRgbdFrame> rgbd;
};

// A fixed set of threads that run queued tasks in order. Replay used a new std::async thread per
// frame; each one faulted its buffers in afresh (the kernel's page-fault path was 8 % of a replay
// in perf), while a thread that stays reuses the memory its last frame freed.
class WorkerPool {
 public:
  explicit WorkerPool(unsigned threads) {
    for (unsigned k = 0; k < std::max(1u, threads); ++k) workers_.emplace_back([this] { Run(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  std::future<Perceived> Submit(std::function<Perceived()> task) {
    std::packaged_task<Perceived()> packaged(std::move(task));
    std::future<Perceived> result = packaged.get_future();
    {
      std::lock_guard lock(mutex_);
      queue_.emplace_back(std::move(packaged));
    }
    wake_.notify_one();
    return result;
  }

 private:
  void Run() {
    while (true) {
      std::packaged_task<Perceived()> task;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping, and nothing left to do
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();  // an exception goes to the task's future
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<Perceived()>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

// Reads, decodes and perceives the frames of one recording on worker threads.
class Perceiver {
 public:
  // `keep_floor_images`: the site keeps them, so the floor frames' PNGs go to the writer too.
  Perceiver(FrameIngest& ingest, missionlog::Recording& recording,
            const perception::FloorPipelineConfig& floor, std::vector<maps::Pose> poses,
            bool keep_floor_images)
      : ingest_(ingest),
        recording_(recording),
        info_(recording.info()),
        floor_(floor),
        poses_(std::move(poses)),
        keep_floor_images_(keep_floor_images) {}

  std::future<Perceived> Launch(const missionlog::RecordedFrame& frame) {
    return pool_.Submit([this, frame] { return Perceive(frame); });
  }

 private:
  Perceived Perceive(const missionlog::RecordedFrame& frame) {
    using missionlog::Sensor;
    const geometry::Pose2D pose = geometry::PoseAt(poses_, frame.t);
    Perceived out;
    if (frame.sensor == Sensor::kLidar) {
      auto cloud = recording_.ReadLidar(frame.index);
      const auto structure = ingest_.LidarBackground(info_.mission_id, info_.site.id);
      out.lidar = ingest_.PerceiveLidar(frame.t, pose, std::move(cloud), info_.lidar_mount,
                                        structure.get());
    } else if (frame.sensor == Sensor::kLaser) {
      out.scan =
          ingest_.PerceiveScan(frame.t, pose, recording_.ReadScan(frame.index), *info_.laser_mount);
    } else if (frame.sensor == Sensor::kRgbd) {
      missionlog::RecordedRgbdImages images = recording_.ReadRgbd(frame.index);
      const perception::RgbdFrame f{std::move(images.depth), std::move(images.color),
                                    info_.rgbd_intrinsics};
      out.rgbd = ingest_.PerceiveRgbd(frame.t, pose, f, *info_.rgbd_mount);
    } else {
      missionlog::RecordedFloorImages images =
          recording_.ReadFloor(frame.index, keep_floor_images_);
      perception::FloorFrame f;
      f.color = std::move(images.color);
      f.depth = std::move(images.depth);
      f.pose = pose;
      out.floor = FrameIngest::PerceiveFloor(frame.t, f, floor_);
      if (keep_floor_images_) {
        out.floor->pngs = {std::move(images.color_png), std::move(images.depth_png)};
      }
    }
    return out;
  }

  FrameIngest& ingest_;
  missionlog::Recording& recording_;
  const missionlog::MissionLogInfo& info_;
  perception::FloorPipelineConfig floor_;
  std::vector<maps::Pose> poses_;
  const bool keep_floor_images_;
  // One thread per core: the store and tracker thread waits on them, and the static map's
  // ray casting runs beside them at every tenth lidar frame. Last member: its threads stop
  // (finishing what is queued) before the rest of the perceiver goes.
  WorkerPool pool_{std::max(2u, std::thread::hardware_concurrency())};
};

void Apply(FrameIngest& ingest, const std::string& mission, Perceived& frame, ReplayStats* stats) {
  if (frame.lidar) {
    ingest.ApplyLidar(mission, *frame.lidar);
    ++stats->lidar_frames;
    stats->detections += static_cast<int>(frame.lidar->people.size());
  } else if (frame.scan) {
    ingest.ApplyScan(mission, *frame.scan);
    ++stats->laser_scans;
    stats->leg_detections += static_cast<int>(frame.scan->detections.size());
  } else if (frame.rgbd) {
    ingest.ApplyRgbd(mission, *frame.rgbd);
    ++stats->rgbd_frames;
    stats->rgbd_detections += static_cast<int>(frame.rgbd->detections.upper_bodies.size() +
                                               frame.rgbd->detections.legs.size());
  } else {
    ingest.ApplyFloor(mission, *frame.floor);
    ++stats->floor_frames;
    stats->dirt_observations += static_cast<int>(frame.floor->result.cells.size());
    stats->floor_objects += static_cast<int>(frame.floor->result.objects.size());
  }
}

}  // namespace

MissionReplayer::MissionReplayer(mapstore::MapStore& store, const PipelineConfig& config)
    : store_(store), writer_(store), ingest_(store, writer_, config) {}

void MissionReplayer::AddMissingZones(const missionlog::MissionLogInfo& info) {
  if (info.zones.empty()) return;
  std::set<std::string> have;
  for (const maps::Zone& z : store_.ListZones(info.site.id)) have.insert(z.name);
  for (const maps::Zone& z : info.zones) {
    if (!have.count(z.name)) store_.PutZone(info.site.id, z);
  }
}

ReplayStats MissionReplayer::Replay(const missionlog::MissionLog& log, const ReplayOptions& options,
                                    std::ostream& progress_out, bool progress_bar) {
  missionlog::MissionLogRecording recording(log);
  return Replay(recording, options, progress_out, progress_bar);
}

ReplayStats MissionReplayer::Replay(missionlog::Recording& recording, const ReplayOptions& options,
                                    std::ostream& progress_out, bool progress_bar) {
  const auto started = SteadyClock::now();
  const missionlog::MissionLogInfo& info = recording.info();
  ReplayStats stats;
  stats.mission = info.mission_id;
  if (!store_.FindSite(info.site.id)) store_.CreateSite(info.site);
  AddMissingZones(info);
  const double until = options.until.value_or(info.end_t);
  const std::vector<maps::Pose> poses = PosesUntil(recording, until);
  const std::vector<missionlog::RecordedFrame> frames =
      FramesInTimeOrder(recording, until, options.max_frames.value_or(1 << 30));

  writer_.Begin({info.mission_id, info.site.id, info.robot, info.start_t, std::nullopt, false});
  ingest_.AddPoses(info.mission_id, poses);
  Perceiver perceiver(ingest_, recording,
                      ingest_.FloorConfig(info.mission_id, info.floor_intrinsics, info.floor_mount),
                      poses, store_.GetSite(info.site.id).floor_image_days > 0);
  std::deque<std::future<Perceived>> ahead;
  size_t launched = 0;
  Progress progress(progress_out, progress_bar, info.mission_id, frames.size(), "frames");
  for (size_t done = 0; done < frames.size(); ++done) {
    while (launched < frames.size() &&
           ahead.size() < static_cast<size_t>(std::max(1, options.lookahead_frames))) {
      ahead.push_back(perceiver.Launch(frames[launched++]));
    }
    std::future<Perceived> next = std::move(ahead.front());
    ahead.pop_front();
    try {
      Perceived perceived = next.get();
      Apply(ingest_, info.mission_id, perceived, &stats);
    } catch (const InvalidInput& e) {
      // A corrupt frame is reported and skipped; the mission goes on.
      ++stats.skipped_frames;
      stats.problems.push_back(FormatRfc3339(frames[done].t) + ": " + e.what());
      progress_out << (progress_bar ? "\n" : "") << info.mission_id
                   << ": skipped a frame: " << e.what() << "\n";
    } catch (...) {
      // The recording cannot be read on (UnreadableRecording) or the store failed: nothing of
      // the mission is kept.
      writer_.Discard(info.mission_id);
      throw;
    }
    progress.Update(done + 1);
  }
  const double end_t = std::min(until, info.end_t);
  stats.tracks = static_cast<int>(ingest_.EndMission(info.mission_id, end_t).size());
  stats.mission_seconds = end_t - info.start_t;
  stats.wall_seconds = std::chrono::duration<double>(SteadyClock::now() - started).count();
  return stats;
}

}  // namespace cleanmap::pipeline
