#include "api/http_server.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "api/connection_loop.h"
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

// Why a request's headers are refused as ambiguous, or null. Framing (lengths, codings) was
// checked by the RequestFramer; two Authorization headers could be read as either token.
const char* AmbiguousHeaders(const httplib::Request& req) {
  if (req.get_header_value_count("Authorization") > 1) return "send one Authorization header";
  return nullptr;
}

// A whole request, already framed by the ConnectionLoop, as the stream httplib reads a request
// from; what httplib writes back is collected as the response.
class WholeRequestStream final : public httplib::Stream {
 public:
  WholeRequestStream(std::string_view request, const Peer& peer, std::string* response)
      : request_(request), peer_(peer), response_(response) {}
  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, request_.size() - position_);
    std::memcpy(ptr, request_.data() + position_, n);
    position_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    response_->append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = peer_.ip;
    port = peer_.port;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = peer_.local_ip;
    port = peer_.local_port;
  }
  // Not a socket: httplib only compares it with FD_SETSIZE (select() cannot watch beyond it).
  socket_t socket() const override { return 0; }

 private:
  std::string_view request_;
  size_t position_ = 0;
  const Peer& peer_;
  std::string* response_;
};

// httplib's routing, static files and response writing, applied to one whole request.
class WholeRequestServer : public httplib::Server {
 public:
  // Returns whether the response asks to close the connection.
  bool Process(std::string_view request, const Peer& peer, bool last, std::string* response) {
    WholeRequestStream stream(request, peer, response);
    bool closed = false;
    // The loop has answered "100 Continue" already, before the body was sent.
    const bool ok = process_request(stream, last, closed,
                                    [](httplib::Request& req) { req.headers.erase("Expect"); });
    return !ok || closed || AsksToClose(*response);
  }

 private:
  static bool AsksToClose(const std::string& response) {
    const size_t head_end = std::min(response.find("\r\n\r\n"), response.size());
    std::string head = response.substr(0, head_end);
    std::transform(head.begin(), head.end(), head.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return head.find("\r\nconnection: close") != std::string::npos;
  }
};

// On every answer. The page loads only its own script, styles and the API (inline styles are
// allowed for the mission report, which the page opens from a blob and which inherits this
// policy); images may come from blobs (heatmaps fetched with the token). No other site may frame
// it (clickjacking), and no browser may guess a type other than the one sent.
httplib::Headers SecurityHeaders() {
  return {
      {"X-Content-Type-Options", "nosniff"},
      {"Content-Security-Policy",
       "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
       "img-src 'self' blob: data:; connect-src 'self' blob:; object-src 'none'; base-uri 'none'; "
       "form-action 'self'; frame-ancestors 'none'"},
      {"X-Frame-Options", "DENY"},
      {"Referrer-Policy", "no-referrer"}};
}

// A web root of "/" (or one that resolves to it) would serve the whole filesystem to anyone.
void RefuseRiskyWebRoot(const std::string& web_root) {
  std::error_code error;
  const auto resolved = std::filesystem::weakly_canonical(web_root, error);
  if (!error && resolved == resolved.root_path()) {
    throw std::runtime_error("web root '" + web_root +
                             "' is the filesystem's root: serve the web page's folder instead");
  }
}

ApiRequest HeadRequest(const RequestHead& head) {
  ApiRequest request;
  request.method = head.method;
  request.path = head.path;
  request.headers = head.LowerCaseHeaders();
  return request;
}

}  // namespace

// Whether the request this worker is on went to the router (which logs it), and when it
// started: static files of the web page are logged by httplib's logger hook instead.
thread_local bool routed = false;
thread_local const char* unrouted_label = "web";  // or "refused" by the pre-routing checks
thread_local std::chrono::steady_clock::time_point started;

struct HttpServer::Impl : public RequestProcessor {
  const Router& router;
  HttpServerConfig config;
  WholeRequestServer server;
  ConnectionLoop loop;

  static ConnectionLoopConfig LoopConfig(const HttpServerConfig& c) {
    ConnectionLoopConfig loop;
    loop.workers = std::max(1, c.threads);
    loop.max_connections = static_cast<size_t>(std::max(1, c.max_connections));
    loop.max_buffered_bytes = c.max_buffered_bytes;
    loop.idle_timeout_s = c.keep_alive_timeout_s;
    loop.head_timeout_s = c.read_timeout_s;
    loop.body_timeout_s = c.read_timeout_s;
    loop.write_timeout_s = c.write_timeout_s;
    loop.min_rate_bytes_s = std::max(1, c.min_transfer_rate);
    loop.keep_alive_max = std::max(1, c.keep_alive_max);
    loop.framer.max_head_bytes = static_cast<size_t>(std::max(1024, c.max_header_bytes));
    loop.framer.max_headers = static_cast<size_t>(std::max(1, c.max_headers));
    return loop;
  }

  Impl(const Router& r, const HttpServerConfig& c)
      : router(r), config(c), loop(*this, LoopConfig(c)) {}

