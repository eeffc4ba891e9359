// Imports the real ETH (seq_eth) and UCY (zara01) pedestrian trajectories through the command line
// and checks the map store's invariants on them: person-seconds conserve the tracks' durations,
// the split between slots matches an independent computation, presence sums to the mean number
// of people in view, and a re-import changes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/time_format.h"
#include "maps/time_slots.h"
#include "mapstore/map_store.h"
#include "missionlog/mission_files.h"
#include "server/cli.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/test_database.h"

namespace cleanmap {
namespace {

using maps::LayerName;
using mapstore::LayerSelector;

struct Dataset {
  const char* name;
  const char* obsmat;
  double seconds_per_frame;
  size_t people;
};

void PrintTo(const Dataset& d, std::ostream* os) { *os << d.name; }

class TrajectoryImportTest : public ::testing::TestWithParam<Dataset> {
 protected:
  int Cli(std::vector<std::string> args) {
    std::ostringstream out, err;
    const int rc = server::RunCli(args, out, err);
    EXPECT_EQ(rc, 0) << err.str();
    return rc;
  }

  testing::TempDir dir_{"trajectory_test"};
  testing::TestDatabase database_{dir_};
  std::string db_ = database_.path();
};

TEST_P(TrajectoryImportTest, InvariantsHoldOnRealTrajectories) {
  const Dataset& d = GetParam();
  // Start five minutes before the spring-forward jump in Rome (2026-03-29 01:00Z, 02:00 CET ->
  // 03:00 CEST), so the recording spans slots sun-01 and sun-03.
  const double jump = ParseRfc3339("2026-03-29T01:00:00Z").value();
  const double first_frame_t = jump - 300.0;
  auto tracks = missionlog::ReadObsmat(d.obsmat, 0.0, d.seconds_per_frame);
  ASSERT_EQ(tracks.size(), d.people);
  double t_first = 1e300;
  for (const auto& tr : tracks) {
    for (const auto& p : tr.points) t_first = std::min(t_first, p.t);
  }
  // Write the tracks CSV with RFC 3339 times, as an integrator would.
  const std::string csv = dir_.File("tracks.csv");
  {
    std::ofstream out(csv);
    out.precision(12);
    out << "track_id,t,x,y\n";
    for (auto& tr : tracks) {
      for (auto& p : tr.points) {
        p.t = first_frame_t + (p.t - t_first);
        p.t = std::round(p.t * 1000.0) / 1000.0;  // RFC 3339 with milliseconds
        out << tr.id << "," << FormatRfc3339(p.t) << "," << p.x << "," << p.y << "\n";
      }
    }
  }
  // Independent expectations from the raw samples.
  const maps::HumanLayerConfig rules;
  double total_duration = 0, before_jump = 0, t_min = 1e300, t_max = -1e300;
  for (const auto& tr : tracks) {
    for (size_t k = 0; k < tr.points.size(); ++k) {
      t_min = std::min(t_min, tr.points[k].t);
      t_max = std::max(t_max, tr.points[k].t);
      if (k == 0) continue;
      const double a = tr.points[k - 1].t, b = tr.points[k].t;
      if (b - a > rules.max_track_gap_s) continue;
      total_duration += b - a;
      before_jump += std::max(0.0, std::min(b, jump) - a);
    }
  }
  ASSERT_GT(total_duration, 1000.0);

  ASSERT_EQ(Cli({"site", "create", "--db", db_, "--id", "plaza", "--timezone", "Europe/Rome"}), 0);
  ASSERT_EQ(Cli({"import", "--db", db_, "--site", "plaza", "--mission", d.name, "--tracks", csv}),
            0);

  mapstore::MapStoreConfig config;
  config.path = db_;
  mapstore::MapStore store(config);
  const maps::SlotScheme slots("Europe/Rome", 60);
  const int sun01 = *slots.ParseLabel("sun-01"), sun02 = *slots.ParseLabel("sun-02"),
            sun03 = *slots.ParseLabel("sun-03");
  const double ps01 =
      (store.QueryLayer("plaza", LayerName::kPersonSeconds, LayerSelector::Slot(sun01))).SumKnown();
  const double ps03 =
      (store.QueryLayer("plaza", LayerName::kPersonSeconds, LayerSelector::Slot(sun03))).SumKnown();
  EXPECT_EQ(
      (store.QueryLayer("plaza", LayerName::kPersonSeconds, LayerSelector::Slot(sun02))).SumKnown(),
      0.0);
  // Invariant: summed person-seconds equal summed track durations, split at the slot boundary.
  EXPECT_NEAR(ps01 + ps03, total_duration, 1e-6 * total_duration);
  EXPECT_NEAR(ps01, before_jump, 1e-6 * total_duration);
  EXPECT_NEAR((store.QueryLayer("plaza", LayerName::kPersonSeconds, LayerSelector::Mission(d.name)))
                  .SumKnown(),
              total_duration, 1e-6 * total_duration);

  // Passes: every track enters at least one cell; no cell is entered by more tracks than exist.
  const auto passes = store.QueryLayer("plaza", LayerName::kPasses, LayerSelector::Mission(d.name));
  double max_passes = 0;
  for (const auto& [t, tile] : passes.tiles()) {
    for (double v : tile) {
      if (!std::isnan(v)) max_passes = std::max(max_passes, v);
    }
  }
  EXPECT_LE(max_passes, static_cast<double>(2 * d.people));  // a track may count in both slots
  EXPECT_GE(passes.SumKnown(), static_cast<double>(d.people));
  const geometry::GridGeometry g(0.2);
  for (const auto& tr : tracks) {
    const auto c = g.CellOf({tr.points.front().x, tr.points.front().y});
    ASSERT_GE(passes.Get(c), 1.0) << tr.id;
  }

  // Without poses the tracks' bounding box is observed for the whole recording, so presence
  // summed over cells is the mean number of people in view: total person-seconds / duration.
  const auto presence =
      store.QueryLayer("plaza", LayerName::kPresence, LayerSelector::Mission(d.name));
  EXPECT_NEAR(presence.SumKnown(), total_duration / (t_max - t_min), 1e-6 * total_duration);

  // Re-importing the same mission changes nothing.
  ASSERT_EQ(Cli({"import", "--db", db_, "--site", "plaza", "--mission", d.name, "--tracks", csv}),
            0);
  EXPECT_DOUBLE_EQ(
      (store.QueryLayer("plaza", LayerName::kPersonSeconds, LayerSelector::Slot(sun01))).SumKnown(),
      ps01);
  EXPECT_DOUBLE_EQ(
      (store.QueryLayer("plaza", LayerName::kPersonSeconds, LayerSelector::Slot(sun03))).SumKnown(),
      ps03);
  EXPECT_EQ(store.IntegrityCheck(), "ok");
}

INSTANTIATE_TEST_SUITE_P(
    RealData, TrajectoryImportTest,
    ::testing::Values(
        Dataset{"eth", "../shared/data/trajectories/eth/seq_eth/obsmat.txt", 1.0 / 15.0, 360},
        Dataset{"zara01", "../shared/data/trajectories/ucy/zara01/obsmat.txt", 1.0 / 25.0, 148}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace cleanmap
