#include "api/connection_loop.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <vector>

#include "api/problem_types.h"

namespace cleanmap::api {
namespace {

using Clock = std::chrono::steady_clock;

// Bodies larger than this (and every chunked one) wait for a worker to check the head (token,
// role, route's limit) before a byte of them is kept; smaller ones are read at once.
constexpr size_t kCheckHeadAbove = 64 << 10;

const char* Reason(int status) {
  switch (status) {
    case 100:
      return "Continue";
    case 200:
      return "OK";
    case 201:
      return "Created";
    case 204:
      return "No Content";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 409:
      return "Conflict";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    case 505:
      return "HTTP Version Not Supported";
    default:
      return status < 400 ? "OK" : "Error";
  }
}

const char* TitleFor(int status) {
  switch (status) {
    case 408:
      return "Request timeout";
    case 413:
      return "Payload too large";
    case 414:
      return "URI too long";
    case 431:
      return "Request headers too large";
    case 503:
      return "Service unavailable";
    case 505:
      return "HTTP version not supported";
    default:
      return "Bad request";
  }
}

// What the loop refuses is the HTTP exchange itself, never a route's input.
const char* LoopProblemKind(int status) {
  switch (status) {
    case 400:
      return "malformed-request";
    case 503:
      return "server-busy";
    default:
      return DefaultProblemName(status);
  }
}

std::string ProblemBytes(int status, const std::string& detail) {
  ApiResponse problem = Problem(status, TitleFor(status), detail, "", LoopProblemKind(status));
  if (status == 503) problem.headers.emplace_back("Retry-After", "1");
  return ResponseBytes(problem, true);
}

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// A fixed set of threads running posted tasks in order; joins on destruction once all ran.
class WorkerPool {
 public:
  explicit WorkerPool(int threads) {
    for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { Work(); });
  }
  ~WorkerPool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    ready_.notify_all();
    for (auto& thread : threads_) thread.join();
  }
  void Post(std::function<void()> task) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      tasks_.push_back(std::move(task));
    }
    ready_.notify_one();
  }

 private:
  void Work() {
    while (true) {
      std::function<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return stop_ || !tasks_.empty(); });
        if (tasks_.empty()) return;
        task = std::move(tasks_.front());
        tasks_.pop_front();
      }
      task();
    }
  }

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> tasks_;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

std::string IpOf(const sockaddr_storage& address, int* port) {
  char text[INET6_ADDRSTRLEN] = "";
  if (address.ss_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(&address);
    ::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
    *port = ntohs(in->sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&address);
    ::inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof text);
    *port = ntohs(in6->sin6_port);
  }
  return text;
}

// Sends as much of `bytes` as the socket takes without blocking; returns how much.
size_t SendWhatFits(int fd, const std::string& bytes) {
  size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n =
        ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // full, or an error the loop sees when it writes the rest
    }
  }
  return sent;
}

Peer PeerOf(int fd) {
  Peer peer;
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
    peer.ip = IpOf(address, &peer.port);
  }
  length = sizeof address;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
    peer.local_ip = IpOf(address, &peer.local_port);
  }
  return peer;
}

}  // namespace

std::string ResponseBytes(const ApiResponse& response, bool close) {
  std::string out =
      "HTTP/1.1 " + std::to_string(response.status) + " " + Reason(response.status) + "\r\n";
  if (!response.content_type.empty()) out += "Content-Type: " + response.content_type + "\r\n";
  out += "X-Content-Type-Options: nosniff\r\n";
  for (const auto& [name, value] : response.headers) out += name + ": " + value + "\r\n";
  out += "Content-Length: " + std::to_string(response.body.size()) + "\r\n";
  if (close) out += "Connection: close\r\n";
  out += "\r\n";
  out += response.body;
  return out;
}

// One client connection. Its phase says who owns it: the loop while reading, writing or
// lingering; a worker while checking a head or processing a request (the loop then does not
// watch its socket, so it cannot be closed under the worker).
struct Connection {
  enum class Phase { kReading, kChecking, kProcessing, kWriting, kLingering };

  int fd = -1;
  uint64_t id = 0;
  Peer peer;
  Phase phase = Phase::kReading;
  uint32_t watched = 0;  // the epoll events registered (0: not registered)
  std::string in;        // unprocessed bytes, the current request's first at 0
  RequestFramer framer;
  bool request_begun = false;
  bool body_allowed = false;  // CheckHead passed
  Clock::time_point body_started;
  Clock::time_point deadline;
  std::string out;
  size_t sent = 0;
  bool close_after_write = false;
  int served = 0;
  size_t processing_bytes = 0;  // the request a worker holds
  bool input_closed = false;    // the client shut its side after sending
};

