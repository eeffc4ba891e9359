#include "api/connection_loop.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tests/testing/raw_http.h"

namespace cleanmap::api {
namespace {

// Answers each request with its request line; refuses bodies to /refuse from the head alone.
class EchoProcessor : public RequestProcessor {
 public:
  HeadVerdict CheckHead(const RequestHead& head) override {
    ++checks;
    HeadVerdict verdict;
    verdict.max_body_bytes = 1 << 20;
    if (head.path == "/refuse") {
      verdict.refusal = ResponseBytes(Problem(401, "Unauthorized", "no token"), true);
    }
    return verdict;
  }
  Answer Process(std::string_view request, const Peer& peer, bool) override {
    if (request.find("/slow") != std::string_view::npos) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    ApiResponse response;
    response.content_type = "text/plain";
    response.body = std::string(request.substr(0, request.find("\r\n"))) + " from " + peer.ip +
                    " body " + std::to_string(request.size() - request.find("\r\n\r\n") - 4);
    ++processed;
    return {ResponseBytes(response, false), false};
  }
  void Refused(int status, const std::string&) override {
    const std::lock_guard<std::mutex> lock(mutex);
    refused.push_back(status);
  }
  std::atomic<int> checks{0};
  std::atomic<int> processed{0};
  std::mutex mutex;
  std::vector<int> refused;  // what the loop answered itself, for the access log
};

class ConnectionLoopTest : public ::testing::Test {
 protected:
  void Start(ConnectionLoopConfig config) {
    loop_ = std::make_unique<ConnectionLoop>(processor_, config);
    port_ = loop_->Listen("127.0.0.1", 0);
    thread_ = std::thread([this] { loop_->Run(); });
  }
  void TearDown() override {
    if (loop_) loop_->Stop();
    if (thread_.joinable()) thread_.join();
    for (int fd : sockets_) ::close(fd);
  }

  int Connect() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port_));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    timeval timeout{10, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    sockets_.push_back(fd);
    return fd;
  }
  static void Send(int fd, const std::string& bytes) {
    ASSERT_EQ(::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(bytes.size()));
  }
  // One response (head and Content-Length body), or what arrived before the stream ended.
  // Bytes of the next response that came with it are kept for the next call on `fd`.
  std::string ReadResponse(int fd) { return testing::ReadReply(fd, &rest_[fd]); }
  // Whether the server has closed `fd` (end of stream after any bytes it still had to send).
  static bool ClosedByServer(int fd) {
    char buffer[4096];
    ssize_t n = 0;
    while ((n = ::recv(fd, buffer, sizeof buffer, 0)) > 0) {
    }
    return n == 0 || errno == ECONNRESET;
  }

  EchoProcessor processor_;
  std::unique_ptr<ConnectionLoop> loop_;
  std::thread thread_;
  int port_ = 0;
  std::vector<int> sockets_;
  std::map<int, std::string> rest_;
};

TEST_F(ConnectionLoopTest, SlowClientsHoldNoWorker) {
  ConnectionLoopConfig config;
  config.workers = 1;
  config.head_timeout_s = 30;
  Start(config);
  // 200 clients each stuck in the middle of a head, and 200 that sent nothing.
  std::vector<int> slow;
  for (int i = 0; i < 400; ++i) {
    slow.push_back(Connect());
    if (i % 2 == 0) Send(slow.back(), "GET /never HTTP/1.1\r\nHost: x\r\nX-Pad: ");
  }
  for (int i = 0; i < 20; ++i) {
    const int fd = Connect();
    Send(fd, "GET /fine HTTP/1.1\r\n\r\n");
    EXPECT_NE(ReadResponse(fd).find("GET /fine HTTP/1.1 from 127.0.0.1"), std::string::npos);
  }
  EXPECT_EQ(loop_->stats().open.load(), 400u + 20u);
  EXPECT_EQ(processor_.processed.load(), 20);
}

TEST_F(ConnectionLoopTest, PipelinedRequestsAreAnsweredInOrder) {
  Start({});
  const int fd = Connect();
  Send(fd,
       "GET /slow HTTP/1.1\r\n\r\nPOST /two HTTP/1.1\r\nContent-Length: 3\r\n\r\nabc"
       "GET /three HTTP/1.1\r\n\r\n");
  EXPECT_NE(ReadResponse(fd).find("GET /slow"), std::string::npos);
  EXPECT_NE(ReadResponse(fd).find("POST /two HTTP/1.1 from 127.0.0.1 body 3"), std::string::npos);
  EXPECT_NE(ReadResponse(fd).find("GET /three"), std::string::npos);
}

