// The adversarial probe of issue 19, kept as tests. Each attack runs against the real server
// binary, on loopback, bounded in time and bytes, while 500 slow connections hang on the server
// (headers trickled a byte at a time, or nothing sent at all). Every attack must be refused
// quickly, /healthz must keep answering (p99 under 100 ms, no failures), the server's peak
// resident memory must stay under 300 MiB, and what was acknowledged must be stored.
// Eigen (through the map store) before httplib.h: the resolver header httplib pulls in defines
// a macro `res`.
#include "api/auth.h"
#include "mapstore/map_store.h"
// clang-format off
// clang-format on
#include <gtest/gtest.h>
#include <httplib.h>
#include <poll.h>
#include <sys/wait.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "tests/testing/raw_http.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The issue's bounds, for the release server: the plain build (CLEANMAP_SANITIZE=0
// scripts/test.sh, or ctest in build/) checks these. Under ASan and UBSan, scripts/test.sh's
// default, every request costs several times the CPU and memory (the zone attack peaked at
// 361 MiB there, 156 MiB plain), so the same checks run with wider bounds.
#ifdef CLEANMAP_SANITIZED
constexpr double kMaxHealthP99Ms = 400;
constexpr long kMaxPeakRssMiB = 1024;
#else
constexpr double kMaxHealthP99Ms = 100;
constexpr long kMaxPeakRssMiB = 300;
#endif

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Connections that never finish a request: half trickle an endless header a byte every 200 ms,
// half send nothing. One the server closes is opened again at once, so the pressure stays.
class SlowCrowd {
 public:
  SlowCrowd(int port, int count) : port_(port), fds_(static_cast<size_t>(count), -1) {
    for (size_t k = 0; k < fds_.size(); ++k) Open(k);
    thread_ = std::thread([this] { Run(); });
  }
  ~SlowCrowd() {
    stop_ = true;
    thread_.join();
    for (int fd : fds_) ::close(fd);
  }
  int reopened() const { return reopened_.load(); }

 private:
  void Open(size_t k) {
    if (fds_[k] >= 0) ::close(fds_[k]);
    fds_[k] = testing::ConnectToLoopback(port_, 1);
    if (fds_[k] >= 0 && k % 2 == 0) {
      testing::SendAll(fds_[k], "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: ");
    }
  }
  void Run() {
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      for (size_t k = 0; k < fds_.size() && !stop_; ++k) {
        pollfd p{fds_[k], POLLIN, 0};
        const bool closed =
            fds_[k] < 0 || (::poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP)));
        if (closed) {
          Open(k);
          ++reopened_;
        } else if (k % 2 == 0) {
          ::send(fds_[k], "s", 1, MSG_NOSIGNAL);
        }
      }
    }
  }

  int port_;
  std::vector<int> fds_;
  std::atomic<bool> stop_{false};
  std::atomic<int> reopened_{0};
  std::thread thread_;
};

struct Latencies {
  size_t count = 0;
  int failures = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

// GET /healthz in a loop, each on a new connection (as a load balancer's health check does).
class HealthProbe {
 public:
  explicit HealthProbe(int port) : port_(port), thread_([this] { Run(); }) {}
  Latencies Stop() {
    stop_ = true;
    thread_.join();
    Latencies out;
    out.count = ms_.size();
    out.failures = failures_;
    if (ms_.empty()) return out;
    std::sort(ms_.begin(), ms_.end());
    out.p50_ms = ms_[ms_.size() / 2];
    out.p99_ms = ms_[std::min(ms_.size() - 1, ms_.size() * 99 / 100)];
    out.max_ms = ms_.back();
    return out;
  }

