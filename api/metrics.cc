#include "api/metrics.h"

#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <vector>

namespace cleanmap::api {
namespace {

// Label values escape backslash, quote and newline (exposition format).
std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

}  // namespace

void Metrics::RecordRequest(const std::string& route, const std::string& method, int status,
                            double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, method, status}];
  Histogram& h = latency_[route];
  for (size_t k = 0; k < kBuckets.size(); ++k) {
    if (seconds <= kBuckets[k]) {
      ++h.counts[k];
      break;
    }
  }
  ++h.count;
  h.sum += seconds;
}

void Metrics::CountIngest(const std::string& kind, double amount) {
  std::lock_guard lock(mutex_);
  ingest_[kind] += amount;
}

void Metrics::CountMissionEnded() {
  std::lock_guard lock(mutex_);
  ++missions_ended_;
}

void Metrics::RenderRequests(std::ostream& out) const {
  out << "# HELP cleanmap_http_requests_total HTTP requests by route pattern, method and status.\n"
         "# TYPE cleanmap_http_requests_total counter\n";
  for (const auto& [key, n] : requests_) {
    const auto& [route, method, status] = key;
    out << "cleanmap_http_requests_total{route=\"" << Escape(route) << "\",method=\""
        << Escape(method) << "\",status=\"" << status << "\"} " << n << "\n";
  }
  out << "# HELP cleanmap_http_request_duration_seconds Time to answer a request.\n"
         "# TYPE cleanmap_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    const std::string label = "route=\"" + Escape(route) + "\"";
    uint64_t cumulative = 0;
    for (size_t k = 0; k < kBuckets.size(); ++k) {
      cumulative += h.counts[k];
      out << "cleanmap_http_request_duration_seconds_bucket{" << label << ",le=\"" << kBuckets[k]
          << "\"} " << cumulative << "\n";
    }
    out << "cleanmap_http_request_duration_seconds_bucket{" << label << ",le=\"+Inf\"} " << h.count
        << "\n";
    out << "cleanmap_http_request_duration_seconds_sum{" << label << "} " << h.sum << "\n";
    out << "cleanmap_http_request_duration_seconds_count{" << label << "} " << h.count << "\n";
  }
}

void Metrics::RenderIngest(std::ostream& out) const {
  out << "# HELP cleanmap_ingested_samples_total Samples and frames accepted and committed, by "
         "kind.\n"
         "# TYPE cleanmap_ingested_samples_total counter\n";
  for (const auto& [kind, n] : ingest_) {
    out << "cleanmap_ingested_samples_total{kind=\"" << Escape(kind) << "\"} " << n << "\n";
  }
  out << "# HELP cleanmap_missions_ended_total Missions ended and merged into their site's "
         "layers.\n"
         "# TYPE cleanmap_missions_ended_total counter\n"
      << "cleanmap_missions_ended_total " << missions_ended_ << "\n";
}

std::string Metrics::RenderPrometheus() const {
  std::ostringstream out;
  {
    std::lock_guard lock(mutex_);
    RenderRequests(out);
    RenderIngest(out);
  }
  out << "# HELP cleanmap_build_info The running build: version and git commit; always 1.\n"
         "# TYPE cleanmap_build_info gauge\n"
      << "cleanmap_build_info{version=\"" << CLEANMAP_VERSION << "\",commit=\""
      << Escape(CLEANMAP_GIT_COMMIT) << "\"} 1\n";
  out << RenderProcessMetrics();
  return out.str();
}

namespace {

// Fields of /proc/self/stat after the command name (which may hold spaces and parentheses):
// utime and stime are fields 14 and 15, starttime 22, vsize 23, rss 24 (proc(5)).
std::vector<std::string> StatFields() {
  std::ifstream in("/proc/self/stat");
  const std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> fields;
  const size_t close = line.rfind(')');
  if (close == std::string::npos) return fields;
  std::istringstream rest(line.substr(close + 2));
  for (std::string f; rest >> f;) fields.push_back(f);
  return fields;  // fields[0] is field 3 (state)
}

double BootTime() {
  std::ifstream in("/proc/stat");
  for (std::string key; in >> key;) {
    if (key == "btime") {
      double t = 0;
      in >> t;
      return t;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

void Gauge(std::ostream& out, const char* name, const char* type, const char* help, double v) {
  out << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n"
      << name << " " << std::setprecision(15) << v << "\n";
}

}  // namespace

std::string RenderProcessMetrics() {
  std::ostringstream out;
  const std::vector<std::string> f = StatFields();
  if (f.size() >= 22) {
    const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
    const double page = static_cast<double>(sysconf(_SC_PAGESIZE));
    Gauge(out, "process_cpu_seconds_total", "counter", "User and system CPU time spent.",
          (std::stod(f[11]) + std::stod(f[12])) / ticks);
    Gauge(out, "process_start_time_seconds", "gauge", "Start of the process since the epoch.",
          BootTime() + std::stod(f[19]) / ticks);
    Gauge(out, "process_virtual_memory_bytes", "gauge", "Virtual memory size.", std::stod(f[20]));
    Gauge(out, "process_resident_memory_bytes", "gauge", "Resident memory size.",
          std::stod(f[21]) * page);
  }
  std::error_code error;
  double fds = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    ++fds;
  }
  Gauge(out, "process_open_fds", "gauge", "Open file descriptors.", fds);
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) == 0) {
    Gauge(out, "process_max_fds", "gauge", "Most file descriptors the process may open.",
          static_cast<double>(limit.rlim_cur));
  }
  return out.str();
}

}  // namespace cleanmap::api
