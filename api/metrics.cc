#include "api/metrics.h"

#include <sstream>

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

std::string Metrics::RenderPrometheus() const {
  std::lock_guard lock(mutex_);
  std::ostringstream out;
  out << "# HELP cleanmap_http_requests_total HTTP requests by route pattern, method and status.\n"
         "# TYPE cleanmap_http_requests_total counter\n";
  for (const auto& [key, n] : requests_) {
    const auto& [route, method, status] = key;
    out << "cleanmap_http_requests_total{route=\"" << Escape(route) << "\",method=\"" << method
        << "\",status=\"" << status << "\"} " << n << "\n";
  }
  out << "# HELP cleanmap_http_request_duration_seconds Time to answer a request.\n"
         "# TYPE cleanmap_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    uint64_t cumulative = 0;
    for (size_t k = 0; k < kBuckets.size(); ++k) {
      cumulative += h.counts[k];
      out << "cleanmap_http_request_duration_seconds_bucket{route=\"" << Escape(route) << "\",le=\""
          << kBuckets[k] << "\"} " << cumulative << "\n";
    }
    out << "cleanmap_http_request_duration_seconds_bucket{route=\"" << Escape(route)
        << "\",le=\"+Inf\"} " << h.count << "\n";
    out << "cleanmap_http_request_duration_seconds_sum{route=\"" << Escape(route) << "\"} " << h.sum
        << "\n";
    out << "cleanmap_http_request_duration_seconds_count{route=\"" << Escape(route) << "\"} "
        << h.count << "\n";
  }
  out << "# HELP cleanmap_ingested_total Samples accepted and committed, by kind.\n"
         "# TYPE cleanmap_ingested_total counter\n";
  for (const auto& [kind, n] : ingest_) {
    out << "cleanmap_ingested_total{kind=\"" << Escape(kind) << "\"} " << n << "\n";
  }
  return out.str();
}

}  // namespace cleanmap::api