  // No route, no token, a role that may not call it: answered from the head, and not a byte of
  // the body is kept. Else the body may be read up to the route's limit.
  HeadVerdict CheckHead(const RequestHead& head) override {
    HeadVerdict verdict;
    verdict.max_body_bytes =
        std::min(router.MaxBodyFor(head.method, head.path), config.max_upload_bytes);
    if (head.content_length > verdict.max_body_bytes) {
      verdict.refusal =
          ResponseBytes(Problem(413, "Payload too large",
                                "Content-Length " + std::to_string(head.content_length) +
                                    " exceeds this route's limit of " +
                                    std::to_string(verdict.max_body_bytes) + " bytes"),
                        true);
    } else if (auto refusal = router.RefuseBeforeBody(HeadRequest(head))) {
      verdict.refusal = ResponseBytes(*refusal, true);
    }
    return verdict;
  }

  // Requests the loop could not hand on still get their access line: no route was matched, and
  // the method may not even have been read.
  void Refused(int status, const std::string& detail) override {
    if (AccessLog* log = router.access_log()) {
      log->Record({"-", "refused", status, 0, 0.0, "", detail});
    }
  }

  Answer Process(std::string_view request, const Peer& peer, bool last) override {
    Answer answer;
    answer.close = server.Process(request, peer, last, &answer.response);
    return answer;
  }

  void Handle(const httplib::Request& req, httplib::Response& res) {
    routed = true;  // the router writes this request's access line
    // An API answer is whole: httplib would otherwise cut it to the client's Range (or build a
    // multipart body of many). Range stays for the web page's static files.
    auto& whole = const_cast<httplib::Request&>(req);
    whole.ranges.clear();
    whole.headers.erase("Range");
    Write(router.Dispatch(ToApiRequest(req)), res);
  }

  // A request with a body, whole in memory (the loop checked its head and bounded it): httplib
  // hands it through a reader, whatever its framing (chunked bodies are decoded here).
  void HandleWithBody(const httplib::Request& req, httplib::Response& res,
                      const httplib::ContentReader& read) {
    const size_t limit = std::min(router.MaxBodyFor(req.method, req.path), config.max_upload_bytes);
    std::string body;
    bool too_large = false;
    const bool complete = read([&](const char* data, size_t length) {
      if (length > limit - body.size()) return !(too_large = true);
      body.append(data, length);
      return true;
    });
    if (too_large || !complete) {
      Write(too_large ? Problem(413, "Payload too large",
                                "the body exceeds this route's limit of " + std::to_string(limit) +
                                    " bytes")
                      : Problem(400, "Bad request", "the request body is malformed", "",
                                "malformed-request"),
            res);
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
  s.set_payload_max_length(config.max_upload_bytes);
  s.set_keep_alive_max_count(static_cast<size_t>(std::max(1, config.keep_alive_max)));
  s.set_keep_alive_timeout(config.keep_alive_timeout_s);
  s.set_default_headers(SecurityHeaders());
  if (!config.web_root.empty()) RefuseRiskyWebRoot(config.web_root);
  if (!config.web_root.empty() && !s.set_mount_point("/", config.web_root)) {
    throw std::runtime_error("web root '" + config.web_root + "' is not a folder");
  }
  s.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    routed = false;
    unrouted_label = "refused";  // until the checks below pass
    started = std::chrono::steady_clock::now();
    // Many overlapping ranges (bytes=0-,0-,...) would build a response thousands of times the
    // file's size in memory; one range is what players and resumed downloads ask for. With more,
    // the whole file is sent (a server may ignore Range, RFC 9110).
    if (req.ranges.size() > 1) {
      auto& whole = const_cast<httplib::Request&>(req);
      whole.ranges.clear();
      whole.headers.erase("Range");  // httplib answers 206 while the header is there
    }
    if (!HandMultipartThroughRaw(req)) {
      Write(Problem(400, "Bad request", "send one Content-Type header, not several", "",
                    "malformed-request"),
            res);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (const char* ambiguous = AmbiguousHeaders(req)) {
      Write(Problem(400, "Bad request", ambiguous, "", "malformed-request"), res);
      res.set_header("Connection", "close");
      return httplib::Server::HandlerResponse::Handled;
    }
    unrouted_label = "web";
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
  if (AccessLog* log = router.access_log()) {
    s.set_logger([log](const httplib::Request& req, const httplib::Response& res) {
      if (routed) return;
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      const size_t bytes = res.body.empty() ? res.content_length_ : res.body.size();
      log->Record({req.method, unrouted_label, res.status, bytes, seconds, "", ""});
    });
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
  impl_->config.port = impl_->loop.Listen(impl_->config.bind, impl_->config.port);
  return impl_->config.port;
}

void HttpServer::Serve() { impl_->loop.Run(); }

void HttpServer::Stop() { impl_->loop.Stop(); }

}  // namespace cleanmap::api
