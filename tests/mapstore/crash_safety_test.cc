// kill -9 during ingest: a real child process imports missions and reports each one only after
// ImportMission returned (the acknowledgement); the parent kills it with SIGKILL at a random
// moment, reopens the database and checks that every acknowledged mission is there, whole, that
// the aggregates equal the sum of the stored missions (nothing half-applied, nothing twice), and
// that PRAGMA integrity_check passes. Repeated with different kill times.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "server/cli.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/test_database.h"

namespace cleanmap {
namespace {

using maps::LayerName;
using mapstore::LayerSelector;

constexpr int kPeople = 40;
constexpr int kSamples = 250;  // 100 s of walking per person at 0.4 s

// A deterministic mission whose person-seconds total is known: kPeople * (kSamples-1) * 0.4 s.
maps::MissionData MakeMission(int index) {
  maps::MissionData data;
  data.mission.id = "m" + std::to_string(index);
  data.mission.site_id = "site";
  // 100 s each, 60 one after another on Mondays 10:00-11:50 (slots 10 and 11): none at the
  // same time as another (that would be two robots seeing the same people).
  const double t0 = ParseRfc3339("2026-12-07T10:00:00Z").value() + (index % 60) * 110.0 +
                    (index / 60) * 7 * 86400.0;
  std::mt19937 rng(static_cast<unsigned>(index));
  std::normal_distribution<double> step(0.0, 0.3);
  for (int p = 0; p < kPeople; ++p) {
    maps::Track track{"p" + std::to_string(p), {}};
    double x = 5.0 + p * 0.25, y = 0;
    for (int k = 0; k < kSamples; ++k) {
      track.points.push_back({t0 + 0.4 * k, x, y});
      // Inside the robot's 10 m footprint all the time, so every second of it counts.
      x = std::clamp(x + step(rng), 5.0, 15.0);
      y = std::clamp(y + step(rng), -5.0, 5.0);
    }
    data.tracks.push_back(std::move(track));
  }
  for (int k = 0; k <= 100; ++k) data.poses.push_back({t0 + k, 10.0, 0.0, 0.0});
  return data;
}

double ExpectedPersonSeconds(int index) {
  const auto data = MakeMission(index);
  double total = 0;
  for (const auto& tr : data.tracks) total += tr.points.back().t - tr.points.front().t;
  return total;
}

class CrashSafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.path = db_.path();
    config_.synchronous_full = true;  // the shipped default
    mapstore::MapStore store(config_);
    store.CreateSite({"site", "site", "UTC", 0.2, 60});
  }

  // Child: import missions first..first+count-1, writing each index to `fd` after it returns.
  [[noreturn]] void RunWriter(int fd, int first, int count) {
    try {
      mapstore::MapStore store(config_);
      for (int i = first; i < first + count; ++i) {
        const auto data = MakeMission(i);
        store.ImportMission(data);
        const int32_t ack = i;
        if (::write(fd, &ack, sizeof ack) != sizeof ack) ::_exit(3);
      }
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }

  struct Writer {
    pid_t pid;
    int acks;  // read end of the acknowledgement pipe
  };
  Writer StartWriter(int first) {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    EXPECT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      RunWriter(fds[1], first, 1000);
    }
    ::close(fds[1]);
    return {child, fds[0]};
  }

  testing::TempDir dir_{"crash_test"};
  testing::TestDatabase db_{dir_};
  mapstore::MapStoreConfig config_;
};

TEST_F(CrashSafetyTest, KillNineLosesNoAcknowledgedMission) {
  std::mt19937 rng(2026);
  // Each trial lets the writer acknowledge 0-2 missions, then kills it 0-60 ms later: usually in
  // the middle of the next import's transaction, sometimes between two.
  std::uniform_int_distribution<int> acks_before_kill(0, 2);
  std::uniform_int_distribution<int> delay_ms(0, 60);
  std::set<int> acknowledged;
  int next = 0;
  constexpr int kTrials = 50;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto [child, acks] = StartWriter(next);
    int32_t ack;
    int last = next - 1;
    for (int wanted = acks_before_kill(rng); wanted > 0; --wanted) {
      ASSERT_EQ(::read(acks, &ack, sizeof ack), static_cast<ssize_t>(sizeof ack));
      acknowledged.insert(ack);
      last = ack;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer exited by itself, status " << status;
    while (::read(acks, &ack, sizeof ack) == sizeof ack) {
      acknowledged.insert(ack);
      last = ack;
    }
    ::close(acks);
    // The mission in flight when the child died may or may not have committed: skip its index.
    next = last + 2;

    mapstore::MapStore store(config_);
    ASSERT_EQ(store.IntegrityCheck(), "ok") << "trial " << trial;
    double stored_total = 0;
    for (const auto& m : store.ListMissions("site")) {
      const int index = std::stoi(m.id.substr(1));
      const double ps =
          (store.QueryLayer("site", LayerName::kPersonSeconds, LayerSelector::Mission(m.id)))
              .SumKnown();
      // A stored mission is whole: its contribution is exactly what its data gives.
      ASSERT_NEAR(ps, ExpectedPersonSeconds(index), 1e-6) << m.id;
      stored_total += ps;
    }
    for (int id : acknowledged) {
      ASSERT_TRUE(store.FindMission("m" + std::to_string(id))) << "lost acknowledged m" << id;
    }
    // The aggregate equals the sum of the missions: nothing half-applied, nothing twice.
    const double aggregate =
        (store.QueryLayer("site", LayerName::kPersonSeconds, LayerSelector::Slot(10))).SumKnown() +
        (store.QueryLayer("site", LayerName::kPersonSeconds, LayerSelector::Slot(11))).SumKnown();
    ASSERT_NEAR(aggregate, stored_total, 1e-6 * std::max(1.0, stored_total)) << "trial " << trial;
  }
  EXPECT_GE(acknowledged.size(), 10u) << "the writer should get missions through";
  RecordProperty("acknowledged_missions", static_cast<int>(acknowledged.size()));
}

