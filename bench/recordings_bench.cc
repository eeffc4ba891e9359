// Is reading a recording ever the bottleneck? One simulated supermarket mission (10 Hz VLP-16,
// 10 Hz laser, 1 Hz floor camera, 5 Hz forward camera) as a mission log and as ROS 1 bags
// (uncompressed, lz4, bz2), in the same run: reading every frame alone, then the whole replay
// into a fresh store. Then VLP-16 packet decoding of the real capture in points per second.
// Prints a table; not Google Benchmark.
//   build/bench/recordings_bench [--minutes M]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "mapstore/map_store.h"
#include "missionlog/mission_log.h"
#include "missionlog/mission_log_recording.h"
#include "pipeline/replay.h"
#include "recordings/bag_recording.h"
#include "recordings/mission_bag.h"
#include "recordings/pcap_capture.h"
#include "recordings/velodyne_decoder.h"
#include "sim/mission_simulator.h"

namespace cleanmap {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Every frame read and decoded once, in time order, as replay would.
double ReadAll(missionlog::Recording& recording) {
  const auto started = Clock::now();
  size_t bytes = 0;
  std::vector<missionlog::RecordedFrame> frames = recording.Frames();
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  for (const missionlog::RecordedFrame& f : frames) {
    switch (f.sensor) {
      case missionlog::Sensor::kLidar:
        bytes += recording.ReadLidar(f.index).size();
        break;
      case missionlog::Sensor::kLaser:
        bytes += recording.ReadScan(f.index).ranges.size();
        break;
      case missionlog::Sensor::kRgbd:
        bytes += recording.ReadRgbd(f.index).depth.data.size();
        break;
      case missionlog::Sensor::kFloor:
        bytes += recording.ReadFloor(f.index, false).depth.data.size();
        break;
    }
  }
  if (bytes == 0) std::printf("(no data)\n");
  return Seconds(started);
}

double Replay(missionlog::Recording& recording, const std::filesystem::path& db) {
  std::filesystem::remove(db);
  mapstore::MapStoreConfig config;
  config.path = db.string();
  config.synchronous_full = false;
  mapstore::MapStore store(config);
  pipeline::MissionReplayer replayer(store, pipeline::PipelineConfig{});
  std::ostringstream progress;
  const auto started = Clock::now();
  replayer.Replay(recording, {}, progress, false);
  return Seconds(started);
}

void Row(const char* source, uintmax_t bytes, double mission_s, double read_s, double replay_s) {
  std::printf("| %-22s | %8.0f MB | %6.2f s (%6.1fx) | %6.2f s (%5.1fx) |\n", source,
              static_cast<double>(bytes) / 1e6, read_s, mission_s / read_s, replay_s,
              mission_s / replay_s);
}

uintmax_t FolderBytes(const std::filesystem::path& dir) {
  uintmax_t total = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) total += e.file_size();
  }
  return total;
}

void BenchBagsAgainstLog(double minutes, const std::filesystem::path& dir) {
  sim::SimulationConfig sim;
  sim.mission_hours = {11.0};
  sim.mission_minutes = minutes;
  sim.rgbd_hz = 5;
  sim.seed = 7;
  std::ostringstream progress;
  const auto log_dir = sim::Simulate(sim, dir / "logs", progress).missions.at(0);
  const missionlog::MissionLog log = missionlog::ReadMissionLog(log_dir);
  const double mission_s = log.info.end_t - log.info.start_t;
  std::printf("%.0f s supermarket mission: %zu lidar, %zu laser, %zu floor, %zu forward frames\n\n",
              mission_s, log.lidar.size(), log.scans.size(), log.floor.size(), log.rgbd.size());
  std::printf("| %-22s | %11s | %-20s | %-19s |\n", "source", "size", "read every frame",
              "replay into a store");
  std::printf("|---|---|---|---|\n");
  missionlog::MissionLogRecording from_log(log);
  Row("mission log", FolderBytes(log_dir), mission_s, ReadAll(from_log),
      Replay(from_log, dir / "log.db"));
  for (const char* compression : {"none", "lz4", "bz2"}) {
    const auto path = dir / (std::string(compression) + ".bag");
    const auto written = Clock::now();
    recordings::MissionBagOptions options;
    options.compression = compression;
    recordings::WriteMissionBag(log, path.string(), options);
    const double write_s = Seconds(written);
    const auto opened = Clock::now();
    recordings::BagRecording bag(path.string(), recordings::BagOptions{});
    const double open_s = Seconds(opened);  // the whole-bag check and index
    const std::string name = std::string("bag, ") + compression + " (open " +
                             std::to_string(open_s).substr(0, 4) + " s)";
    Row(name.c_str(), std::filesystem::file_size(path), mission_s, ReadAll(bag) + open_s,
        Replay(bag, dir / "bag.db") + open_s);
    std::printf("|   (written in %.1f s) | | | |\n", write_s);
  }
}

void BenchVlp16Decoding() {
  const std::string capture = "../shared/data/velodyne/velodyne_vlp16.pcap";
  const auto calibration =
      recordings::ReadVelodyneCalibration("../shared/data/velodyne/vlp16_calibration.yaml");
  std::vector<recordings::CapturedPacket> packets;
  recordings::PcapReader reader(capture);
  while (auto p = reader.NextVelodynePacket()) packets.push_back(std::move(*p));
  recordings::Vlp16Decoder decoder(calibration);
  int64_t points = 0;
  int rounds = 0;
  const auto started = Clock::now();
  while (Seconds(started) < 2.0) {
    for (const auto& p : packets) {
      for (const auto& r : decoder.AddPacket(p.payload, p.t)) {
        points += static_cast<int64_t>(r.points.size());
      }
    }
    ++rounds;
  }
  const double decode_s = Seconds(started);
  const auto from_file = Clock::now();
  int64_t file_points = 0;
  int file_rounds = 0;
  while (Seconds(from_file) < 2.0) {
    recordings::DecodeVlp16Capture(capture, calibration, {}, [&](recordings::Revolution&& r) {
      file_points += static_cast<int64_t>(r.points.size());
    });
    ++file_rounds;
  }
  const double file_s = Seconds(from_file);
  std::printf(
      "\nVLP-16 decoding, the real capture (%zu packets) %d times: %.1f M points/s "
      "(%.0f packets/s); from the pcap file: %.1f M points/s. A VLP-16 makes at most "
      "0.3 M points/s.\n",
      packets.size(), rounds, static_cast<double>(points) / decode_s / 1e6,
      static_cast<double>(packets.size()) * rounds / decode_s,
      static_cast<double>(file_points) / file_s / 1e6);
}

}  // namespace
}  // namespace cleanmap

int main(int argc, char** argv) {
  double minutes = 2;
  for (int k = 1; k + 1 < argc; ++k) {
    if (std::strcmp(argv[k], "--minutes") == 0) minutes = std::stod(argv[k + 1]);
  }
  const auto dir = std::filesystem::temp_directory_path() / "cleanmap_recordings_bench";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cleanmap::BenchBagsAgainstLog(minutes, dir);
  cleanmap::BenchVlp16Decoding();
  std::filesystem::remove_all(dir);
}
