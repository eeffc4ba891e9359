#include "api/request_framer.h"

#include <algorithm>
#include <cctype>

namespace cleanmap::api {
namespace {

constexpr std::string_view kCrlf = "\r\n";
constexpr size_t kMaxChunkLine = 1024;  // hex size and extensions

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Without allocating: the loop thread compares every header of every request this way.
bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// RFC 9110 tchar: what a method or a header name may be made of.
bool IsTokenChar(unsigned char c) {
  return std::isalnum(c) ||
         std::string_view("!#$%&'*+-.^_`|~").find(static_cast<char>(c)) != std::string_view::npos;
}

bool IsToken(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return IsTokenChar(c); });
}

// Visible characters, spaces and tabs: no CR, LF, NUL or other controls.
bool IsFieldValue(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == '\t' || (u >= 0x20 && u != 0x7f);
  });
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Whether a comma-separated header value lists `token` (case-insensitive).
bool ListsToken(std::string_view value, std::string_view token) {
  size_t start = 0;
  while (start <= value.size()) {
    const size_t comma = std::min(value.find(',', start), value.size());
    if (EqualsIgnoringCase(Trim(value.substr(start, comma - start)), token)) return true;
    start = comma + 1;
  }
  return false;
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::optional<std::string> RequestHead::Header(std::string_view name) const {
  for (const auto& [key, value] : headers) {
    if (EqualsIgnoringCase(key, name)) return value;
  }
  return std::nullopt;
}

std::map<std::string, std::string> RequestHead::LowerCaseHeaders() const {
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : headers) out.emplace(Lower(key), value);
  return out;
}

