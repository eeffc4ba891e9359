#include "api/http_server.h"

#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <algorithm>
#include <cctype>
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

// Why a request's headers are refused as ambiguous, or null. Two lengths, or a length beside a
// chunked encoding, are what request smuggling is made of: a proxy and this server could read
// different bodies. A chunked body is read only where a route takes one
// (HttpServer::Impl::HandleWithBody bounds it); httplib would read it whole into memory anywhere
// else.
const char* AmbiguousHeaders(const httplib::Request& req) {
  const bool chunked = req.has_header("Transfer-Encoding");
  if (req.get_header_value_count("Content-Length") > 1) return "send one Content-Length header";
  if (req.get_header_value_count("Authorization") > 1) return "send one Authorization header";
  if (chunked && req.has_header("Content-Length")) {
    return "send Content-Length or Transfer-Encoding, not both";
  }
  std::string coding = req.get_header_value("Transfer-Encoding");
  std::transform(coding.begin(), coding.end(), coding.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (req.get_header_value_count("Transfer-Encoding") > 1 || (chunked && coding != "chunked")) {
    return "the only transfer coding accepted is a single chunked";
  }
  const bool takes_body = req.method == "POST" || req.method == "PUT" || req.method == "PATCH" ||
                          req.method == "DELETE";
  if (chunked && !takes_body) return "this method takes no body";
  return nullptr;
}

}  // namespace

struct HttpServer::Impl {
  const Router& router;
  HttpServerConfig config;
  httplib::Server server;
  socket_t listen_socket = INVALID_SOCKET;

  Impl(const Router& r, const HttpServerConfig& c) : router(r), config(c) {}

  void Handle(const httplib::Request& req, httplib::Response& res) {
    // An API answer is whole: httplib would otherwise cut it to the client's Range (or build a
    // multipart body of many). Range stays for the web page's static files.
    auto& whole = const_cast<httplib::Request&>(req);
    whole.ranges.clear();
    whole.headers.erase("Range");
    Write(router.Dispatch(ToApiRequest(req)), res);
  }

  // A request with a body: refused from its headers if it would be anyway (no route, no token,
  // a role that may not call it), without keeping a byte of the body; else the body is read up
  // to the route's limit, whatever its framing (chunked bodies declare no length), and the read
  // stops at the first byte over it.
  void HandleWithBody(const httplib::Request& req, httplib::Response& res,
                      const httplib::ContentReader& read) {
    if (auto refusal = router.RefuseBeforeBody(ToApiRequest(req))) {
      Write(*refusal, res);
      if (req.has_header("Transfer-Encoding")) {
        // No length, so no bound but the route's: answered at once, and the client is told to
        // close (the unread body must not be taken for a request).
        res.set_header("Connection", "close");
      } else {
        // A declared length within the route's limit (checked before routing) is read and
        // dropped, so that a client that sends its whole body before reading gets the answer.
        read([](const char*, size_t) { return true; });
      }
      return;
    }
    const size_t limit = router.MaxBodyFor(req.method, req.path);
    std::string body;
    bool too_large = false;
    const bool complete = read([&](const char* data, size_t length) {
      if (length > limit - body.size()) return !(too_large = true);
      body.append(data, length);
      return true;
    });
    if (too_large) {
      Write(Problem(413, "Payload too large",
                    "the body exceeds this route's limit of " + std::to_string(limit) + " bytes"),
            res);
      res.set_header("Connection", "close");
      return;
    }
    if (!complete) {
      Write(Problem(400, "Bad request", "the request body was cut short or malformed"), res);
      res.set_header("Connection", "close");
      return;
    }
    // httplib hands the request as const; its body is this handler's to fill.
    const_cast<httplib::Request&>(req).body = std::move(body);
    Handle(req, res);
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
    // Many overlapping ranges (bytes=0-,0-,...) would build a response thousands of times the
    // file's size in memory; one range is what players and resumed downloads ask for. With more,
    // the whole file is sent (a server may ignore Range, RFC 9110).
    if (req.ranges.size() > 1) {
      auto& whole = const_cast<httplib::Request&>(req);
      whole.ranges.clear();
      whole.headers.erase("Range");  // httplib answers 206 while the header is there
    }
    if (!HandMultipartThroughRaw(req)) {
      Write(Problem(400, "Bad request", "send one Content-Type header, not several"), res);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (const char* ambiguous = AmbiguousHeaders(req)) {
      Write(Problem(400, "Bad request", ambiguous), res);
      res.set_header("Connection", "close");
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
  auto with_body = [this](const httplib::Request& req, httplib::Response& res,
                          const httplib::ContentReader& read) {
    impl_->HandleWithBody(req, res, read);
  };
  for (const char* pattern : {".*"}) {
    s.Get(pattern, handler);
    // httplib picks the content-reader handler for a request with a body, the other without.
    s.Post(pattern, with_body);
    s.Post(pattern, handler);
    s.Put(pattern, with_body);
    s.Put(pattern, handler);
    s.Patch(pattern, with_body);
    s.Patch(pattern, handler);
    s.Delete(pattern, with_body);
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