TEST_F(CrashSafetyTest, ReimportAfterAKillDoesNotDoubleCount) {
  // Kill a writer, then re-send everything it was given: the totals match one copy of each.
  const auto [child, acks] = StartWriter(0);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  int32_t ack, last = -1;
  while (::read(acks, &ack, sizeof ack) == sizeof ack) last = ack;
  ::close(acks);
  mapstore::MapStore store(config_);
  double expected = 0;
  for (int i = 0; i <= last + 1; ++i) {
    store.ImportMission(MakeMission(i));
    expected += ExpectedPersonSeconds(i);
  }
  const double aggregate =
      (store.QueryLayer("site", LayerName::kPersonSeconds, LayerSelector::Slot(10))).SumKnown() +
      (store.QueryLayer("site", LayerName::kPersonSeconds, LayerSelector::Slot(11))).SumKnown();
  EXPECT_NEAR(aggregate, expected, 1e-6 * expected);
}

// cleanmap backup while a writer imports missions: every copy is a sound database holding at least
// every mission acknowledged before it started; a restore brings the copy back whole.
TEST_F(CrashSafetyTest, OnlineBackupWhileWritingAndRestore) {
  const auto [child, acks] = StartWriter(0);
  int32_t ack = -1;
  int acknowledged = 0;
  std::string last_backup;
  size_t last_backup_missions = 0;
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(::read(acks, &ack, sizeof ack), static_cast<ssize_t>(sizeof ack));
      acknowledged = ack + 1;
    }
    const int before = acknowledged;
    last_backup = dir_.File("backup-" + std::to_string(round) + ".db");
    std::ostringstream out, err;
    ASSERT_EQ(server::RunCli({"backup", "--db", config_.path, "--out", last_backup}, out, err), 0)
        << err.str();
    EXPECT_NE(out.str().find("\"integrity\":\"ok\""), std::string::npos) << out.str();
    mapstore::MapStoreConfig copy;
    copy.path = last_backup;
    copy.read_only = true;
    mapstore::MapStore store(copy);
    EXPECT_EQ(store.IntegrityCheck(), "ok");
    last_backup_missions = store.ListMissions("site").size();
    for (int i = 0; i < before; ++i) {
      ASSERT_TRUE(store.FindMission("m" + std::to_string(i))) << "backup lacks acknowledged m" << i;
    }
    // Each mission in the copy is whole.
    for (const auto& m : store.ListMissions("site")) {
      ASSERT_NEAR(store.QueryLayer("site", LayerName::kPersonSeconds, LayerSelector::Mission(m.id))
                      .SumKnown(),
                  ExpectedPersonSeconds(std::stoi(m.id.substr(1))), 1e-6);
    }
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ::close(acks);

  // The live database moved on; restoring puts the last copy back, exactly.
  {
    mapstore::MapStore store(config_);
    ASSERT_GT(store.ListMissions("site").size(), last_backup_missions);
  }
  std::ostringstream out, err;
  ASSERT_EQ(server::RunCli({"restore", "--backup", last_backup, "--db", config_.path}, out, err), 0)
      << err.str();
  {
    mapstore::MapStore store(config_);
    EXPECT_EQ(store.IntegrityCheck(), "ok");
    EXPECT_EQ(store.ListMissions("site").size(), last_backup_missions);
    store.ImportMission(MakeMission(5000));  // and it takes writes again
  }

  // A file that is not a database is refused and the database is left as it was.
  const std::string junk = dir_.File("junk.db");
  {
    std::ofstream f(junk, std::ios::binary);
    f << std::string(8192, 'x');
  }
  std::ostringstream bad_out, bad_err;
  EXPECT_NE(server::RunCli({"restore", "--backup", junk, "--db", config_.path}, bad_out, bad_err),
            0);
  EXPECT_NE(bad_err.str().find("not a valid cleanmap database"), std::string::npos)
      << bad_err.str();
  std::ostringstream none_out, none_err;
  EXPECT_NE(server::RunCli({"backup", "--db", dir_.File("missing.db"), "--out", junk}, none_out,
                           none_err),
            0);
  mapstore::MapStore store(config_);
  EXPECT_EQ(store.ListMissions("site").size(), last_backup_missions + 1);
}

}  // namespace
}  // namespace cleanmap
