// The HTTP connections of a server. One thread accepts, reads and writes every connection without
// blocking (epoll); a pool of workers sees only whole requests. A client that sends slowly, or
// not at all, costs a buffer and a timer, never a worker, so a few hundred slow or idle
// connections cannot starve everyone else (cpp-httplib 0.11.4 gives each connection a worker
// for its whole life, and bounds only the gap between two bytes).
//
// Every request is bounded before it costs memory: its head by FramerConfig, a body over 64 KiB
// (or chunked) by the limit CheckHead gives from the head alone (a refusal, such as a missing
// token, is answered before a byte of such a body is kept), all bodies held at once by
// max_buffered_bytes, and each
// phase by a deadline (headers within head_timeout_s, a body or a response at min_rate). A
// request handed to a worker is never cut: its answer is written whatever it took. Requests
// pipelined on one connection are answered in order, one at a time.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "api/api_types.h"
#include "api/request_framer.h"

namespace cleanmap::api {

struct ConnectionLoopConfig {
  int workers = 16;                               // requests processed at once
  size_t max_connections = 1024;                  // beyond: a quick 503 and close
  size_t max_buffered_bytes = size_t{256} << 20;  // all connections' unprocessed bytes (503)
  double idle_timeout_s = 5;                      // a kept-alive connection between requests
  double head_timeout_s = 10;   // from a request's first byte to the end of its headers (408)
  double body_timeout_s = 10;   // a body's allowance on top of its size at min_rate (408)
  double write_timeout_s = 10;  // a response's allowance on top of its size at min_rate
  double min_rate_bytes_s = 16 << 10;
  int keep_alive_max = 100;  // requests per connection
  FramerConfig framer;
};

struct Peer {
  std::string ip;
  int port = 0;
  std::string local_ip;
  int local_port = 0;
};

// What the loop asks of the application; called on workers, from several at once.
class RequestProcessor {
 public:
  struct HeadVerdict {
    std::optional<std::string> refusal;  // a whole response, sent instead of reading the body
    size_t max_body_bytes = 0;
  };
  struct Answer {
    std::string response;  // a whole HTTP response
    bool close = false;    // close the connection after it
  };
  virtual ~RequestProcessor() = default;
  // For a request with a body, once its head is in and before its body is read.
  virtual HeadVerdict CheckHead(const RequestHead& head) = 0;
  // One whole request (head and body, as sent). `last`: the connection closes after it.
  virtual Answer Process(std::string_view request, const Peer& peer, bool last) = 0;
  // The loop answered `status` itself (a request it could not frame, too slow, or no room for
  // the connection), so the application can log it; on the loop's thread.
  virtual void Refused(int /*status*/, const std::string& /*detail*/) {}
};

// An HTTP/1.1 response with a Content-Length (and Connection: close if `close`).
std::string ResponseBytes(const ApiResponse& response, bool close);

class ConnectionLoop {
 public:
  struct Stats {
    std::atomic<uint64_t> accepted{0};
    std::atomic<uint64_t> refused_busy{0};  // over max_connections or max_buffered_bytes
    std::atomic<uint64_t> timed_out{0};     // 408 or cut while writing
    std::atomic<uint64_t> open{0};
  };

  ConnectionLoop(RequestProcessor& processor, ConnectionLoopConfig config);
  ~ConnectionLoop();
  ConnectionLoop(const ConnectionLoop&) = delete;
  ConnectionLoop& operator=(const ConnectionLoop&) = delete;

  // Binds and listens; returns the port (useful with port 0). Throws std::runtime_error with
  // the reason (address not on this machine, port in use, ...).
  int Listen(const std::string& host, int port);
  // Serves until Stop(); returns once every request handed to a worker has been answered.
  void Run();
  // Safe from any thread (not from a signal handler).
  void Stop();

  const Stats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Stats stats_;
};

}  // namespace cleanmap::api
