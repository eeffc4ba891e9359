// A simulated fleet (issue 21): 100 sites with 3 robots each (300) posting poses, tracks and
// mission ends, and 50 tablets reading heatmaps and planning answers, against two `cleanmap
// serve` processes on one PostgreSQL database, every request sent to one or the other in turn
// as a load balancer would. Everything on loopback, bounded by --seconds. Prints requests/s and
// p50/p99 per kind, the errors, and then checks the database: every acknowledged pose and track
// is stored, every acknowledged mission end has ended its mission.
// Clients send their next request as soon as the last is answered (no think time): the figures
// are what two servers on two cores sustain, not a day's traffic.
// Usage: build/bench/fleet_bench [--seconds 60] [--server postgresql://user@host]
//   --server: a PostgreSQL server (no database name) to create a fresh database on; without it
//   a throwaway cluster (scripts/pg-cluster.sh) is started and removed after.
#include <Eigen/Core>
// Eigen before httplib.h: the resolver header httplib pulls in defines a macro `res`.
// clang-format off
#include <httplib.h>
// clang-format on
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "api/auth.h"
#include "bench/load_stats.h"
#include "mapstore/map_store.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/test_database.h"

namespace cleanmap {
namespace {

using bench::Kind;
using bench::Ms;
using Clock = bench::SteadyClock;
using nlohmann::json;

constexpr int kSites = 100, kRobotsPerSite = 3, kTablets = 50;
constexpr int kRobots = kSites * kRobotsPerSite;
constexpr int kBatchesPerMission = 12;  // of 50 poses 0.2 s apart: 2-minute missions
constexpr double kMonday = 1796598000;  // 2026-12-07 00:00 Europe/Rome

std::string SiteId(int s) { return "site-" + std::to_string(s); }
std::string RobotName(int r) { return "robot-" + std::to_string(r); }

// One mission of history per site (a 20-minute round with 10 people), two zones, a token per
// robot (scoped to it and its site) and one for the tablets.
struct Fleet {
  std::vector<std::string> robot_tokens;
  std::string tablet_token;
};

maps::MissionData HistoryMission(int site, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double t0 = kMonday + 10 * 3600, t1 = t0 + 1200;
  maps::MissionData m;
  m.mission = {"history-" + std::to_string(site), SiteId(site), "robot-x", t0, t1, true};
  for (double t = t0; t <= t1; t += 5) m.poses.push_back({t, 0, 0, 0});
  for (int p = 0; p < 10; ++p) {
    maps::Track track{"p" + std::to_string(p), {}};
    double x = u(rng) * 30 - 15, y = u(rng) * 16 - 8;
    for (double t = t0 + u(rng) * 600; t <= t1; t += 2) {
      track.points.push_back({t, x, y});
      x = std::clamp(x + u(rng) - 0.5, -15.0, 15.0);
      y = std::clamp(y + u(rng) - 0.5, -8.0, 8.0);
    }
    if (track.points.size() >= 2) m.tracks.push_back(std::move(track));
  }
  return m;
}

Fleet Seed(const std::string& db) {
  mapstore::MapStoreConfig config;
  config.path = db;
  config.synchronous_full = false;
  mapstore::MapStore store(config);
  std::mt19937 rng(21);
  Fleet fleet;
  for (int s = 0; s < kSites; ++s) {
    store.CreateSite({SiteId(s), "Site " + std::to_string(s), "Europe/Rome", 0.2, 60});
    store.PutZone(SiteId(s), {"front", {{-15, -8}, {0, -8}, {0, 8}, {-15, 8}}});
    store.PutZone(SiteId(s), {"back", {{0, -8}, {15, -8}, {15, 8}, {0, 8}}});
    store.ImportMission(HistoryMission(s, rng));
    for (int k = 0; k < kRobotsPerSite; ++k) {
      const int r = s * kRobotsPerSite + k;
      fleet.robot_tokens.push_back(
          api::IssueToken(store, RobotName(r), api::Role::kRobot, RobotName(r), {SiteId(s)}));
    }
  }
  fleet.tablet_token = api::IssueToken(store, "tablets", api::Role::kViewer);
  return fleet;
}

// What the servers acknowledged to one robot, per mission.
struct Acknowledged {
  size_t poses = 0;
  size_t tracks = 0;
  bool ended = false;
};

// Two servers behind a round-robin balancer, one keep-alive connection to each per client.
class Balancer {
 public:
  explicit Balancer(const std::vector<int>& ports) {
    for (int port : ports) {
      clients_.push_back(std::make_unique<httplib::Client>("127.0.0.1", port));
      clients_.back()->set_keep_alive(true);
    }
  }
  httplib::Client& Next() { return *clients_[next_++ % clients_.size()]; }