 private:
  void Run() {
    while (!stop_) {
      const auto start = Clock::now();
      const int fd = testing::ConnectToLoopback(port_, 2);
      const std::string reply =
          fd < 0 ? ""
                 : (testing::SendAll(fd, "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"),
                    testing::ReadReply(fd));
      if (fd >= 0) ::close(fd);
      if (testing::StatusOf(reply) == 200) {
        ms_.push_back(MsSince(start));
      } else {
        ++failures_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  int port_;
  std::atomic<bool> stop_{false};
  std::vector<double> ms_;
  int failures_ = 0;
  std::thread thread_;
};

long PeakRssMiB(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6)) / 1024;
  }
  return -1;
}

std::string Bearer(const std::string& token) { return "Authorization: Bearer " + token + "\r\n"; }

class AttackTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("attack_test");
    const std::string db = dir_->File("map.db");
    {
      mapstore::MapStoreConfig config;
      config.path = db;
      mapstore::MapStore store(config);
      store.CreateSite({"shop", "Shop", "UTC", 0.2, 60});
      store.CreateSite({"depot", "Depot", "UTC", 0.2, 60});
      robot_ = new std::string(api::IssueToken(store, "robot", api::Role::kRobot));
      r1_ = new std::string(api::IssueToken(store, "r1", api::Role::kRobot, "r1", {"shop"}));
      operator_ = new std::string(api::IssueToken(store, "operator", api::Role::kOperator));
    }
    const std::string config = dir_->File("config.json");
    // Headers and bodies get 3 s past their size at 16 KiB/s: the crowd is cut and comes back.
    std::ofstream(config) << R"({"http": {"read_timeout_s": 3}})";
    server_ = new testing::ServerProcess(db, {"--config", config});
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
    delete robot_;
    delete r1_;
    delete operator_;
  }

  // Runs `attack` while 500 slow connections hang on the server and a probe checks /healthz.
  static void UnderAttack(const std::string& name, const std::function<void()>& attack) {
    SlowCrowd crowd(port(), 500);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // all of them connected
    HealthProbe probe(port());
    const auto start = Clock::now();
    attack();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // a few probes after it too
    const Latencies health = probe.Stop();
    const long rss = PeakRssMiB(server_->pid());
    std::cout << name << ": " << MsSince(start) / 1000 << " s; /healthz x" << health.count
              << " p50 " << health.p50_ms << " ms, p99 " << health.p99_ms << " ms, max "
              << health.max_ms << " ms, " << health.failures << " failed; server peak RSS " << rss
              << " MiB; slow connections reopened " << crowd.reopened() << "\n";
    EXPECT_GE(health.count, 10u) << name;
    EXPECT_EQ(health.failures, 0) << name;
    EXPECT_LT(health.p99_ms, kMaxHealthP99Ms) << name;
    EXPECT_LT(rss, kMaxPeakRssMiB) << name;
  }
  static int port() { return server_->port(); }
  static httplib::Headers Auth(const std::string& token) {
    return {{"Authorization", "Bearer " + token}};
  }
  static void CreateMission(const std::string& id) {
    httplib::Client http("127.0.0.1", port());
    const auto created =
        http.Post("/api/v1/sites/shop/missions", Auth(*robot_),
                  json{{"id", id}, {"start", "2026-12-07T10:00:00Z"}}.dump(), "application/json");
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 201) << created->body;
  }

  static testing::TempDir* dir_;
  static testing::ServerProcess* server_;
  static std::string* robot_;
  static std::string* r1_;  // acts for robot r1, on site shop only
  static std::string* operator_;
};

testing::TempDir* AttackTest::dir_ = nullptr;
testing::ServerProcess* AttackTest::server_ = nullptr;
std::string* AttackTest::robot_ = nullptr;
std::string* AttackTest::r1_ = nullptr;
std::string* AttackTest::operator_ = nullptr;

