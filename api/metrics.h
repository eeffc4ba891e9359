// Prometheus metrics: requests by route and status, a latency histogram per route, ingest
// counters, the process's CPU, memory and file descriptors, and the build. Thread-safe; rendered
// in the text exposition format 0.0.4 (checked by `promtool check metrics` in the tests).
#pragma once

#include <array>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

namespace cleanmap::api {

class Metrics {
 public:
  void RecordRequest(const std::string& route, const std::string& method, int status,
                     double seconds);
  // What was accepted and committed, by kind: poses, track_points, dirt_observations,
  // detections, lidar_frames, ... (cleanmap_ingested_samples_total{kind}).
  void CountIngest(const std::string& kind, double amount);
  void CountMissionEnded();  // cleanmap_missions_ended_total
  std::string RenderPrometheus() const;

 private:
  static constexpr std::array<double, 14> kBuckets = {
      0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0};
  struct Histogram {
    std::array<uint64_t, kBuckets.size()> counts{};  // cumulative on render
    uint64_t count = 0;
    double sum = 0.0;
  };
  void RenderRequests(std::ostream& out) const;
  void RenderIngest(std::ostream& out) const;

  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  std::map<std::string, double> ingest_;
  uint64_t missions_ended_ = 0;
};

// The process's own figures under the names Prometheus client libraries use (process_cpu_
// seconds_total, process_resident_memory_bytes, process_open_fds, ...), read from /proc/self.
std::string RenderProcessMetrics();

}  // namespace cleanmap::api