struct ConnectionLoop::Impl {
  struct Completion {
    uint64_t id;
    bool head_check;
    RequestProcessor::HeadVerdict verdict;
    RequestProcessor::Answer answer;
    size_t sent = 0;  // of the answer, by the worker
  };

  static constexpr uint64_t kListenId = 0;
  static constexpr uint64_t kWakeId = 1;

  RequestProcessor& processor;
  ConnectionLoopConfig config;
  Stats& stats;
  int listen_fd = -1;
  int epoll_fd = -1;
  int wake_fd = -1;
  int spare_fd = -1;  // closed to accept (and refuse) a client when out of descriptors
  uint64_t next_id = kWakeId + 1;
  std::unordered_map<uint64_t, std::unique_ptr<Connection>> connections;
  size_t buffered = 0;  // bytes held in all connections' `in` and in workers
  std::atomic<bool> stopping{false};
  std::mutex completions_mutex;
  std::vector<Completion> completions;
  std::unique_ptr<WorkerPool> workers;

  Impl(RequestProcessor& p, ConnectionLoopConfig c, Stats& s)
      : processor(p), config(std::move(c)), stats(s) {
    epoll_fd = ::epoll_create1(EPOLL_CLOEXEC);
    wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    spare_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (epoll_fd < 0 || wake_fd < 0) throw std::runtime_error("cannot create an event loop");
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.u64 = kWakeId;
    ::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, wake_fd, &event);
  }

  ~Impl() {
    for (auto& [id, c] : connections) ::close(c->fd);
    for (int fd : {listen_fd, epoll_fd, wake_fd, spare_fd}) {
      if (fd >= 0) ::close(fd);
    }
  }

  void Wake() {
    const uint64_t one = 1;
    [[maybe_unused]] const auto written = ::write(wake_fd, &one, sizeof one);
  }

  void Watch(Connection& c, uint32_t events) {
    if (events == c.watched) return;
    epoll_event event{};
    event.events = events;
    event.data.u64 = c.id;
    const int op = c.watched == 0 ? EPOLL_CTL_ADD : events == 0 ? EPOLL_CTL_DEL : EPOLL_CTL_MOD;
    ::epoll_ctl(epoll_fd, op, c.fd, &event);
    c.watched = events;
  }

  void Close(Connection& c) {
    Watch(c, 0);
    ::close(c.fd);
    buffered -= c.in.size() + c.processing_bytes;
    --stats.open;
    connections.erase(c.id);  // destroys c
  }

  void Run();
  void HandleEvent(uint64_t id, uint32_t events);
  void AcceptAll();
  void Admit(int fd);
  void ReadFrom(Connection& c);
  void Advance(Connection& c);
  void StartCheck(Connection& c);
  void AllowBody(Connection& c, size_t max_body_bytes);
  void CloseIfStillReading(uint64_t id);
  void StartProcessing(Connection& c);
  void Finish(const Completion& done);
  void Respond(Connection& c, std::string response, bool close, size_t already_sent = 0);
  void Refuse(Connection& c, int status, const std::string& detail);
  void WriteTo(Connection& c);
  void Linger(Connection& c);
  void Sweep(Clock::time_point now);
  void DrainCompletions();
};

void ConnectionLoop::Impl::AcceptAll() {
  while (true) {
    const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      Admit(fd);
      continue;
    }
    if (errno == EINTR || errno == ECONNABORTED) continue;
    if ((errno == EMFILE || errno == ENFILE) && spare_fd >= 0) {
      // Out of descriptors: free the spare to take the client off the queue and tell it, so it
      // does not sit in the backlog (and keep the listener readable) forever.
      ::close(spare_fd);
      const int refused = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
      if (refused >= 0) {
        const std::string busy = ProblemBytes(503, "the server has too many connections open");
        [[maybe_unused]] const auto n = ::send(refused, busy.data(), busy.size(), MSG_NOSIGNAL);
        ::close(refused);
        ++stats.refused_busy;
        processor.Refused(503, "out of file descriptors");
      }
      spare_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
      continue;
    }
    return;  // EAGAIN, or an error the next readiness will show again
  }
}