TEST_F(ConnectionLoopTest, ARefusedHeadIsAnsweredWithoutWaitingForTheBody) {
  Start({});
  const int fd = Connect();
  Send(fd, "POST /refuse HTTP/1.1\r\nContent-Length: 1000000\r\n\r\n");
  const std::string reply = ReadResponse(fd);
  EXPECT_EQ(reply.rfind("HTTP/1.1 401", 0), 0u) << reply;
  EXPECT_NE(reply.find("Connection: close"), std::string::npos);
  EXPECT_TRUE(ClosedByServer(fd));
  EXPECT_EQ(processor_.processed.load(), 0);
  // A body over the limit is refused from its declared length, and one that expects
  // "100 Continue" gets it only when its body will be read.
  const int over = Connect();
  Send(over, "POST /big HTTP/1.1\r\nContent-Length: 2000000\r\n\r\n");
  EXPECT_EQ(ReadResponse(over).rfind("HTTP/1.1 413", 0), 0u);
  const int expecting = Connect();
  Send(expecting, "POST /ok HTTP/1.1\r\nContent-Length: 2\r\nExpect: 100-continue\r\n\r\n");
  EXPECT_EQ(ReadResponse(expecting), "HTTP/1.1 100 Continue\r\n\r\n");
  Send(expecting, "hi");
  EXPECT_NE(ReadResponse(expecting).find("POST /ok HTTP/1.1 from 127.0.0.1 body 2"),
            std::string::npos);
}

TEST_F(ConnectionLoopTest, LateHeadsAndBodiesAreA408AndIdleConnectionsClose) {
  ConnectionLoopConfig config;
  config.head_timeout_s = 0.3;
  config.body_timeout_s = 0.3;
  config.idle_timeout_s = 0.3;
  Start(config);
  const int head = Connect();
  Send(head, "GET /x HTTP/1.1\r\n");
  EXPECT_EQ(ReadResponse(head).rfind("HTTP/1.1 408", 0), 0u);
  const int body = Connect();
  Send(body, "POST /x HTTP/1.1\r\nContent-Length: 10\r\n\r\nabc");
  EXPECT_EQ(ReadResponse(body).rfind("HTTP/1.1 408", 0), 0u);
  const int idle = Connect();
  EXPECT_TRUE(ClosedByServer(idle));
  EXPECT_EQ(loop_->stats().timed_out.load(), 2u);
  const std::lock_guard<std::mutex> lock(processor_.mutex);
  EXPECT_EQ(processor_.refused, (std::vector<int>{408, 408}));
}

TEST_F(ConnectionLoopTest, ConnectionsAndBufferedBytesOverTheirCapsAreA503) {
  ConnectionLoopConfig config;
  config.max_connections = 2;
  config.max_buffered_bytes = 600 << 10;
  Start(config);
  const int first = Connect();
  const int second = Connect();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // both admitted
  const int third = Connect();
  const std::string busy = ReadResponse(third);
  EXPECT_EQ(busy.rfind("HTTP/1.1 503", 0), 0u) << busy;
  EXPECT_NE(busy.find("Retry-After: 1"), std::string::npos);
  // Two bodies of 400 KiB at once do not fit 600 KiB: the second is refused, the first served.
  Send(first, "POST /a HTTP/1.1\r\nContent-Length: 409600\r\n\r\n" + std::string(300 << 10, 'a'));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Send(second, "POST /b HTTP/1.1\r\nContent-Length: 409600\r\n\r\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::send(second, std::string(400 << 10, 'b').data(), 400 << 10, MSG_NOSIGNAL);
  EXPECT_EQ(ReadResponse(second).rfind("HTTP/1.1 503", 0), 0u);
  Send(first, std::string(100 << 10, 'a'));
  EXPECT_NE(ReadResponse(first).find("POST /a HTTP/1.1 from 127.0.0.1 body 409600"),
            std::string::npos);
  const std::lock_guard<std::mutex> lock(processor_.mutex);
  EXPECT_EQ(processor_.refused, (std::vector<int>{503, 503}));
}

TEST_F(ConnectionLoopTest, AHalfClosedClientGetsItsAnswerAndStopFinishesInFlightWork) {
  Start({});
  const int fd = Connect();
  Send(fd, "GET /half HTTP/1.1\r\n\r\n");
  ::shutdown(fd, SHUT_WR);
  EXPECT_NE(ReadResponse(fd).find("GET /half"), std::string::npos);
  EXPECT_TRUE(ClosedByServer(fd));
  const int slow = Connect();
  Send(slow, "GET /slow HTTP/1.1\r\n\r\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // in a worker now
  loop_->Stop();
  const std::string reply = ReadResponse(slow);
  EXPECT_NE(reply.find("GET /slow"), std::string::npos) << reply;
  thread_.join();
}

}  // namespace
}  // namespace cleanmap::api
