#include "planning/cell_presence_layers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "common/errors.h"
#include "common/time_format.h"
#include "tests/testing/corridor_mission.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::planning {
namespace {

TEST(CellPresenceLayersTest, CellPresenceIsPredictedForAnInstantFromTheSlotLayers) {
  testing::TempDir dir("cell_presence_layers");
  mapstore::MapStoreConfig config;
  config.path = dir.File("map.db");
  config.synchronous_full = false;
  auto store = std::make_unique<mapstore::MapStore>(config);
  CellPresenceLayers layers(*store);
  const int mon10_ = 10;  // slot mon-10
  store->CreateSite(testing::RomeMall());
  store->ImportMission(testing::CorridorMission("m1"));
  maps::MissionData later = testing::CorridorMission("m2");
  for (auto& p : later.poses) p.t += 86400 + 3600;  // Tuesday 11:00
  for (auto& track : later.tracks) {
    for (auto& p : track.points) p.t += 86400 + 3600;
  }
  later.tracks.pop_back();
  store->ImportMission(later);
  // The spectra hold exactly the slot layers: each cell's mean is its aggregate mean.
  const auto spectra = layers.BuildCellSpectra("mall");
  const maps::TiledLayer mon_ps =
      store->ReadSlotLayer("mall", maps::StoredLayer::kPersonSeconds, mon10_);
  const maps::TiledLayer mon_obs =
      store->ReadSlotLayer("mall", maps::StoredLayer::kObservedSeconds, mon10_);
  const int tue11 = 24 + 11;
  const maps::TiledLayer tue_ps =
      store->ReadSlotLayer("mall", maps::StoredLayer::kPersonSeconds, tue11);
  const maps::TiledLayer tue_obs =
      store->ReadSlotLayer("mall", maps::StoredLayer::kObservedSeconds, tue11);
  const geometry::GridGeometry geometry(0.2);
  const geometry::CellIndex walked = geometry.CellOf({-2.0, 1.05});
  const geometry::TileIndex tile = geometry::GridGeometry::TileOf(walked);
  ASSERT_TRUE(spectra.count(tile));
  const int offset = geometry::GridGeometry::OffsetInTile(walked);
  EXPECT_NEAR(
      spectra.at(tile).Mean(offset),
      (mon_ps.Get(walked) + tue_ps.Get(walked)) / (mon_obs.Get(walked) + tue_obs.Get(walked)),
      1e-6);

  // Wednesday 10:30 was never watched, Monday 10:00 was: the histogram takes Monday's hour (same
  // kind of day, then any day, each drawn towards the wider level: here the same look twice).
  const double k = CellPresenceConfig{}.histogram_prior_seconds;
  const double cell_mean = spectra.at(tile).Mean(offset);
  auto drawn = [&](double towards) {
    return (mon_ps.Get(walked) + k * towards) / (mon_obs.Get(walked) + k);
  };
  const double wednesday = ParseRfc3339("2026-12-09T09:30:00Z").value();  // 10:30 in Rome
  auto query = [&](double t, maps::CellPresenceModel model) {
    return layers.Query("mall", maps::LayerName::kPresence, mapstore::LayerSelector::At(t, model));
  };
  const maps::TiledLayer wednesday_histogram =
      query(wednesday, maps::CellPresenceModel::kHistogram);
  EXPECT_NEAR(wednesday_histogram.Get(walked), drawn(drawn(cell_mean)), 1e-9);
  EXPECT_NEAR(query(wednesday, maps::CellPresenceModel::kBest).SumKnown(),
              wednesday_histogram.SumKnown(), 1e-9);
  // 15:00 was watched on no day: the histogram does not know, the cells' FreMEn does, and the
  // best model is FreMEn.
  const double afternoon = ParseRfc3339("2026-12-09T14:00:00Z").value();
  EXPECT_EQ(query(afternoon, maps::CellPresenceModel::kHistogram).SumKnown(), 0.0);
  const maps::TiledLayer predicted = query(afternoon, maps::CellPresenceModel::kFremen);
  EXPECT_GT(predicted.Get(walked), 0.0);
  EXPECT_TRUE(std::isnan(predicted.Get({100, 100})));
  EXPECT_NEAR(query(afternoon, maps::CellPresenceModel::kBest).SumKnown(), predicted.SumKnown(),
              1e-9);
  // Monday 10:00 itself: its own look, drawn towards the pools. After many looks the slot's own
  // mean dominates.
  const double monday = ParseRfc3339("2026-12-14T09:15:00Z").value();
  EXPECT_NEAR(query(monday, maps::CellPresenceModel::kBest).Get(walked),
              drawn(drawn(drawn(cell_mean))), 1e-9);
  // 21 more Mondays, all in winter time (10:10 in Rome): weeks 1..15 after and 1..6 before.
  for (int m = 3; m <= 23; ++m) {
    const int w = m - 2;
    store->ImportMission(testing::CorridorMission("m" + std::to_string(m), w <= 15 ? w : 15 - w));
  }
  const double watched =
      store->ReadSlotLayer("mall", maps::StoredLayer::kObservedSeconds, mon10_).Get(walked);
  ASSERT_GE(watched, 3 * k);
  EXPECT_NEAR(query(monday, maps::CellPresenceModel::kBest).Get(walked),
              mon_ps.Get(walked) / mon_obs.Get(walked),
              0.25 * mon_ps.Get(walked) / mon_obs.Get(walked));
  mapstore::LayerSelector at = mapstore::LayerSelector::At(monday);
  EXPECT_THROW(layers.Query("mall", maps::LayerName::kDirt, at), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::planning