// Item 1: bodies of any framing are refused from their head when the token is missing or the
// declared length is over the route's limit; not a byte of them is kept.
TEST_F(AttackTest, HugeBodiesAreRefusedBeforeTheyAreRead) {
  UnderAttack("huge bodies", [] {
    std::vector<std::thread> senders;
    std::atomic<int> refused{0};
    for (int k = 0; k < 8; ++k) {
      senders.emplace_back([k, &refused] {
        const int fd = testing::ConnectToLoopback(port());
        const std::string head = k % 2 == 0
                                     ? "POST /api/v1/missions/m/poses HTTP/1.1\r\nHost: x\r\n"
                                       "Transfer-Encoding: chunked\r\n\r\n"
                                     : "POST /api/v1/missions/m/poses HTTP/1.1\r\nHost: x\r\n" +
                                           Bearer(*robot_) + "Content-Length: 536870912\r\n\r\n";
        testing::SendAll(fd, head);
        // 512 MiB of chunks follow, unless the server has answered and closed.
        const std::string chunk = "100000\r\n" + std::string(1 << 20, 'x') + "\r\n";
        for (int m = 0; m < 512; ++m) {
          pollfd p{fd, POLLIN, 0};
          if (::poll(&p, 1, 0) > 0 || testing::SendAll(fd, chunk) < chunk.size()) break;
        }
        const int status = testing::StatusOf(testing::ReadReply(fd));
        if (status == (k % 2 == 0 ? 401 : 413)) ++refused;
        ::close(fd);
      });
    }
    for (auto& sender : senders) sender.join();
    EXPECT_EQ(refused.load(), 8);
  });
}

// Item 2: overlapping ranges get the whole file once; API answers are whole.
TEST_F(AttackTest, ManyRangesCannotAmplifyAResponse) {
  UnderAttack("many ranges", [] {
    std::string ranges = "bytes=0-";
    for (int k = 0; k < 2700; ++k) ranges += ",0-";
    const std::string reply = testing::RawReply(
        port(),
        "GET /app.js HTTP/1.1\r\nHost: x\r\nConnection: close\r\nRange: " + ranges + "\r\n\r\n");
    EXPECT_EQ(testing::StatusOf(reply), 200);
    EXPECT_LT(reply.size(), 200u << 10);  // app.js is ~20 KB; amplified it was 53 MB
  });
}

// Item 3: the crowd itself, plus 200 connections that open and send nothing, and clients that
// trickle a byte a second: none takes a worker, each is cut when its time is up.
TEST_F(AttackTest, SlowAndIdleConnectionsDoNotStarveOthers) {
  UnderAttack("slow and idle connections", [] {
    std::vector<int> idle;
    for (int k = 0; k < 200; ++k) idle.push_back(testing::ConnectToLoopback(port()));
    const int trickler = testing::ConnectToLoopback(port());
    const auto start = Clock::now();
    std::string reply;
    for (char c : std::string("GET /healthz HTTP/1.1\r\nX-Pad: ") + std::string(100, 'p')) {
      if (::send(trickler, &c, 1, MSG_NOSIGNAL) != 1) break;
      pollfd p{trickler, POLLIN, 0};
      if (::poll(&p, 1, 1000) > 0) break;  // answered (408) or closed
    }
    reply = testing::ReadReply(trickler);
    EXPECT_EQ(testing::StatusOf(reply), 408) << reply;
    EXPECT_LT(MsSince(start), 6000.0);  // cut at read_timeout_s (3 s), not at the end
    ::close(trickler);
    for (int fd : idle) ::close(fd);
  });
}