void ConnectionLoop::Impl::Admit(int fd) {
  ++stats.accepted;
  if (connections.size() >= config.max_connections || stopping) {
    const std::string busy = ProblemBytes(503, "the server has too many connections open");
    [[maybe_unused]] const auto n = ::send(fd, busy.data(), busy.size(), MSG_NOSIGNAL);
    ::close(fd);
    ++stats.refused_busy;
    processor.Refused(503, "the server has too many connections open");
    return;
  }
  // A response goes out as one write, but a client's delayed ACK would still hold the last
  // segment of a large one ~40 ms under Nagle's algorithm.
  const int yes = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  auto c = std::make_unique<Connection>();
  c->fd = fd;
  c->id = next_id++;
  c->peer = PeerOf(fd);
  c->framer = RequestFramer(config.framer);
  c->deadline = Clock::now() + Seconds(config.idle_timeout_s);
  Connection& ref = *c;
  connections.emplace(c->id, std::move(c));
  ++stats.open;
  Watch(ref, EPOLLIN | EPOLLRDHUP);
}

void ConnectionLoop::Impl::HandleEvent(uint64_t id, uint32_t events) {
  if (id == kListenId) return AcceptAll();
  if (id == kWakeId) {
    uint64_t count = 0;
    [[maybe_unused]] const auto n = ::read(wake_fd, &count, sizeof count);
    return DrainCompletions();
  }
  const auto it = connections.find(id);
  if (it == connections.end()) return;
  Connection& c = *it->second;
  if (c.phase == Connection::Phase::kWriting) {
    if (events & (EPOLLERR | EPOLLHUP)) return Close(c);
    return WriteTo(c);
  }
  if (c.phase == Connection::Phase::kReading || c.phase == Connection::Phase::kLingering) {
    return ReadFrom(c);
  }
}

void ConnectionLoop::Impl::ReadFrom(Connection& c) {
  char chunk[64 << 10];
  while (true) {
    const ssize_t n = ::recv(c.fd, chunk, sizeof chunk, 0);
    if (n == 0 && c.phase == Connection::Phase::kReading && !c.in.empty() && !c.input_closed) {
      // Shut after sending (HTTP/1.1 allows a half-close): what is whole is still answered.
      c.input_closed = true;
      Watch(c, 0);
      const uint64_t id = c.id;
      Advance(c);  // may answer, and even close, the connection
      return CloseIfStillReading(id);
    }
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      return Close(c);  // the client is gone: nothing of a partial request was acknowledged
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (c.phase == Connection::Phase::kLingering) continue;  // dropped unread
    if (buffered + static_cast<size_t>(n) > config.max_buffered_bytes) {
      return Refuse(c, 503, "the server is holding too many request bodies; retry shortly");
    }
    if (!c.request_begun) {
      c.request_begun = true;
      c.deadline = Clock::now() + Seconds(config.head_timeout_s);
    }
    c.in.append(chunk, static_cast<size_t>(n));
    buffered += static_cast<size_t>(n);
    if (c.in.size() >= config.framer.max_head_bytes || static_cast<size_t>(n) < sizeof chunk) {
      break;  // frame what there is before reading more
    }
  }
  if (c.phase == Connection::Phase::kReading) Advance(c);
}

void ConnectionLoop::Impl::Advance(Connection& c) {
  switch (c.framer.Advance(c.in)) {
    case RequestFramer::Status::kNeedMore:
      if (c.body_allowed && c.framer.head().chunked) {
        // A chunked body declares no size: its allowance grows with what has arrived.
        c.deadline =
            c.body_started + Seconds(config.body_timeout_s +
                                     static_cast<double>(c.in.size()) / config.min_rate_bytes_s);
      }
      return;
    case RequestFramer::Status::kHeadReady:
      // A small body costs less to hold than a round trip to a worker before it: the worker
      // that processes the request checks its token and limit as well.
      if (c.framer.head().chunked || c.framer.head().content_length > kCheckHeadAbove) {
        return StartCheck(c);
      }
      return AllowBody(c, c.framer.head().content_length);
    case RequestFramer::Status::kComplete:
      return StartProcessing(c);
    case RequestFramer::Status::kError:
      return Refuse(c, c.framer.error_status(), c.framer.error_detail());
  }
}

void ConnectionLoop::Impl::StartCheck(Connection& c) {
  c.phase = Connection::Phase::kChecking;
  Watch(c, 0);
  const uint64_t id = c.id;
  const RequestHead* head = &c.framer.head();  // the connection outlives the check
  workers->Post([this, id, head] {
    Completion done{id, true, {}, {}};
    try {
      done.verdict = processor.CheckHead(*head);
    } catch (const std::exception&) {
      done.verdict.refusal = ProblemBytes(400, "the request head could not be checked");
    }
    {
      const std::lock_guard<std::mutex> lock(completions_mutex);
      completions.push_back(std::move(done));
    }
    Wake();
  });
}