 private:
  std::vector<std::unique_ptr<httplib::Client>> clients_;
  size_t next_ = 0;
};

struct Load {
  Kind create, poses, tracks, end, heatmap, when, where, schedule;
  std::atomic<bool> stop{false};
};

// Times one request; ok for a 2xx answer.
template <typename F>
bool Timed(Kind& kind, F&& send) {
  const auto t0 = Clock::now();
  const httplib::Result r = send();
  const bool ok = r && r->status >= 200 && r->status < 300;
  kind.Record(Ms(Clock::now() - t0), ok);
  return ok;
}

// One robot's next mission, sent batch by batch; returns false once the load stops.
bool RunMission(int robot, int number, const std::string& token, Balancer& servers, Load& load,
                std::map<std::string, Acknowledged>& ledger) {
  const httplib::Headers auth = {{"Authorization", "Bearer " + token}};
  const std::string id = RobotName(robot) + "-m" + std::to_string(number);
  const std::string site = SiteId(robot / kRobotsPerSite);
  if (!Timed(load.create, [&] {
        return servers.Next().Post("/api/v1/sites/" + site + "/missions", auth,
                                   json{{"id", id}}.dump(), "application/json");
      })) {
    return !load.stop;
  }
  Acknowledged& acked = ledger[id];
  // Each robot cleans once an hour of the simulated week, its site's three robots together.
  double t = kMonday + 86400 + number * 3600.0 + (robot % kRobotsPerSite) * 20.0;
  for (int batch = 0; batch < kBatchesPerMission && !load.stop; ++batch) {
    json poses = json::array();
    for (int k = 0; k < 50; ++k, t += 0.2) {
      poses.push_back({{"t", t}, {"x", -10 + 0.02 * (batch * 50 + k)}, {"y", 0}, {"yaw", 0}});
    }
    if (Timed(load.poses, [&] {
          return servers.Next().Post("/api/v1/missions/" + id + "/poses", auth, poses.dump(),
                                     "application/json");
        })) {
      acked.poses += 50;
    }
    const json track = json::array(
        {{{"track_id", "p" + std::to_string(batch)},
          {"points", {{{"t", t - 8}, {"x", -5}, {"y", 2}}, {{"t", t - 1}, {"x", -1}, {"y", 3}}}}}});
    if (Timed(load.tracks, [&] {
          return servers.Next().Post("/api/v1/missions/" + id + "/tracks", auth, track.dump(),
                                     "application/json");
        })) {
      ++acked.tracks;
    }
  }
  acked.ended = Timed(load.end, [&] {
    return servers.Next().Post("/api/v1/missions/" + id + "/end", auth, "", "application/json");
  });
  return !load.stop;
}

// Robots r = first, first + stride, ...: one mission each in turn.
void RunRobots(int first, int stride, const Fleet& fleet, const std::vector<int>& ports, Load& load,
               std::map<std::string, Acknowledged>& ledger) {
  Balancer servers(ports);
  for (int number = 0; !load.stop; ++number) {
    for (int r = first; r < kRobots && !load.stop; r += stride) {
      RunMission(r, number, fleet.robot_tokens[static_cast<size_t>(r)], servers, load, ledger);
    }
  }
}

// One tablet: asks one thing about a random site after another.
void RunTablet(int tablet, const Fleet& fleet, const std::vector<int>& ports, Load& load) {
  Balancer servers(ports);
  const httplib::Headers auth = {{"Authorization", "Bearer " + fleet.tablet_token}};
  std::mt19937 rng(static_cast<unsigned>(tablet));
  std::uniform_int_distribution<int> site(0, kSites - 1), hour(6, 21), day(0, 6);
  const char* days[] = {"mon", "tue", "wed", "thu", "fri", "sat", "sun"};
  for (int k = tablet; !load.stop; ++k) {
    const std::string base = "/api/v1/sites/" + SiteId(site(rng));
    switch (k % 4) {
      case 0: {
        char slot[16];
        std::snprintf(slot, sizeof slot, "%s-%02d", days[day(rng)], hour(rng));
        Timed(load.heatmap, [&] {
          return servers.Next().Get(base + "/heatmaps/presence.png?slot=" + slot, auth);
        });
        break;
      }
      case 1:
        Timed(load.when, [&] {
          return servers.Next().Get(base +
                                        "/when-to-clean?zone=front&duration=PT30M&from=2026-12-14T"
                                        "07:00:00Z&to=2026-12-21T07:00:00Z",
                                    auth);
        });
        break;
      case 2:
        Timed(load.where, [&] {
          return servers.Next().Get(base + "/where-to-clean?at=2026-12-15T10:00:00Z", auth);
        });
        break;
      default:
        Timed(load.schedule,
              [&] { return servers.Next().Get(base + "/schedule?date=2026-12-15", auth); });
    }
  }
}

// Every acknowledged write, read back from the database.
// Returns the number of missions with an acknowledged write not stored.
size_t CheckStored(const std::string& db,
                   const std::vector<std::map<std::string, Acknowledged>>& ledgers) {
  mapstore::MapStoreConfig config;
  config.path = db;
  config.read_only = true;
  mapstore::MapStore store(config);
  size_t missions = 0, ended = 0, poses = 0, tracks = 0, missing = 0;
  for (const auto& ledger : ledgers) {
    for (const auto& [id, acked] : ledger) {
      ++missions;
      const std::optional<maps::Mission> m = store.FindMission(id);
      const size_t stored_poses = m ? store.ReadMissionPoses(id).size() : 0;
      const size_t stored_tracks = m ? store.ReadMissionTracks(id).size() : 0;
      poses += acked.poses;
      tracks += acked.tracks;
      ended += acked.ended;
      if (!m || stored_poses < acked.poses || stored_tracks < acked.tracks ||
          (acked.ended && !m->ended)) {
        ++missing;
        std::printf("fleet: mission %s: acknowledged %zu poses, %zu tracks%s; stored %zu, %zu%s\n",
                    id.c_str(), acked.poses, acked.tracks, acked.ended ? ", ended" : "",
                    stored_poses, stored_tracks, m && m->ended ? ", ended" : "");
      }
    }
  }
  std::printf(
      "fleet: acknowledged %zu missions (%zu ended), %zu poses, %zu tracks; missions with an "
      "acknowledged write not stored: %zu\n",
      missions, ended, poses, tracks, missing);
  return missing;
}

// Returns whether every request succeeded and every acknowledged write is stored.
bool RunFleet(const std::string& db, const std::string& server_config, double seconds) {
  const auto seeding = Clock::now();
  const Fleet fleet = Seed(db);
  std::printf("fleet: seeded %d sites, %d robot tokens in %.1f s\n", kSites, kRobots,
              Ms(Clock::now() - seeding) / 1000);
  testing::ServerProcess a(db, {"--config", server_config}), b(db, {"--config", server_config});
  const std::vector<int> ports = {a.port(), b.port()};
  Load load;
  constexpr int kRobotThreads = 60;  // 5 robots each, one after the other
  std::vector<std::map<std::string, Acknowledged>> ledgers(kRobotThreads);
  std::vector<std::thread> threads;
  for (int k = 0; k < kRobotThreads; ++k) {
    threads.emplace_back(RunRobots, k, kRobotThreads, std::cref(fleet), std::cref(ports),
                         std::ref(load), std::ref(ledgers[static_cast<size_t>(k)]));
  }
  for (int k = 0; k < kTablets; ++k) {
    threads.emplace_back(RunTablet, k, std::cref(fleet), std::cref(ports), std::ref(load));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  load.stop = true;
  for (auto& t : threads) t.join();
  size_t total = 0;
  int errors = 0;
  const std::pair<const char*, Kind*> kinds[] = {
      {"mission start", &load.create}, {"poses x50", &load.poses},
      {"tracks", &load.tracks},        {"mission end", &load.end},
      {"heatmap png", &load.heatmap},  {"when-to-clean", &load.when},
      {"where-to-clean", &load.where}, {"schedule", &load.schedule}};
  for (const auto& [name, kind] : kinds) {
    total += kind->Print("fleet", name, seconds);
    errors += kind->errors;
  }
  std::printf(
      "fleet: %zu requests in %.0f s = %.0f/s over 2 servers, %d errors; RSS %ld + %ld MiB\n",
      total, seconds, static_cast<double>(total) / seconds, errors, bench::RssKib(a.pid()) / 1024,
      bench::RssKib(b.pid()) / 1024);
  return CheckStored(db, ledgers) == 0 && errors == 0;
}

}  // namespace
}  // namespace cleanmap

int main(int argc, char** argv) {
  double seconds = 60;
  std::string server;
  for (int k = 1; k + 1 < argc; ++k) {
    if (std::string(argv[k]) == "--seconds") seconds = std::stod(argv[k + 1]);
    if (std::string(argv[k]) == "--server") server = argv[k + 1];
  }
  const std::string cluster = "/tmp/cleanmap-pg-fleet-bench";
  const bool own_cluster = server.empty();
  if (own_cluster) {
    std::FILE* started = ::popen(("scripts/pg-cluster.sh start " + cluster).c_str(), "r");
    char url[512] = {};
    if (!started || !std::fgets(url, sizeof url, started) || ::pclose(started) != 0) {
      std::fprintf(stderr,
                   "fleet_bench: cannot start a PostgreSQL cluster (run from the project root)\n");
      return 1;
    }
    server = std::string(url).substr(0, std::string(url).find('\n'));
  }
  ::setenv("CLEANMAP_TEST_POSTGRES", server.c_str(), 1);
  bool ok = false;
  {
    cleanmap::testing::TempDir dir("fleet_bench");
    cleanmap::testing::TestDatabase db(dir);
    const std::string config = dir.File("config.json");
    std::ofstream(config) << R"({"http": {"access_log": false}})";  // 1,000 lines a second
    ok = cleanmap::RunFleet(db.path(), config, seconds);
  }
  if (own_cluster && std::system(("scripts/pg-cluster.sh stop " + cluster).c_str()) != 0) {
    std::fprintf(stderr, "fleet_bench: could not remove %s\n", cluster.c_str());
  }
  return ok ? 0 : 1;
}
