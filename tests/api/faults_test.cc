// Injected faults against the real `cleanmap serve`: a database locked by another process, a
// corrupt file at start, a full disk and a read-only file system (real small tmpfs mounts: those
// two need root, as CI has, and are skipped otherwise). Each time the client gets a clear
// problem+json 503, nothing acknowledged is lost, the server keeps answering reads, and it
// recovers by itself when the fault goes away.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/socket.h>
#include <unistd.h>

#include <Eigen/Core>
// Eigen before httplib.h: the resolver header httplib pulls in defines a macro `res`.
// clang-format off
#include <httplib.h>
// clang-format on
#include <atomic>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "api/auth.h"
#include "mapstore/map_store.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using nlohmann::json;

std::string SeedDatabase(const std::string& path) {
  mapstore::MapStoreConfig config;
  config.path = path;
  mapstore::MapStore store(config);
  store.CreateSite({"shop", "Shop", "UTC", 0.2, 60});
  return api::IssueToken(store, "robot", api::Role::kRobot);
}

httplib::Headers Auth(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }

// One mission with `n` poses: (status of the last request, problem detail if any).
std::pair<int, std::string> PostMission(httplib::Client& http, const std::string& token,
                                        const std::string& id, int n) {
  auto created = http.Post("/api/v1/sites/shop/missions", Auth(token), json{{"id", id}}.dump(),
                           "application/json");
  if (!created) return {0, "no answer"};
  if (created->status >= 300) {
    return {created->status, json::parse(created->body, nullptr, false).value("detail", "")};
  }
  json poses = json::array();
  for (int k = 0; k < n; ++k) {
    poses.push_back({{"t", 1796638000.0 + k * 0.1}, {"x", 0.01 * k}, {"y", 1.0}, {"yaw", 0.0}});
  }
  auto sent =
      http.Post("/api/v1/missions/" + id + "/poses", Auth(token), poses.dump(), "application/json");
  if (!sent) return {0, "no answer"};
  std::string detail;
  if (sent->status >= 300) {
    EXPECT_EQ(sent->get_header_value("Content-Type"), "application/problem+json");
    detail = json::parse(sent->body, nullptr, false).value("detail", "");
  }
  return {sent->status, detail};
}

bool Healthy(httplib::Client& http) {
  auto r = http.Get("/healthz");
  return r && r->status == 200;
}

int64_t StoredPoses(const std::string& db, const std::string& mission) {
  mapstore::MapStoreConfig config;
  config.path = db;
  config.read_only = true;
  mapstore::MapStore store(config);
  if (store.IntegrityCheck() != "ok") return -1;
  return store.GetMissionSummary(mission).pose_count;
}

// `cleanmap serve` on `db` when it is expected to refuse to start: its exit status and output.
int RunServe(const std::string& db, std::string* output) {
  const std::string command = testing::CleanmapBinary() + " serve --port 0 --db " + db + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) *output += buffer;
  return ::pclose(pipe);
}