void ConnectionLoop::Impl::StartProcessing(Connection& c) {
  c.phase = Connection::Phase::kProcessing;
  Watch(c, 0);
  const size_t length = c.framer.request_bytes();
  auto request = std::make_shared<std::string>(c.in, 0, length);
  c.in.erase(0, length);
  c.processing_bytes = length;  // still counted in `buffered` until answered
  ++c.served;
  const bool last = stopping || c.input_closed || !c.framer.head().keep_alive ||
                    c.served >= config.keep_alive_max;
  c.close_after_write = last;
  const uint64_t id = c.id;
  const int fd = c.fd;
  const Peer* peer = &c.peer;
  workers->Post([this, id, fd, peer, request, last] {
    Completion done{id, false, {}, {}, 0};
    try {
      done.answer = processor.Process(*request, *peer, last);
    } catch (const std::exception&) {
      done.answer = {ProblemBytes(500, "the server hit an unexpected error"), true};
    }
    // The loop does not touch the socket while a worker has the request, so the worker sends
    // what the socket takes at once: the client gets its answer without waiting for the loop.
    done.sent = SendWhatFits(fd, done.answer.response);
    {
      const std::lock_guard<std::mutex> lock(completions_mutex);
      completions.push_back(std::move(done));
    }
    Wake();
  });
}

void ConnectionLoop::Impl::DrainCompletions() {
  std::vector<Completion> done;
  {
    const std::lock_guard<std::mutex> lock(completions_mutex);
    done.swap(completions);
  }
  for (const Completion& completion : done) Finish(completion);
}

void ConnectionLoop::Impl::Finish(const Completion& done) {
  const auto it = connections.find(done.id);
  if (it == connections.end()) return;
  Connection& c = *it->second;
  if (!done.head_check) {
    buffered -= c.processing_bytes;
    c.processing_bytes = 0;
    return Respond(c, done.answer.response, done.answer.close || c.close_after_write, done.sent);
  }
  if (done.verdict.refusal) return Respond(c, *done.verdict.refusal, true);
  c.phase = Connection::Phase::kReading;
  const bool input_closed = c.input_closed;
  if (!input_closed) Watch(c, EPOLLIN | EPOLLRDHUP);
  const uint64_t id = c.id;
  AllowBody(c, done.verdict.max_body_bytes);  // may answer, and even close, the connection
  if (input_closed) CloseIfStillReading(id);  // the rest of the body will never come
}

void ConnectionLoop::Impl::CloseIfStillReading(uint64_t id) {
  const auto it = connections.find(id);
  if (it != connections.end() && it->second->phase == Connection::Phase::kReading) {
    Close(*it->second);
  }
}

void ConnectionLoop::Impl::AllowBody(Connection& c, size_t max_body_bytes) {
  c.framer.SetBodyLimit(max_body_bytes);
  c.body_allowed = true;
  c.body_started = Clock::now();
  const RequestHead& head = c.framer.head();
  c.deadline =
      c.body_started + Seconds(config.body_timeout_s +
                               static_cast<double>(head.content_length) / config.min_rate_bytes_s);
  if (head.expects_continue && head.content_length <= max_body_bytes) {
    // The client waits for this before it sends the body; 25 bytes into an empty send buffer.
    static constexpr char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
    [[maybe_unused]] const auto n = ::send(c.fd, kContinue, sizeof kContinue - 1, MSG_NOSIGNAL);
  }
  Advance(c);
}

void ConnectionLoop::Impl::Respond(Connection& c, std::string response, bool close,
                                   size_t already_sent) {
  c.phase = Connection::Phase::kWriting;
  c.out = std::move(response);
  c.sent = already_sent;
  c.close_after_write = close || stopping;
  c.deadline = Clock::now() + Seconds(config.write_timeout_s +
                                      static_cast<double>(c.out.size()) / config.min_rate_bytes_s);
  WriteTo(c);
}

void ConnectionLoop::Impl::Refuse(Connection& c, int status, const std::string& detail) {
  if (status == 408) ++stats.timed_out;
  if (status == 503) ++stats.refused_busy;
  processor.Refused(status, detail);
  Respond(c, ProblemBytes(status, detail), true);
}

