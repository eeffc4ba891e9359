// The HTTP front-end: a ConnectionLoop (connection_loop.h) owns the sockets and frames requests;
// cpp-httplib parses each whole request and routes it to a Router or to the tablet page's static
// files. Explicit limits on sizes, time and connections; a clean stop (in-flight requests finish).
#pragma once

#include <memory>
#include <string>

namespace cleanmap::api {

class Router;

struct HttpServerConfig {
  std::string bind = "127.0.0.1";      // loopback unless told otherwise
  int port = 8080;                     // 0: any free port (see HttpServer::Bind)
  int threads = 16;                    // requests processed at once (connections cost no thread)
  int max_connections = 1024;          // open at once; beyond, a quick 503
  size_t max_upload_bytes = 64 << 20;  // hard cap for any body (routes may set less)
  size_t max_buffered_bytes = size_t{256} << 20;  // request bytes held at once, all clients
  int max_header_bytes = 32 << 10;                // request line and headers (431 beyond)
  int max_headers = 100;                          // header lines (431 beyond)
  int read_timeout_s = 10;   // a request's headers, from its first byte; and a body's allowance
  int write_timeout_s = 10;  // a response's allowance
  int min_transfer_rate = 16 << 10;  // bytes/s a body or response must move at, past its allowance
  int keep_alive_max = 100;          // requests per connection
  int keep_alive_timeout_s = 5;      // idle time before a kept-alive connection is closed
  std::string web_root;              // static files served at / (empty: none)
  bool access_log = true;            // a line per request (api/access_log.h) where the router logs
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