std::optional<std::string> DecodePath(std::string_view path) {
  std::string out;
  out.reserve(path.size());
  for (size_t i = 0; i < path.size(); ++i) {
    char c = path[i];
    if (c == '%') {
      const int high = i + 2 < path.size() ? HexValue(path[i + 1]) : -1;
      const int low = high >= 0 ? HexValue(path[i + 2]) : -1;
      if (low < 0) return std::nullopt;
      c = static_cast<char>(high * 16 + low);
      i += 2;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return std::nullopt;
    out.push_back(c);
  }
  return out;
}

RequestFramer::RequestFramer(FramerConfig config) : config_(config) {}

void RequestFramer::Reset() { *this = RequestFramer(config_); }

RequestFramer::Status RequestFramer::Fail(int status, std::string detail) {
  error_status_ = status;
  error_detail_ = std::move(detail);
  return Status::kError;
}

RequestFramer::Status RequestFramer::Advance(std::string_view buffer) {
  if (error_status_ != 0) return Status::kError;
  if (!head_parsed_) {
    const Status status = ParseHead(buffer);
    if (status != Status::kHeadReady) return status;
  }
  if (!head_reported_) {
    head_reported_ = true;
    return Status::kHeadReady;
  }
  return ScanBody(buffer);
}

namespace {

// The request line: method, target and version, each checked.
struct RequestLine {
  int status = 0;  // 0: parsed
  std::string detail;
};

RequestLine ParseRequestLine(std::string_view line, const FramerConfig& config, RequestHead* head) {
  const size_t first = line.find(' ');
  const size_t last = line.rfind(' ');
  if (first == std::string_view::npos || first == last) {
    return {400, "the request line must be: method, target, HTTP version"};
  }
  head->method = std::string(line.substr(0, first));
  head->target = std::string(line.substr(first + 1, last - first - 1));
  head->version = std::string(line.substr(last + 1));
  if (!IsToken(head->method)) return {400, "the method is not a token"};
  if (head->target.size() > config.max_target_bytes) {
    return {414,
            "the request target exceeds " + std::to_string(config.max_target_bytes) + " bytes"};
  }
  if (head->target.empty() || head->target[0] != '/' || !IsFieldValue(head->target) ||
      head->target.find_first_of(" \t") != std::string::npos) {
    return {400, "the request target must be a path starting with '/'"};
  }
  if (head->version != "HTTP/1.1" && head->version != "HTTP/1.0") {
    return {505, "this server speaks HTTP/1.1 (and 1.0)"};
  }
  const size_t question = head->target.find('?');
  const auto path = DecodePath(std::string_view(head->target).substr(0, question));
  if (!path) return {400, "the path has a malformed or control-character escape"};
  head->path = *path;
  if (question != std::string::npos) head->query = head->target.substr(question + 1);
  return {};
}

}  // namespace

RequestFramer::Status RequestFramer::ParseHead(std::string_view buffer) {
  // Empty lines before a request line are tolerated (RFC 9112 section 2.2).
  size_t start = 0;
  while (buffer.substr(start, 2) == kCrlf) start += 2;
  // A head that trickles in is searched once, not again from its start on every byte.
  const size_t end = buffer.find("\r\n\r\n", std::max(start, head_scan_pos_));
  const size_t head_size = end == std::string_view::npos ? buffer.size() : end + 4;
  if (head_size > config_.max_head_bytes) {
    return Fail(431, "the request line and headers exceed " +
                         std::to_string(config_.max_head_bytes) + " bytes");
  }
  if (end == std::string_view::npos) {
    head_scan_pos_ = buffer.size() < 3 ? 0 : buffer.size() - 3;
    return Status::kNeedMore;
  }
  const std::string_view text = buffer.substr(start, end - start);
  std::vector<std::string_view> lines;
  for (size_t pos = 0; pos <= text.size();) {
    const size_t next = std::min(text.find(kCrlf, pos), text.size());
    lines.push_back(text.substr(pos, next - pos));
    pos = next + 2;
  }
  if (lines.size() - 1 > config_.max_headers) {
    return Fail(431, "more than " + std::to_string(config_.max_headers) + " header lines");
  }
  for (std::string_view line : lines) {
    if (line.find_first_of("\r\n") != std::string_view::npos) {
      return Fail(400, "lines must end with CRLF (a bare CR or LF is ambiguous)");
    }
  }
  if (const RequestLine parsed = ParseRequestLine(lines[0], config_, &head_); parsed.status) {
    return Fail(parsed.status, parsed.detail);
  }
  lines.erase(lines.begin());
  if (const Status status = ParseHeaderLines(lines); status != Status::kHeadReady) return status;
  head_bytes_ = end + 4;
  head_parsed_ = true;
  scan_pos_ = head_bytes_;
  return Status::kHeadReady;
}

RequestFramer::Status RequestFramer::ParseHeaderLines(const std::vector<std::string_view>& lines) {
  for (const std::string_view line : lines) {
    if (line.empty() || line.front() == ' ' || line.front() == '\t') {
      return Fail(400, "folded header lines are not accepted");
    }
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos || !IsToken(line.substr(0, colon))) {
      return Fail(400, "a header line must be a name (no spaces), ':' and a value");
    }
    const std::string_view value = Trim(line.substr(colon + 1));
    if (!IsFieldValue(value)) return Fail(400, "a header value holds a control character");
    head_.headers.emplace_back(std::string(line.substr(0, colon)), std::string(value));
  }
  return CheckFraming();
}

RequestFramer::Status RequestFramer::CheckFraming() {
  int lengths = 0, codings = 0;
  std::string length, coding;
  for (const auto& [name, value] : head_.headers) {
    if (EqualsIgnoringCase(name, "Content-Length")) ++lengths, length = value;
    if (EqualsIgnoringCase(name, "Transfer-Encoding")) ++codings, coding = value;
    if (EqualsIgnoringCase(name, "Expect") && EqualsIgnoringCase(value, "100-continue")) {
      head_.expects_continue = true;
    }
  }
  const auto connection = head_.Header("Connection");
  head_.keep_alive = head_.version == "HTTP/1.1"
                         ? !(connection && ListsToken(*connection, "close"))
                         : connection && ListsToken(*connection, "keep-alive");
  if (lengths > 1) return Fail(400, "send one Content-Length header");
  if (lengths && codings) return Fail(400, "send Content-Length or Transfer-Encoding, not both");
  if (codings > 1 || (codings && !EqualsIgnoringCase(coding, "chunked"))) {
    return Fail(400, "the only transfer coding accepted is a single chunked");
  }
  if (lengths) {
    if (length.empty() || length.size() > 18 ||
        !std::all_of(length.begin(), length.end(),
                     [](unsigned char c) { return std::isdigit(c); })) {
      return Fail(400, "Content-Length must be a decimal number of bytes");
    }
    head_.content_length = std::stoull(length);
  }
  head_.chunked = codings == 1;
  const bool takes_body = head_.method == "POST" || head_.method == "PUT" ||
                          head_.method == "PATCH" || head_.method == "DELETE";
  if (head_.has_body() && !takes_body) return Fail(400, "this method takes no body");
  return Status::kHeadReady;
}