void ConnectionLoop::Impl::WriteTo(Connection& c) {
  while (c.sent < c.out.size()) {
    const ssize_t n = ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL);
    if (n > 0) {
      c.sent += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return Watch(c, EPOLLOUT);
    return Close(c);
  }
  c.out.clear();
  c.out.shrink_to_fit();
  if (c.close_after_write || c.input_closed) return Linger(c);
  c.framer.Reset();
  c.request_begun = !c.in.empty();
  c.body_allowed = false;
  c.phase = Connection::Phase::kReading;
  c.deadline =
      Clock::now() + Seconds(c.request_begun ? config.head_timeout_s : config.idle_timeout_s);
  Watch(c, EPOLLIN | EPOLLRDHUP);
  if (!c.in.empty()) Advance(c);  // a pipelined request is already here
}

// Closing with unread bytes in the receive buffer makes the kernel reset the connection, and a
// client still sending its body would lose the answer it has not read yet. So the write side is
// shut first and what still arrives is read and dropped, for a short while.
void ConnectionLoop::Impl::Linger(Connection& c) {
  ::shutdown(c.fd, SHUT_WR);
  buffered -= c.in.size();
  c.in.clear();
  c.in.shrink_to_fit();
  c.phase = Connection::Phase::kLingering;
  c.deadline = Clock::now() + std::chrono::seconds(2);
  Watch(c, EPOLLIN | EPOLLRDHUP);
}

void ConnectionLoop::Impl::Sweep(Clock::time_point now) {
  std::vector<Connection*> expired;
  for (auto& [id, c] : connections) {
    const bool owned_by_worker =
        c->phase == Connection::Phase::kChecking || c->phase == Connection::Phase::kProcessing;
    const bool stop_now = stopping && (c->phase == Connection::Phase::kReading ||
                                       c->phase == Connection::Phase::kLingering);
    if (!owned_by_worker && (now >= c->deadline || stop_now)) expired.push_back(c.get());
  }
  for (Connection* c : expired) {
    if (c->phase == Connection::Phase::kReading && c->request_begun && !stopping) {
      Refuse(*c, 408,
             c->framer.head_parsed() ? "the request body did not arrive in time"
                                     : "the request headers did not arrive in time");
    } else {
      if (c->phase == Connection::Phase::kWriting) ++stats.timed_out;
      Close(*c);
    }
  }
}

void ConnectionLoop::Impl::Run() {
  epoll_event events[256];
  auto next_sweep = Clock::now();
  while (true) {
    if (stopping && listen_fd >= 0) {
      ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, listen_fd, nullptr);
      ::close(listen_fd);
      listen_fd = -1;
    }
    if (stopping && connections.empty()) return;
    const int ready = ::epoll_wait(epoll_fd, events, 256, stopping ? 20 : 100);
    for (int i = 0; i < ready; ++i) HandleEvent(events[i].data.u64, events[i].events);
    const auto now = Clock::now();
    if (now >= next_sweep || stopping) {
      Sweep(now);
      next_sweep = now + std::chrono::milliseconds(100);
    }
  }
}

ConnectionLoop::ConnectionLoop(RequestProcessor& processor, ConnectionLoopConfig config)
    : impl_(std::make_unique<Impl>(processor, std::move(config), stats_)) {}

ConnectionLoop::~ConnectionLoop() = default;

int ConnectionLoop::Listen(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string where = host + ":" + std::to_string(port);
  if (const int error = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
      error != 0) {
    throw std::runtime_error("cannot listen on " + where + ": " + ::gai_strerror(error));
  }
  std::string reason = "no address";
  int fd = -1;
  for (const addrinfo* a = found; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, SOMAXCONN) != 0) {
      reason = std::strerror(errno);
      ::close(fd);
      fd = -1;
    }
  }
  ::freeaddrinfo(found);
  if (fd < 0) throw std::runtime_error("cannot listen on " + where + ": " + reason);
  // Every connection is a descriptor: allow as many as the hard limit does.
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur < files.rlim_max) {
    files.rlim_cur = files.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &files);
  }
  impl_->listen_fd = fd;
  epoll_event event{};
  event.events = EPOLLIN;
  event.data.u64 = Impl::kListenId;
  ::epoll_ctl(impl_->epoll_fd, EPOLL_CTL_ADD, fd, &event);
  sockaddr_storage bound{};
  socklen_t length = sizeof bound;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
  int bound_port = port;
  IpOf(bound, &bound_port);
  return bound_port;
}

void ConnectionLoop::Run() {
  impl_->workers = std::make_unique<WorkerPool>(impl_->config.workers);
  impl_->Run();
  impl_->workers.reset();  // every task has finished: Run returned with no connection left
}

void ConnectionLoop::Stop() {
  impl_->stopping = true;
  impl_->Wake();
}

}  // namespace cleanmap::api
