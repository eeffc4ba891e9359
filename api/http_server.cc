#include "api/http_server.h"

#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <algorithm>
#include <stdexcept>

#include "api/connection_reaper.h"
#include "api/httplib_request.h"
#include "api/multipart.h"
#include "api/router.h"

namespace cleanmap::api {
namespace {

void Write(const ApiResponse& from, httplib::Response& to) {
  to.status = from.status;
  for (const auto& [name, value] : from.headers) to.set_header(name, value);
  if (!from.content_type.empty()) {
    to.set_content(from.body, from.content_type.c_str());
  } else {
    to.body = from.body;
  }
}

// cpp-httplib 0.11.4 parses multipart/form-data while reading and rejects valid bodies that
// arrive in small segments, so it must not see such a body as multipart: the Content-Type moves
// to kRawMultipartHeader before the body is read (httplib then reads it raw), ToApiRequest moves
// it back, and the router parses the parts (api/multipart.h). The pre-routing hook sees the
// request as const, but httplib's Request object itself is not const.
//
// Returns false for a request with more than one Content-Type: which one holds is unclear, and
// httplib would parse the one left behind.
bool HandMultipartThroughRaw(const httplib::Request& const_req) {
  auto& req = const_cast<httplib::Request&>(const_req);
  req.headers.erase(kRawMultipartHeader);  // never taken from the client
  if (req.headers.count("Content-Type") > 1) return false;
  const auto it = req.headers.find("Content-Type");
  if (it == req.headers.end() || !IsMultipartFormData(it->second)) return true;
  std::string content_type = it->second;
  req.headers.erase(it);
  req.headers.emplace(kRawMultipartHeader, std::move(content_type));
  return true;
}

}  // namespace

struct HttpServer::Impl {
  const Router& router;
  HttpServerConfig config;
  httplib::Server server;
  socket_t listen_socket = INVALID_SOCKET;

  Impl(const Router& r, const HttpServerConfig& c) : router(r), config(c) {}

  void Handle(const httplib::Request& req, httplib::Response& res) {
    Write(router.Dispatch(ToApiRequest(req)), res);
  }
};

HttpServer::HttpServer(const Router& router, const HttpServerConfig& config)
    : impl_(std::make_unique<Impl>(router, config)) {
  httplib::Server& s = impl_->server;
  const int threads = std::max(1, config.threads);
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  s.set_payload_max_length(config.max_upload_bytes);
  s.set_read_timeout(config.read_timeout_s, 0);
  s.set_write_timeout(config.write_timeout_s, 0);
  s.set_keep_alive_max_count(static_cast<size_t>(std::max(1, config.keep_alive_max)));
  s.set_keep_alive_timeout(config.keep_alive_timeout_s);
  // TCP_NODELAY: a response goes out as headers then body; with Nagle's algorithm and the
  // client's delayed ACK each kept-alive request would wait ~40 ms. Accepted sockets inherit it.
  s.set_socket_options([this](socket_t sock) {
    impl_->listen_socket = sock;
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  });
  if (!config.web_root.empty() && !s.set_mount_point("/", config.web_root)) {
    throw std::runtime_error("web root '" + config.web_root + "' is not a folder");
  }

  // Refuse an oversized body from its Content-Length, before reading it.
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!HandMultipartThroughRaw(req)) {
      Write(Problem(400, "Bad request", "send one Content-Type header, not several"), res);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_header("Content-Length")) {
      const std::string length = req.get_header_value("Content-Length");
      const size_t limit = impl_->router.MaxBodyFor(req.method, req.path);
      if (length.size() > 18 || std::stoull("0" + length) > limit) {
        Write(Problem(413, "Payload too large",
                      "Content-Length " + length + " exceeds this route's limit of " +
                          std::to_string(limit) + " bytes"),
              res);
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  auto handler = [this](const httplib::Request& req, httplib::Response& res) {
    impl_->Handle(req, res);
  };
  for (const char* pattern : {".*"}) {
    s.Get(pattern, handler);
    s.Post(pattern, handler);
    s.Put(pattern, handler);
    s.Patch(pattern, handler);
    s.Delete(pattern, handler);
    s.Options(pattern, handler);
  }
  // Errors raised by httplib itself (malformed request line, body over the hard cap, ...).
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const char* title = res.status == 413   ? "Payload too large"
                        : res.status == 400 ? "Bad request"
                        : res.status == 404 ? "Not found"
                                            : "Error";
    Write(Problem(res.status, title, "the server could not process " + req.path), res);
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    Write(Problem(500, "Internal error", "the server hit an unexpected error"), res);
  });
}

HttpServer::~HttpServer() { Stop(); }

int HttpServer::Bind() {
  httplib::Server& s = impl_->server;
  if (impl_->config.port == 0) {
    const int port = s.bind_to_any_port(impl_->config.bind);
    if (port < 0) throw std::runtime_error("cannot bind " + impl_->config.bind);
    impl_->config.port = port;
  } else if (!s.bind_to_port(impl_->config.bind, impl_->config.port)) {
    throw std::runtime_error("cannot listen on " + impl_->config.bind + ":" +
                             std::to_string(impl_->config.port) +
                             " (in use, or the address is not on this machine)");
  }
  // cpp-httplib listens with a backlog of 5: a burst of new clients overflows it and their SYNs
  // are retried a second later. Listening again on the bound socket only raises the backlog.
  if (impl_->listen_socket != INVALID_SOCKET) ::listen(impl_->listen_socket, SOMAXCONN);
  return impl_->config.port;
}

void HttpServer::Serve() {
  const ConnectionReaper reaper(impl_->config.port, impl_->config.max_connection_s);
  impl_->server.listen_after_bind();
}

void HttpServer::Stop() {
  if (impl_->server.is_running()) impl_->server.stop();
}

}  // namespace cleanmap::api
