// What the HTTP load generators (load_bench, fleet_bench) measure: latencies per kind of
// request, errors, percentiles, a process's resident memory.
#pragma once

#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

namespace cleanmap::bench {

using SteadyClock = std::chrono::steady_clock;

inline double Ms(SteadyClock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

inline double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

inline long RssKib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// One kind of request: every latency, and how many failed.
struct Kind {
  std::mutex mutex;
  std::vector<double> latencies;
  std::atomic<int> errors{0};
  void Record(double ms, bool ok) {
    std::lock_guard lock(mutex);
    latencies.push_back(ms);
    if (!ok) ++errors;
  }
  // "<label> <name>  N requests, R/s, p50, p99, errors"; returns the request count.
  size_t Print(const char* label, const char* name, double seconds) {
    std::lock_guard lock(mutex);
    std::printf("%s: %-14s %7zu requests, %7.1f/s, p50 %6.2f ms, p99 %7.2f ms, %d errors\n", label,
                name, latencies.size(), static_cast<double>(latencies.size()) / seconds,
                Percentile(latencies, 0.5), Percentile(latencies, 0.99), errors.load());
    return latencies.size();
  }
};

}  // namespace cleanmap::bench
