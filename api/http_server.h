// The HTTP front-end: cpp-httplib serving a Router, with explicit limits on body size, time and
// connections, static files for the tablet page, and a clean stop (in-flight requests finish).
#pragma once

#include <memory>
#include <string>

namespace cleanmap::api {

class Router;

struct HttpServerConfig {
  std::string bind = "127.0.0.1";  // loopback unless told otherwise
  int port = 8080;                 // 0: any free port (see HttpServer::Bind)
  int threads = 128;  // worker pool; each open connection holds one worker, so this is also
                      // the number of clients served at once
  size_t max_upload_bytes = 64 << 20;  // hard cap for any body (routes may set less)
  int read_timeout_s = 5;              // to receive a request (headers and body)
  int write_timeout_s = 5;             // to send a response
  int keep_alive_max = 100;            // requests per connection
  int keep_alive_timeout_s = 5;        // idle time before a kept-alive connection is closed
  // A connection's whole life: bounds a client that trickles bytes just inside the read timeout
  // (connection_reaper.h). Long enough for a 64 MiB upload at 2 MB/s.
  int max_connection_s = 60;
  std::string web_root;  // static files served at / (empty: none)
};

class HttpServer {
 public:
  HttpServer(const Router& router, const HttpServerConfig& config);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds the listening socket; returns the port. Throws std::runtime_error if it cannot.
  int Bind();
  // Serves until Stop(); returns after in-flight requests are answered.
  void Serve();
  // Safe from any thread (not from a signal handler).
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cleanmap::api