// Items 4 and 5: zones that would overflow or stall planning are refused; the site still plans.
TEST_F(AttackTest, ZonesThatWouldBreakPlanningAreRefused) {
  UnderAttack("oversized zones", [] {
    httplib::Client http("127.0.0.1", port());
    const auto zone = [](const std::string& name, int vertices, double radius) {
      json points = json::array();
      for (int k = 0; k < vertices; ++k) {
        const double a = 2 * M_PI * k / vertices;
        points.push_back({radius * std::cos(a), radius * std::sin(a)});
      }
      return json{{"name", name}, {"polygon", points}}.dump();
    };
    const std::string zones = "/api/v1/sites/shop/zones";
    EXPECT_EQ(http.Post(zones, Auth(*operator_), zone("far", 4, 1e9), "application/json")->status,
              400);
    EXPECT_EQ(
        http.Post(zones, Auth(*operator_), zone("lace", 100000, 50), "application/json")->status,
        400);
    // The largest zone accepted (1000 vertices, ~4M cells) plans while another site answers.
    const auto hall =
        http.Post(zones, Auth(*operator_), zone("hall", 1000, 190), "application/json");
    ASSERT_EQ(hall->status, 201) << hall->body;
    auto big = std::thread([] {
      httplib::Client other("127.0.0.1", port());
      other.set_read_timeout(60, 0);
      const auto plan = other.Get("/api/v1/sites/shop/where-to-clean", Auth(*operator_));
      ASSERT_TRUE(plan);
      EXPECT_EQ(plan->status, 200) << plan->body;
    });
    const auto depot = http.Get("/api/v1/sites/depot/where-to-clean", Auth(*operator_));
    EXPECT_EQ(depot->status, 200) << depot->body;
    big.join();
    EXPECT_EQ(http.Delete("/api/v1/sites/shop/zones/hall", Auth(*operator_))->status, 204);
  });
}

// A PNG whose IHDR declares width x height 8-bit grey pixels, with a real zlib stream of that
// many zero rows: 1 MB on the wire, gigabytes once decoded.
std::string PngBomb(uint32_t width, uint32_t height) {
  const auto chunk = [](const std::string& type, const std::string& data) {
    std::string out;
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(char(data.size() >> shift));
    out += type + data;
    uLong crc = crc32(0, reinterpret_cast<const Bytef*>(type.data()), 4);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size()));
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(char(crc >> shift));
    return out;
  };
  std::string ihdr;
  for (uint32_t v : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8) ihdr.push_back(char(v >> shift));
  }
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);
  z_stream z{};
  deflateInit(&z, 9);
  const std::string row(width + 1, '\0');
  std::string compressed;
  char out[1 << 16];
  for (uint32_t r = 0; r < height; ++r) {
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(row.data()));
    z.avail_in = static_cast<uInt>(row.size());
    const int flush = r + 1 == height ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = reinterpret_cast<Bytef*>(out);
      z.avail_out = sizeof out;
      deflate(&z, flush);
      compressed.append(out, sizeof out - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", compressed) +
         chunk("IEND", "");
}

// Item 6: two decompression bombs at once are refused from their header, before decoding.
TEST_F(AttackTest, DecompressionBombsAreRefusedFromTheirHeader) {
  const std::string bomb = PngBomb(20000, 20000);
  ASSERT_LT(bomb.size(), 2u << 20);
  UnderAttack("decompression bombs", [&bomb] {
    std::vector<std::thread> uploads;
    for (int k = 0; k < 2; ++k) {
      uploads.emplace_back([&bomb] {
        httplib::Client http("127.0.0.1", port());
        httplib::MultipartFormDataItems items = {{"color", bomb, "c.png", "image/png"},
                                                 {"depth", bomb, "d.png", "image/png"}};
        const auto reply = http.Post("/api/v1/perception/floor", Auth(*robot_), items);
        ASSERT_TRUE(reply);
        EXPECT_EQ(reply->status, 400) << reply->body;
        EXPECT_NE(reply->body.find("20000 x 20000"), std::string::npos) << reply->body;
      });
    }
    for (auto& upload : uploads) upload.join();
  });
}

