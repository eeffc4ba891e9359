// Finds where one HTTP/1.1 request ends in a connection's bytes, before anything else reads it,
// and refuses what it cannot frame unambiguously or within bounds. The connection loop
// (connection_loop.h) uses it to hold a request in its own bounded buffer until it is complete,
// so no worker waits on a slow client, and to refuse a request from its head alone.
//
// Framing follows RFC 9112: a request's body is its Content-Length, or its chunked coding, or
// empty. Anything two readers could frame differently (two lengths, a length beside a chunked
// coding, other codings, folded or malformed header lines, bare CR or LF) is a 400, never a
// guess: those disagreements are what request smuggling through a proxy is made of.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cleanmap::api {

struct FramerConfig {
  size_t max_head_bytes = 32 << 10;   // request line and headers (431 beyond)
  size_t max_headers = 100;           // header lines (431 beyond)
  size_t max_target_bytes = 8 << 10;  // request target (414 beyond)
};

struct RequestHead {
  std::string method;
  std::string target;                                        // as sent: path and query
  std::string path;                                          // target's path, percent-decoded
  std::string query;                                         // after '?', raw
  std::string version;                                       // HTTP/1.0 or HTTP/1.1
  std::vector<std::pair<std::string, std::string>> headers;  // names as sent, values trimmed
  bool chunked = false;
  size_t content_length = 0;  // 0 when chunked
  bool keep_alive = true;     // HTTP/1.1 unless Connection: close; HTTP/1.0 only if asked
  bool expects_continue = false;

  bool has_body() const { return chunked || content_length > 0; }
  // The first value of a header, by case-insensitive name.
  std::optional<std::string> Header(std::string_view name) const;
  // Headers with lower-case names (the router's view); repeated names keep their first value.
  std::map<std::string, std::string> LowerCaseHeaders() const;
};

class RequestFramer {
 public:
  enum class Status {
    kNeedMore,   // give it the same buffer again once more bytes have arrived
    kHeadReady,  // head() is parsed; set a body limit, then Advance again
    kComplete,   // request_bytes() at the buffer's start are one whole request
    kError,      // error_status() and error_detail() say why; the connection must close
  };

  explicit RequestFramer(FramerConfig config = {});

  // `buffer` holds the connection's bytes from the current request's first byte on; call it
  // again with the same bytes and more appended. Work done on earlier calls is not repeated.
  Status Advance(std::string_view buffer);

  // The most body bytes (payload, without chunk framing) this request may carry (413 beyond).
  void SetBodyLimit(size_t limit) { body_limit_ = limit; }

  // Ready for the next request on the connection: its first byte is at the buffer's start.
  void Reset();

  bool head_parsed() const { return head_parsed_; }
  const RequestHead& head() const { return head_; }
  size_t request_bytes() const { return request_bytes_; }
  int error_status() const { return error_status_; }
  const std::string& error_detail() const { return error_detail_; }

 private:
  Status ParseHead(std::string_view buffer);
  Status ParseHeaderLines(const std::vector<std::string_view>& lines);
  Status CheckFraming();
  Status ScanBody(std::string_view buffer);
  Status ScanChunks(std::string_view buffer);
  Status Fail(int status, std::string detail);

  FramerConfig config_;
  RequestHead head_;
  bool head_parsed_ = false;
  bool head_reported_ = false;
  size_t head_scan_pos_ = 0;
  size_t head_bytes_ = 0;
  size_t body_limit_ = 0;
  size_t request_bytes_ = 0;
  int error_status_ = 0;
  std::string error_detail_;
  // Chunked bodies are scanned as they arrive: where the next unread part starts, what it is.
  enum class ChunkPart { kSizeLine, kData, kTrailer } chunk_part_ = ChunkPart::kSizeLine;
  size_t scan_pos_ = 0;
  size_t chunk_left_ = 0;
  size_t body_seen_ = 0;
};

// Percent-decodes a path (%XX; '+' stays). nullopt for a malformed escape, or one that decodes to
// a control character (NUL would end a file name early: /index.html%00.png).
std::optional<std::string> DecodePath(std::string_view path);

}  // namespace cleanmap::api
