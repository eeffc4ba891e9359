// One line per answered request, in logfmt so that log tools split it without a parser of ours:
//   ts=2026-12-23T20:41:07.512Z method=POST route=/api/v1/missions/{mission}/end status=200
//   bytes=164 us=1830 token=robot-1
// `route` is the route's pattern, never the path (ids stay out of the access log, and a scraper
// can count by route); `token` is the token's name, never the token. A 5xx line also carries the
// problem's detail as `cause`.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>

#include "common/clock.h"

namespace cleanmap::api {

struct AccessLogEntry {
  std::string method;
  std::string route;  // the matched pattern, "unmatched", "web" (a page file) or "refused"
  int status = 0;
  size_t bytes = 0;  // of the response body
  double seconds = 0;
  std::string token_name;  // empty: no valid token
  std::string cause;       // for a 5xx: why
};

class AccessLog {
 public:
  AccessLog(std::ostream& out, std::shared_ptr<const Clock> clock);
  void Record(const AccessLogEntry& entry);

 private:
  std::ostream& out_;
  std::shared_ptr<const Clock> clock_;
  std::mutex mutex_;  // workers record at once; lines must not interleave
};

// The entry as one logfmt line (no newline); values with spaces or quotes are quoted.
std::string FormatAccessLine(double now, const AccessLogEntry& entry);

}  // namespace cleanmap::api