TEST(FaultsTest, ALockedDatabaseIsA503UntilTheLockGoes) {
  testing::TempDir dir("faults_locked");
  const std::string db = dir.File("map.db");
  const std::string token = SeedDatabase(db);
  testing::ServerProcess server(db);
  httplib::Client http("127.0.0.1", server.port());
  http.set_read_timeout(30, 0);
  ASSERT_EQ(PostMission(http, token, "before", 100).first, 200);

  sqlite3* other = nullptr;  // another process's connection, holding the write lock
  ASSERT_EQ(sqlite3_open(db.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  const auto started = std::chrono::steady_clock::now();
  const auto [status, detail] = PostMission(http, token, "during", 100);
  EXPECT_EQ(status, 503);
  EXPECT_NE(detail.find("locked by another process"), std::string::npos) << detail;
  // The server waited for its busy timeout (5 s), not forever.
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(15));
  EXPECT_TRUE(Healthy(http));
  auto read = http.Get("/api/v1/missions/before", Auth(token));
  ASSERT_TRUE(read);
  EXPECT_EQ(read->status, 200);  // readers are not blocked by a writer in WAL mode
  ASSERT_EQ(sqlite3_exec(other, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  EXPECT_EQ(PostMission(http, token, "after", 100).first, 200);
  server.Terminate();
  EXPECT_EQ(StoredPoses(db, "before"), 100);
  EXPECT_EQ(StoredPoses(db, "after"), 100);
}

TEST(FaultsTest, ACorruptDatabaseStopsTheStartWithAClearMessage) {
  testing::TempDir dir("faults_corrupt");
  const std::string db = dir.File("map.db");
  {
    std::ofstream f(db, std::ios::binary);
    for (int k = 0; k < 4096; ++k) f << "not a database ";
  }
  std::string output;
  EXPECT_NE(RunServe(db, &output), 0);
  EXPECT_NE(output.find("not a valid cleanmap database"), std::string::npos) << output;
}

// kill -9 at random moments while a robot streams pose batches over HTTP, 50 times: after each
// restart every acknowledged batch is there, the database is sound, and re-sending the batch that
// was in flight (acknowledged or not) does not count it twice.
TEST(FaultsTest, KillNineDuringHttpIngestLosesNothingAcknowledged) {
  testing::TempDir dir("faults_kill");
  const std::string db = dir.File("map.db");
  const std::string token = SeedDatabase(db);
  {
    testing::ServerProcess server(db);
    httplib::Client http("127.0.0.1", server.port());
    ASSERT_EQ(http.Post("/api/v1/sites/shop/missions", Auth(token), json{{"id", "stream"}}.dump(),
                        "application/json")
                  ->status,
              201);
  }
  constexpr int kBatch = 300;
  auto batch_body = [](int index) {
    json poses = json::array();
    for (int k = 0; k < kBatch; ++k) {
      poses.push_back({{"t", 1796638000.0 + index * 60.0 + k * 0.1},
                       {"x", 0.01 * k},
                       {"y", 1.0},
                       {"yaw", 0.0}});
    }
    return poses.dump();
  };
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> delay_ms(5, 120);
  int acknowledged = 0;  // batches 0..acknowledged-1 were answered 200
  int kills_mid_ingest = 0;
  for (int round = 0; round < 50; ++round) {
    testing::ServerProcess server(db);
    httplib::Client http("127.0.0.1", server.port());
    // The batch that was in flight at the last kill is re-sent first: it must count once.
    const pid_t pid = server.pid();
    std::thread killer([pid, ms = delay_ms(rng)] {
      std::this_thread::sleep_for(std::chrono::milliseconds(ms));
      ::kill(pid, SIGKILL);
    });
    while (true) {
      auto r = http.Post("/api/v1/missions/stream/poses", Auth(token), batch_body(acknowledged),
                         "application/json");
      if (!r) {
        ++kills_mid_ingest;
        break;
      }
      ASSERT_EQ(r->status, 200) << r->body;
      ++acknowledged;
    }
    killer.join();
    server.Kill();
    const int64_t stored = StoredPoses(db, "stream");
    ASSERT_GE(stored, int64_t{acknowledged} * kBatch) << "round " << round;
    ASSERT_LE(stored, int64_t{acknowledged + 1} * kBatch) << "round " << round;
  }
  testing::ServerProcess server(db);
  httplib::Client http("127.0.0.1", server.port());
  // The last in-flight batch, and one already stored, sent again.
  for (int index : {acknowledged, 0}) {
    ASSERT_EQ(http.Post("/api/v1/missions/stream/poses", Auth(token), batch_body(index),
                        "application/json")
                  ->status,
              200);
  }
  server.Terminate();
  EXPECT_EQ(StoredPoses(db, "stream"), int64_t{acknowledged + 1} * kBatch);
  EXPECT_EQ(kills_mid_ingest, 50);
  RecordProperty("acknowledged_batches", acknowledged);
  std::cout << "kill -9 during ingest: 50 trials survived, " << acknowledged
            << " batches acknowledged\n";
}

// 16 slow clients (headers a byte at a time, or a body announced and never sent) do not keep a
// normal client from being served while they hang, and the server cuts every one of them off.
TEST(FaultsTest, SlowClientsAreCutOffAndDoNotBlockOthers) {
  testing::TempDir dir("faults_slow");
  const std::string db = dir.File("map.db");
  SeedDatabase(db);
  const std::string config = dir.File("config.json");
  std::ofstream(config) << R"({"http": {"read_timeout_s": 3}})";
  testing::ServerProcess server(db, {"--config", config});
  std::vector<int> sockets;
  std::atomic<bool> stop{false};
  std::vector<std::thread> tricklers;
  for (int k = 0; k < 16; ++k) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(server.port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    sockets.push_back(fd);
    if (k % 2 == 0) {
      tricklers.emplace_back([fd, &stop] {
        const std::string request =
            "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Pad: " + std::string(100, 'p') + "\r\n\r\n";
        for (char c : request) {
          if (stop || ::send(fd, &c, 1, MSG_NOSIGNAL) != 1) return;
          std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
      });
    } else {
      const std::string head =
          "POST /api/v1/sites/shop/missions HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n{";
      ASSERT_EQ(::send(fd, head.data(), head.size(), MSG_NOSIGNAL),
                static_cast<ssize_t>(head.size()));
    }
  }
  httplib::Client http("127.0.0.1", server.port());
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(Healthy(http)) << "request " << k;
  // Every slow connection is closed by the server (reads as end of stream, or an error reply
  // then end of stream) well before a trickler could finish its request (22 s).
  int closed = 0;
  for (int fd : sockets) {
    timeval timeout{15, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    char buf[512];
    ssize_t n = 0;
    while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) {
    }
    if (n == 0 || errno == ECONNRESET) ++closed;
  }
  stop = true;
  for (auto& t : tricklers) t.join();
  for (int fd : sockets) ::close(fd);
  EXPECT_EQ(closed, 16);
  EXPECT_TRUE(Healthy(http));
}

// A small tmpfs the test owns; unmounted when done. Needs root (CAP_SYS_ADMIN).
class SmallFileSystem {
 public:
  SmallFileSystem(const std::string& path, const std::string& size) : path_(path) {
    std::filesystem::create_directories(path);
    mounted_ = ::mount("tmpfs", path.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~SmallFileSystem() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  bool Remount(bool read_only) {
    return ::mount("tmpfs", path_.c_str(), "tmpfs", MS_REMOUNT | (read_only ? MS_RDONLY : 0),
                   nullptr) == 0;
  }

 private:
  std::string path_;
  bool mounted_ = false;
};

TEST(FaultsTest, AFullDiskIsA503AndWritesResumeWhenSpaceIsBack) {
  testing::TempDir dir("faults_full");
  SmallFileSystem fs(dir.File("small"), "3m");
  if (!fs.mounted()) GTEST_SKIP() << "mounting a tmpfs needs root";
  const std::string db = dir.File("small") + "/map.db";
  const std::string token = SeedDatabase(db);
  testing::ServerProcess server(db);
  httplib::Client http("127.0.0.1", server.port());
  // Fill what is left with a file we can delete later.
  const std::string filler = dir.File("small") + "/filler";
  {
    std::ofstream f(filler, std::ios::binary);
    const std::string block(64 * 1024, 'f');
    while (f.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    }
  }
  std::vector<std::string> acknowledged;
  std::string detail;
  for (int k = 0; k < 200; ++k) {
    const auto [status, why] = PostMission(http, token, "m" + std::to_string(k), 2000);
    if (status == 201 || status == 200) {
      acknowledged.push_back("m" + std::to_string(k));
      continue;
    }
    EXPECT_EQ(status, 503) << why;
    detail = why;
    break;
  }
  EXPECT_NE(detail.find("full"), std::string::npos) << detail;
  EXPECT_TRUE(Healthy(http));
  std::filesystem::remove(filler);
  const auto [status, why] = PostMission(http, token, "after", 2000);
  EXPECT_EQ(status, 200) << why;
  server.Terminate();
  for (const auto& id : acknowledged) EXPECT_EQ(StoredPoses(db, id), 2000) << id;
  EXPECT_EQ(StoredPoses(db, "after"), 2000);
}

// A database on a file system mounted read-only: the server says so at start (a store that
// cannot take writes would lose whatever robots send), and starts once it is writable again.
TEST(FaultsTest, AReadOnlyDatabaseStopsTheStartWithAClearMessage) {
  testing::TempDir dir("faults_ro");
  SmallFileSystem fs(dir.File("disk"), "16m");
  if (!fs.mounted()) GTEST_SKIP() << "mounting a tmpfs needs root";
  const std::string db = dir.File("disk") + "/map.db";
  const std::string token = SeedDatabase(db);
  {
    testing::ServerProcess server(db);
    httplib::Client http("127.0.0.1", server.port());
    ASSERT_EQ(PostMission(http, token, "before", 500).first, 200);
    server.Terminate();
  }
  ASSERT_TRUE(fs.Remount(true));
  std::string output;
  EXPECT_NE(RunServe(db, &output), 0);
  EXPECT_NE(output.find("read-only"), std::string::npos) << output;
  ASSERT_TRUE(fs.Remount(false));
  testing::ServerProcess server(db);
  httplib::Client http("127.0.0.1", server.port());
  EXPECT_EQ(PostMission(http, token, "after", 500).first, 200);
  server.Terminate();
  EXPECT_EQ(StoredPoses(db, "before"), 500);
  EXPECT_EQ(StoredPoses(db, "after"), 500);
}

}  // namespace
}  // namespace cleanmap
