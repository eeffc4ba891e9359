// Slow clients and mixed load against the real `cleanmap serve` (issue 10):
//   1. 16 slow connections (8 sending their headers a byte at a time, 8 announcing a 1 MB body
//      and never sending it) hang while a normal client asks /healthz 500 times: its p50/p99;
//      then how many of the slow connections the server's timeouts cut off.
//   2. Mixed load for --seconds: 4 robots posting pose and track batches to their own missions,
//      4 tablets reading presence heatmaps of changing hours and asking when-to-clean: requests
//      per second, p99 per kind, errors, and the server's RSS at start and end.
// Usage: build/bench/load_bench [--seconds 20]   (CLEANMAP_BINARY_DIR defaults to build)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <Eigen/Core>
// Eigen before httplib.h: the resolver header httplib pulls in defines a macro `res`.
// clang-format off
#include <httplib.h>
// clang-format on
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "api/auth.h"
#include "bench/load_stats.h"
#include "mapstore/map_store.h"
#include "tests/testing/raw_http.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using bench::Kind;
using bench::Ms;
using bench::Percentile;
using bench::RssKib;
using nlohmann::json;
using Clock = bench::SteadyClock;

constexpr double kMonday = 1796598000;  // 2026-12-07 00:00 Europe/Rome

// Two weeks of a shop: 4 missions a day of 20 minutes with 20 people walking, two zones.
void Seed(const std::string& db, std::string* robot, std::string* viewer) {
  mapstore::MapStoreConfig config;
  config.path = db;
  config.synchronous_full = false;
  mapstore::MapStore store(config);
  store.CreateSite({"shop", "Shop", "Europe/Rome", 0.2, 60});
  store.PutZone("shop", {"front", {{-20, -10}, {0, -10}, {0, 10}, {-20, 10}}});
  store.PutZone("shop", {"back", {{0, -10}, {20, -10}, {20, 10}, {0, 10}}});
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int n = 0;
  for (int d = 0; d < 14; ++d) {
    for (double h : {8.0, 11.0, 14.0, 18.0}) {
      const double t0 = kMonday + d * 86400 + h * 3600, t1 = t0 + 1200;
      maps::MissionData m;
      m.mission = {"seed" + std::to_string(n++), "shop", "r", t0, t1, true};
      for (double t = t0; t <= t1; t += 5) m.poses.push_back({t, 0, 0, 0});
      for (int p = 0; p < 20; ++p) {
        maps::Track track{"p" + std::to_string(p), {}};
        double x = u(rng) * 40 - 20, y = u(rng) * 20 - 10, heading = u(rng) * 2 * M_PI;
        for (double t = t0 + u(rng) * 600; t <= t1; t += 2) {
          track.points.push_back({t, x, y});
          x = std::clamp(x + std::cos(heading), -20.0, 20.0);
          y = std::clamp(y + std::sin(heading), -10.0, 10.0);
          heading += 0.3 * (u(rng) - 0.5);
        }
        if (track.points.size() >= 2) m.tracks.push_back(std::move(track));
      }
      store.ImportMission(m);
    }
  }
  *robot = api::IssueToken(store, "robot", api::Role::kRobot);
  *viewer = api::IssueToken(store, "viewer", api::Role::kViewer);
}

