// kill -9 during `cleanmap replay` of recorded missions, 50 times at random moments (reading
// logs, detecting, tracking, or inside the import's transaction): after each kill the database is
// sound and every mission in it is whole, equal to the same mission replayed without a kill;
// replaying everything again afterwards gives exactly the uninterrupted result.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mapstore/map_store.h"
#include "server/cli.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using maps::LayerName;
using mapstore::LayerSelector;

// Person-seconds and stored poses of each stored mission, and the integrity check. (Observed
// seconds are not compared: they depend on the static map as it stood when the mission was
// imported, which earlier runs may have extended.)
struct Snapshot {
  std::string integrity;
  std::map<std::string, std::pair<double, double>> missions;
};

Snapshot Read(const std::string& db) {
  mapstore::MapStoreConfig config;
  config.path = db;
  mapstore::MapStore store(config);
  Snapshot s;
  s.integrity = store.IntegrityCheck();
  if (!store.FindSite("supermarket")) return s;  // killed before the replay created the site
  for (const auto& m : store.ListMissions("supermarket")) {
    s.missions[m.id] = {
        store.QueryLayer("supermarket", LayerName::kPersonSeconds, LayerSelector::Mission(m.id))
            .SumKnown(),
        static_cast<double>(store.GetMissionSummary(m.id).pose_count)};
  }
  return s;
}

// Starts `cleanmap replay --db DB --config CONFIG LOGS...` as a child; returns its pid.
pid_t StartReplay(const std::string& db, const std::string& config,
                  const std::vector<std::string>& logs) {
  std::vector<std::string> args = {
      testing::CleanmapBinary(), "replay", "--db", db, "--config", config};
  args.insert(args.end(), logs.begin(), logs.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

TEST(ReplayKillTest, KillNineDuringReplayLeavesWholeMissionsAndReplaysOnce) {
  testing::TempDir dir("replay_kill");
  std::ostringstream out, err;
  ASSERT_EQ(server::RunCli({"sim",
                            "--site",
                            "supermarket",
                            "--days",
                            "1",
                            "--mission-hours",
                            "10,16",
                            "--mission-minutes",
                            "1",
                            "--lidar-hz",
                            "2",
                            "--azimuth-step",
                            "0.8",
                            "--floor-hz",
                            "0.5",
                            "--floor-width",
                            "160",
                            "--seed",
                            "7",
                            "--out",
                            dir.File("logs")},
                           out, err),
            0)
      << err.str();
  std::vector<std::string> logs;
  for (const auto& entry : std::filesystem::directory_iterator(dir.File("logs"))) {
    logs.push_back(entry.path().string());
  }
  std::sort(logs.begin(), logs.end());
  ASSERT_EQ(logs.size(), 2u);

  // Each trial replays whole missions again, on a static map that earlier trials grew; looking
  // for people off the mapped shelves, a mission's later replay would find others than its
  // first (SimReplayTest checks that the store then keeps the later), so here perception does
  // not depend on the map, and every replay of a mission must store the same.
  const std::string config = dir.File("same_map.json");
  std::ofstream(config) << R"({"static_map": {"subtract_structure": false}})";
  // The reference: replayed without interruption, timed to spread the kills over it.
  const std::string reference_db = dir.File("reference.db");
  const auto started = std::chrono::steady_clock::now();
  int status = 0;
  const pid_t reference_pid = StartReplay(reference_db, config, logs);
  ASSERT_EQ(::waitpid(reference_pid, &status, 0), reference_pid);
  const double full_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const Snapshot reference = Read(reference_db);
  ASSERT_EQ(reference.missions.size(), 2u);

  // 50 kills that land while the replay runs. The machine's load changes how long a replay
  // takes, so a replay that finished before its kill does not count, and the window shrinks to
  // the shortest replay seen.
  const std::string db = dir.File("killed.db");
  std::mt19937 rng(11);
  double window_ms = full_ms;
  int killed_mid_run = 0;
  int trials = 0;
  while (killed_mid_run < 50 && trials < 150) {
    ++trials;
    const auto trial_started = std::chrono::steady_clock::now();
    const pid_t pid = StartReplay(db, config, logs);
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(
        std::uniform_real_distribution<double>(0.0, window_ms)(rng)));
    ::kill(pid, SIGKILL);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    if (WIFSIGNALED(status)) {
      ++killed_mid_run;
    } else {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "trial " << trials;
      const double took = std::chrono::duration<double, std::milli>(
                              std::chrono::steady_clock::now() - trial_started)
                              .count();
      window_ms = std::min(window_ms, 0.9 * took);
    }
    const Snapshot after = Read(db);
    ASSERT_EQ(after.integrity, "ok") << "trial " << trials;
    for (const auto& [id, figures] : after.missions) {
      ASSERT_TRUE(reference.missions.count(id)) << id;
      // Whole: exactly what the uninterrupted replay stored for it, never a part or twice.
      EXPECT_NEAR(figures.first, reference.missions.at(id).first, 1e-6)
          << id << " trial " << trials;
      EXPECT_NEAR(figures.second, reference.missions.at(id).second, 1e-6) << id;
    }
  }
  EXPECT_EQ(killed_mid_run, 50) << "in " << trials << " trials";
  const pid_t again = StartReplay(db, config, logs);
  ASSERT_EQ(::waitpid(again, &status, 0), again);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const Snapshot final_state = Read(db);
  ASSERT_EQ(final_state.missions.size(), reference.missions.size());
  for (const auto& [id, figures] : reference.missions) {
    ASSERT_TRUE(final_state.missions.count(id)) << id;
    EXPECT_NEAR(final_state.missions.at(id).first, figures.first, 1e-6) << id;
    EXPECT_NEAR(final_state.missions.at(id).second, figures.second, 1e-6) << id;
  }
  RecordProperty("killed_mid_run", killed_mid_run);
  RecordProperty("trials", trials);
}

}  // namespace
}  // namespace cleanmap