// Item 8: a frame uploaded slowly but steadily (64 KiB/s for 10 s, past the 3 s read timeout) is
// taken, answered and stored; one trickled slower than 16 KiB/s past its allowance is a 408.
TEST_F(AttackTest, SteadyUploadsFinishAndTrickledOnesAreCut) {
  CreateMission("steady");
  UnderAttack("slow uploads", [] {
    std::string cloud;
    for (int k = 0; k < 40960; ++k) {
      const float p[4] = {5.0f + 0.001f * static_cast<float>(k), -2.0f, -0.7f, 10.0f};
      cloud.append(reinterpret_cast<const char*>(p), sizeof p);
    }
    const int fd = testing::ConnectToLoopback(port(), 30);
    testing::SendAll(fd,
                     "POST /api/v1/missions/steady/frames/lidar?t=2026-12-07T10:00:01Z&x=0&y=0&"
                     "yaw=0 HTTP/1.1\r\nHost: x\r\n" +
                         Bearer(*robot_) +
                         "Content-Type: application/octet-stream\r\nContent-Length: " +
                         std::to_string(cloud.size()) + "\r\n\r\n");
    for (size_t sent = 0; sent < cloud.size(); sent += 16384) {
      testing::SendAll(fd, cloud.substr(sent, 16384));
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    const std::string reply = testing::ReadReply(fd);
    ::close(fd);
    EXPECT_EQ(testing::StatusOf(reply), 200) << reply;
    EXPECT_NE(reply.find("\"points\":40960"), std::string::npos) << reply;
    const int slow = testing::ConnectToLoopback(port(), 30);
    testing::SendAll(slow, "POST /api/v1/missions/steady/poses HTTP/1.1\r\nHost: x\r\n" +
                               Bearer(*robot_) + "Content-Length: 100000\r\n\r\n[");
    const auto start = Clock::now();
    std::string cut;
    while (cut.empty() && MsSince(start) < 20000) {
      ::send(slow, " ", 1, MSG_NOSIGNAL);  // 10 bytes a second
      pollfd p{slow, POLLIN, 0};
      if (::poll(&p, 1, 100) > 0) cut = testing::ReadReply(slow);
    }
    ::close(slow);
    EXPECT_EQ(testing::StatusOf(cut), 408) << cut;
  });
  httplib::Client http("127.0.0.1", port());
  const auto mission = http.Get("/api/v1/missions/steady", Auth(*robot_));
  ASSERT_EQ(mission->status, 200);
  EXPECT_NE(mission->body.find("\"poses\":1"), std::string::npos) << mission->body;
}

// Item 9: endless or countless headers are cut at the head's bound.
TEST_F(AttackTest, HeaderFloodsAreCutAtTheHeadBound) {
  UnderAttack("header floods", [] {
    std::vector<std::thread> floods;
    std::atomic<int> refused{0};
    for (int k = 0; k < 4; ++k) {
      floods.emplace_back([&refused] {
        const int fd = testing::ConnectToLoopback(port());
        testing::SendAll(fd, "GET /healthz HTTP/1.1\r\n");
        std::string lines;
        for (int i = 0; i < 10000; ++i) lines += "X-" + std::to_string(i) + ": v\r\n";
        for (int m = 0; m < 2000; ++m) {  // up to 300 MB of headers
          pollfd p{fd, POLLIN, 0};
          if (::poll(&p, 1, 0) > 0 || testing::SendAll(fd, lines) < lines.size()) break;
        }
        if (testing::StatusOf(testing::ReadReply(fd)) == 431) ++refused;
        ::close(fd);
      });
    }
    for (auto& flood : floods) flood.join();
    EXPECT_EQ(refused.load(), 4);
    std::string many = "GET /healthz HTTP/1.1\r\n";
    for (int i = 0; i < 101; ++i) many += "X-" + std::to_string(i) + ": v\r\n";
    EXPECT_EQ(testing::RawStatus(port(), many + "Connection: close\r\n\r\n"), 431);
  });
}

// Item 10: many missions open at once keep their live trackers; every post is answered.
TEST_F(AttackTest, ManyOpenMissionsAreServedWithoutRebuildingTrackers) {
  for (int m = 0; m < 100; ++m) CreateMission("open-" + std::to_string(m));
  UnderAttack("100 open missions", [] {
    httplib::Client http("127.0.0.1", port());
    std::vector<double> ms;
    for (int round = 0; round < 3; ++round) {
      for (int m = 0; m < 100; ++m) {
        const json detections = {{"detector", "lidar"},
                                 {"detections",
                                  {{{"t", "2026-12-07T10:00:0" + std::to_string(round + 1) + "Z"},
                                    {"x", 1.0 + 0.1 * round},
                                    {"y", 2.0}}}}};
        const auto start = Clock::now();
        const auto posted = http.Post("/api/v1/missions/open-" + std::to_string(m) + "/detections",
                                      Auth(*robot_), detections.dump(), "application/json");
        ms.push_back(MsSince(start));
        ASSERT_TRUE(posted);
        ASSERT_EQ(posted->status, 200) << posted->body;
      }
    }
    std::sort(ms.begin(), ms.end());
    std::cout << "detection posts across 100 open missions: median " << ms[ms.size() / 2]
              << " ms, p99 " << ms[ms.size() * 99 / 100] << " ms\n";
  });
}

// Item 12 and the low items of the probe: pipelining, a POST without a body, %00, smuggling
// shapes, the bearer scheme's case, and the page's security headers.
TEST_F(AttackTest, PipelinedAndOddRequestsGetPromptExactAnswers) {
  UnderAttack("odd requests", [] {
    const int fd = testing::ConnectToLoopback(port());
    testing::SendAll(fd,
                     "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
                     "GET /api/v1/sites HTTP/1.1\r\nHost: x\r\nAuthorization: bearer " +
                         *operator_ +
                         "\r\n\r\n"
                         "GET /nope HTTP/1.1\r\nHost: x\r\n\r\n");
    std::string rest;
    EXPECT_EQ(testing::StatusOf(testing::ReadReply(fd, &rest)), 200);
    const std::string sites = testing::ReadReply(fd, &rest);
    EXPECT_EQ(testing::StatusOf(sites), 200);  // lower-case "bearer" is the same scheme
    EXPECT_NE(sites.find("depot"), std::string::npos);
    EXPECT_EQ(testing::StatusOf(testing::ReadReply(fd, &rest)), 404);
    // A POST without a body is answered at once (an empty body), not after a 5 s wait.
    const auto start = Clock::now();
    testing::SendAll(fd, "POST /api/v1/sites HTTP/1.1\r\nHost: x\r\n" + Bearer(*operator_) +
                             "Content-Type: application/json\r\n\r\n");
    const std::string empty = testing::ReadReply(fd, &rest);
    EXPECT_EQ(testing::StatusOf(empty), 400) << empty;
    EXPECT_LT(MsSince(start), 1000.0);
    ::close(fd);
    EXPECT_EQ(testing::RawStatus(port(), "GET /index.html%00.png HTTP/1.1\r\n\r\n"), 400);
    EXPECT_EQ(testing::RawStatus(port(),
                                 "POST /api/v1/sites HTTP/1.1\r\nContent-Length: 2\r\n"
                                 "Content-Length: 3\r\n\r\n{}"),
              400);
    const std::string page =
        testing::RawReply(port(), "GET / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(testing::StatusOf(page), 200);
    for (const char* header : {"X-Content-Type-Options: nosniff",
                               "Content-Security-Policy: ", "frame-ancestors 'none'"}) {
      EXPECT_NE(page.find(header), std::string::npos) << header;
    }
  });
}

// Items 7 and 11 and the probe's low items on stored data, over HTTP: missions that could never
// end, another robot's mission, another site, a token revoked by the CLI beside the server, a
// conflicting track point and a track id past 2^63.
TEST_F(AttackTest, ScopesRevocationAndStoredDataHold) {
  UnderAttack("scopes and stored data", [] {
    httplib::Client http("127.0.0.1", port());
    const auto post = [&http](const std::string& path, const std::string& token, const json& body) {
      const auto reply = http.Post(path, Auth(token), body.dump(), "application/json");
      return reply ? reply->status : 0;
    };
    EXPECT_EQ(post("/api/v1/sites/shop/missions", *robot_,
                   {{"id", "old"}, {"start", "1900-01-01T00:00:00Z"}}),
              400);
    EXPECT_EQ(post("/api/v1/sites/shop/missions", *robot_,
                   {{"id", "gw"}, {"start", "2026-12-07T10:00:00Z"}}),
              201);
    const json late = {{{"t", "2100-01-01T00:00:00Z"}, {"x", 1}, {"y", 1}, {"yaw", 0}}};
    EXPECT_EQ(post("/api/v1/missions/gw/poses", *robot_, late), 400);
    EXPECT_EQ(post("/api/v1/missions/gw/end", *robot_, json::object()), 200);
    // r1 starts its own mission; it may not write the gateway's, nor start one at the depot.
    EXPECT_EQ(post("/api/v1/sites/shop/missions", *r1_,
                   {{"id", "mine"}, {"start", "2026-12-07T10:00:00Z"}}),
              201);
    const json pose = {{{"t", "2026-12-07T10:00:01Z"}, {"x", 1}, {"y", 1}, {"yaw", 0}}};
    EXPECT_EQ(post("/api/v1/missions/mine/poses", *r1_, pose), 200);
    EXPECT_EQ(post("/api/v1/missions/gw/poses", *r1_, pose), 403);
    EXPECT_EQ(post("/api/v1/sites/depot/missions", *r1_, {{"id", "there"}}), 403);
    // Track points: a retry is fine, the same time elsewhere is a conflict.
    const json track = {{{"track_id", 18446744073709551615ull},
                         {"points", {{{"t", "2026-12-07T10:00:02Z"}, {"x", 1}, {"y", 2}}}}}};
    EXPECT_EQ(post("/api/v1/missions/mine/tracks", *r1_, track), 200);
    EXPECT_EQ(post("/api/v1/missions/mine/tracks", *r1_, track), 200);
    json moved = track;
    moved[0]["points"][0]["x"] = 5;
    EXPECT_EQ(post("/api/v1/missions/mine/tracks", *r1_, moved), 409);
    const auto mission = http.Get("/api/v1/missions/mine", Auth(*r1_));
    EXPECT_NE(mission->body.find("\"track_points\":1"), std::string::npos) << mission->body;
    // Revoked by the CLI, in another process: refused from the next request on.
    const std::string revoke = testing::CleanmapBinary() + " token revoke --db " +
                               dir_->File("map.db") + " --name r1 > /dev/null";
    ASSERT_EQ(std::system(revoke.c_str()), 0);
    EXPECT_EQ(post("/api/v1/missions/mine/poses", *r1_, pose), 401);
  });
}

// Item 13, with the binary itself: each of these ended in "terminate called" (exit 134).
TEST_F(AttackTest, TheCommandsRefuseUnusableInputWithAMessage) {
  std::string said;
  const auto run = [&said](const std::string& args) {
    FILE* out = ::popen((testing::CleanmapBinary() + " " + args + " 2>&1").c_str(), "r");
    said.clear();
    char buffer[512];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, out)) > 0;) said.append(buffer, n);
    const int status = ::pclose(out);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  };
  const std::string folder = dir_->File("folder.pcd");
  std::filesystem::create_directories(folder);
  const std::string zero = dir_->File("zero.pcd");
  std::filesystem::create_symlink("/dev/zero", zero);
  const std::string huge = dir_->File("huge.pcd");
  std::ofstream(huge).close();
  std::filesystem::resize_file(huge, uintmax_t{8} << 30);  // sparse
  for (const std::string& file : {folder, zero, huge}) {
    EXPECT_EQ(run("detect-humans " + file), 2) << file;
    EXPECT_NE(said.find(file + ": "), std::string::npos) << said;
    EXPECT_EQ(said.find("terminate"), std::string::npos) << said;
  }
  const std::string db = dir_->File("map.db");
  EXPECT_EQ(run("serve --db " + db + " --port " + std::to_string(port())), 1);  // in use
  EXPECT_NE(said.find("Address already in use"), std::string::npos) << said;
  const std::string config = dir_->File("bad-bind.json");
  std::ofstream(config) << R"({"http": {"bind": "999.1.1.1", "port": 0}})";
  EXPECT_EQ(run("serve --db " + db + " --config " + config), 1);
  EXPECT_NE(said.find("cannot listen on 999.1.1.1"), std::string::npos) << said;
  std::filesystem::remove(huge);
}

}  // namespace
}  // namespace cleanmap