void SlowClients(int port) {
  std::atomic<bool> stop{false};
  std::vector<int> sockets;
  std::vector<std::thread> tricklers;
  for (int k = 0; k < 16; ++k) {
    const int fd = testing::ConnectToLoopback(port);
    if (fd < 0) continue;
    sockets.push_back(fd);
    if (k % 2 == 0) {
      // Headers a byte every 250 ms: never a whole request within the read timeout.
      tricklers.emplace_back([fd, &stop] {
        const std::string request =
            "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Pad: " + std::string(200, 'p') + "\r\n\r\n";
        for (char c : request) {
          if (stop || ::send(fd, &c, 1, MSG_NOSIGNAL) != 1) return;
          std::this_thread::sleep_for(std::chrono::milliseconds(250));
        }
      });
    } else {
      const std::string head =
          "POST /api/v1/sites/shop/missions HTTP/1.1\r\nHost: x\r\nContent-Type: "
          "application/json\r\nContent-Length: 1000000\r\n\r\n{\"id\":";
      ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);  // and the body never comes
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  httplib::Client http("127.0.0.1", port);
  std::vector<double> latencies;
  int failures = 0;
  for (int k = 0; k < 500; ++k) {
    const auto t0 = Clock::now();
    auto r = http.Get("/healthz");
    latencies.push_back(Ms(Clock::now() - t0));
    if (!r || r->status != 200) ++failures;
  }
  std::printf(
      "slow clients: %zu hanging; /healthz x500 while they hang: p50 %.2f ms, p99 %.2f ms, "
      "max %.2f ms, %d failed\n",
      sockets.size(), Percentile(latencies, 0.5), Percentile(latencies, 0.99),
      *std::max_element(latencies.begin(), latencies.end()), failures);
  // Cut off by the timeouts: a closed connection reads as 0 (or an error) on our side.
  const auto started = Clock::now();
  size_t closed = 0;
  std::vector<bool> done(sockets.size(), false);
  while (closed < sockets.size() && Clock::now() - started < std::chrono::seconds(30)) {
    for (size_t k = 0; k < sockets.size(); ++k) {
      if (done[k]) continue;
      char buf[256];
      const ssize_t n = ::recv(sockets[k], buf, sizeof buf, MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) || n > 0) {
        done[k] = true;  // closed, or answered (408) and then closed
        ++closed;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::printf("slow clients: %zu of %zu cut off by the server after %.1f s\n", closed,
              sockets.size(), Ms(Clock::now() - started) / 1000.0);
  stop = true;
  for (auto& t : tricklers) t.join();
  for (int fd : sockets) ::close(fd);
}

void MixedLoad(int port, pid_t pid, const std::string& robot, const std::string& viewer,
               double seconds) {
  const long rss_start = RssKib(pid);
  Kind poses, tracks, heatmaps, when;
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  const httplib::Headers robot_auth = {{"Authorization", "Bearer " + robot}};
  const httplib::Headers viewer_auth = {{"Authorization", "Bearer " + viewer}};
  for (int r = 0; r < 4; ++r) {
    threads.emplace_back([&, r] {
      httplib::Client http("127.0.0.1", port);
      const std::string mission = "load" + std::to_string(r);
      http.Post("/api/v1/sites/shop/missions", robot_auth, json{{"id", mission}}.dump(),
                "application/json");
      double t = kMonday + 15 * 86400 + 9 * 3600 + r * 7200;
      for (int batch = 0; !stop; ++batch) {
        json p = json::array();
        for (int k = 0; k < 100; ++k, t += 0.1)
          p.push_back({{"t", t}, {"x", k * 0.01}, {"y", 0}, {"yaw", 0}});
        auto t0 = Clock::now();
        auto a = http.Post("/api/v1/missions/" + mission + "/poses", robot_auth, p.dump(),
                           "application/json");
        poses.Record(Ms(Clock::now() - t0), a && a->status == 200);
        const json track = json::array(
            {{{"track_id", "b" + std::to_string(batch)},
              {"points", {{{"t", t - 5}, {"x", 1}, {"y", 1}}, {{"t", t}, {"x", 3}, {"y", 2}}}}}});
        t0 = Clock::now();
        auto b = http.Post("/api/v1/missions/" + mission + "/tracks", robot_auth, track.dump(),
                           "application/json");
        tracks.Record(Ms(Clock::now() - t0), b && b->status < 300);
      }
    });
  }
  for (int v = 0; v < 4; ++v) {
    threads.emplace_back([&, v] {
      httplib::Client http("127.0.0.1", port);
      const char* days[] = {"mon", "tue", "wed", "thu", "fri"};
      for (int k = 0; !stop; ++k) {
        const std::string slot = std::string(days[(k + v) % 5]) + "-" + (k % 2 ? "11" : "14");
        auto t0 = Clock::now();
        auto a = http.Get("/api/v1/sites/shop/heatmaps/presence.png?slot=" + slot, viewer_auth);
        heatmaps.Record(Ms(Clock::now() - t0), a && a->status == 200);
        t0 = Clock::now();
        auto b = http.Get(
            "/api/v1/sites/shop/"
            "when-to-clean?zone=front&duration=PT30M&from=2026-12-21T07:00:00Z&to=2026-12-28T07:00:"
            "00Z",
            viewer_auth);
        when.Record(Ms(Clock::now() - t0), b && b->status == 200);
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop = true;
  for (auto& t : threads) t.join();
  const long rss_end = RssKib(pid);
  size_t total = 0;
  int errors = 0;
  const std::pair<const char*, Kind*> kinds[] = {{"poses x100", &poses},
                                                 {"tracks", &tracks},
                                                 {"heatmap png", &heatmaps},
                                                 {"when-to-clean", &when}};
  for (const auto& [name, kind] : kinds) {
    total += kind->Print("mixed load", name, seconds);
    errors += kind->errors;
  }
  std::printf(
      "mixed load: %zu requests in %.0f s = %.0f/s, %d errors; server RSS %ld MiB at start, "
      "%ld MiB at end\n",
      total, seconds, static_cast<double>(total) / seconds, errors, rss_start / 1024,
      rss_end / 1024);
}

}  // namespace
}  // namespace cleanmap

int main(int argc, char** argv) {
  double seconds = 20;
  for (int k = 1; k + 1 < argc; ++k) {
    if (std::string(argv[k]) == "--seconds") seconds = std::stod(argv[k + 1]);
  }
  cleanmap::testing::TempDir dir("load_bench");
  std::string robot, viewer;
  cleanmap::Seed(dir.File("map.db"), &robot, &viewer);
  // Slow requests are cut 10 s after their first byte (the default), so the bench sees them go.
  const std::string config = dir.File("config.json");
  std::ofstream(config) << R"({"http": {"read_timeout_s": 10, "max_connections": 1024}})";
  cleanmap::testing::ServerProcess server(dir.File("map.db"), {"--config", config});
  cleanmap::SlowClients(server.port());
  cleanmap::MixedLoad(server.port(), server.pid(), robot, viewer, seconds);
  return 0;
}
