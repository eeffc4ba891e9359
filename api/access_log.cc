#include "api/access_log.h"

#include <cmath>
#include <cstdio>

#include "common/time_format.h"

namespace cleanmap::api {
namespace {

// logfmt: bare when the value is plain, else double-quoted with \" and \\ escaped; control
// characters (a client's bytes in a cause) never reach the log as such.
std::string Value(const std::string& v) {
  bool plain = !v.empty();
  for (unsigned char c : v)
    plain = plain && c > ' ' && c != '"' && c != '=' && c != '\\' && c < 127;
  if (plain) return v;
  std::string quoted = "\"";
  for (unsigned char c : v) {
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += static_cast<char>(c);
    } else if (c < ' ' || c == 127) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      quoted += hex;
    } else {
      quoted += static_cast<char>(c);
    }
  }
  return quoted + "\"";
}

}  // namespace

std::string FormatAccessLine(double now, const AccessLogEntry& e) {
  std::string line = "ts=" + FormatRfc3339(now) + " method=" + Value(e.method) +
                     " route=" + Value(e.route) + " status=" + std::to_string(e.status) +
                     " bytes=" + std::to_string(e.bytes) +
                     " us=" + std::to_string(std::llround(e.seconds * 1e6)) +
                     " token=" + (e.token_name.empty() ? "-" : Value(e.token_name));
  if (e.status >= 500) line += " cause=" + Value(e.cause.empty() ? "unknown" : e.cause);
  return line;
}

AccessLog::AccessLog(std::ostream& out, std::shared_ptr<const Clock> clock)
    : out_(out), clock_(std::move(clock)) {}

void AccessLog::Record(const AccessLogEntry& entry) {
  const std::string line = FormatAccessLine(clock_->Now(), entry);
  const std::lock_guard<std::mutex> lock(mutex_);
  out_ << line << '\n';
  out_.flush();
}

}  // namespace cleanmap::api