RequestFramer::Status RequestFramer::ScanBody(std::string_view buffer) {
  if (request_bytes_ != 0) return Status::kComplete;
  if (!head_.chunked) {
    if (head_.content_length > body_limit_) {
      return Fail(413, "Content-Length " + std::to_string(head_.content_length) +
                           " exceeds this route's limit of " + std::to_string(body_limit_) +
                           " bytes");
    }
    if (buffer.size() < head_bytes_ + head_.content_length) return Status::kNeedMore;
    request_bytes_ = head_bytes_ + head_.content_length;
    return Status::kComplete;
  }
  return ScanChunks(buffer);
}

RequestFramer::Status RequestFramer::ScanChunks(std::string_view buffer) {
  const auto too_large = [this] {
    return Fail(413,
                "the body exceeds this route's limit of " + std::to_string(body_limit_) + " bytes");
  };
  // Chunk framing may be many times its payload (1-byte chunks): bounded too.
  const size_t max_raw = head_bytes_ + 2 * body_limit_ + config_.max_head_bytes;
  while (true) {
    if (scan_pos_ > max_raw) return too_large();
    if (chunk_part_ == ChunkPart::kData) {
      if (buffer.size() < scan_pos_ + chunk_left_ + 2) return Status::kNeedMore;
      if (buffer.substr(scan_pos_ + chunk_left_, 2) != kCrlf) {
        return Fail(400, "a chunk's data must end with CRLF");
      }
      scan_pos_ += chunk_left_ + 2;
      chunk_left_ = 0;
      chunk_part_ = ChunkPart::kSizeLine;
      continue;
    }
    const size_t eol = buffer.find(kCrlf, scan_pos_);
    const size_t line_limit =
        chunk_part_ == ChunkPart::kSizeLine ? kMaxChunkLine : config_.max_head_bytes;
    if (eol == std::string_view::npos) {
      if (buffer.size() - scan_pos_ > line_limit) return Fail(400, "a chunk line is too long");
      return Status::kNeedMore;
    }
    const std::string_view line = buffer.substr(scan_pos_, eol - scan_pos_);
    if (eol - scan_pos_ > line_limit) return Fail(400, "a chunk line is too long");
    scan_pos_ = eol + 2;
    if (chunk_part_ == ChunkPart::kTrailer) {
      if (line.empty()) {
        request_bytes_ = scan_pos_;
        return Status::kComplete;
      }
      if (line.find(':') == std::string_view::npos || !IsFieldValue(line)) {
        return Fail(400, "a trailer line must be a header");
      }
      continue;
    }
    const std::string_view size_text = Trim(line.substr(0, line.find(';')));
    size_t size = 0;
    if (size_text.empty() || size_text.size() > 15) return Fail(400, "a chunk size is malformed");
    for (char c : size_text) {
      if (HexValue(c) < 0) return Fail(400, "a chunk size is malformed");
      size = size * 16 + static_cast<size_t>(HexValue(c));
    }
    if (size > body_limit_ - body_seen_) return too_large();
    body_seen_ += size;
    chunk_left_ = size;
    chunk_part_ = size == 0 ? ChunkPart::kTrailer : ChunkPart::kData;
  }
}

}  // namespace cleanmap::api
