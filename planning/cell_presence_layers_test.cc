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

  // A slot never observed: the histogram does not know, the cells' FreMEn does.
  const double wednesday = ParseRfc3339("2026-12-09T09:30:00Z").value();  // 10:30 in Rome
  EXPECT_EQ(layers
                .Query("mall", maps::LayerName::kPresence,
                       mapstore::LayerSelector::At(wednesday, maps::CellPresenceModel::kHistogram))
                .SumKnown(),
            0.0);
  mapstore::LayerSelector at =
      mapstore::LayerSelector::At(wednesday, maps::CellPresenceModel::kFremen);
  const maps::TiledLayer predicted = layers.Query("mall", maps::LayerName::kPresence, at);
  EXPECT_GT(predicted.Get(walked), 0.0);
  EXPECT_TRUE(std::isnan(predicted.Get({100, 100})));
  at = mapstore::LayerSelector::At(
      wednesday);  // best: nothing watched on Wednesdays, FreMEn everywhere
  EXPECT_NEAR(layers.Query("mall", maps::LayerName::kPresence, at).SumKnown(), predicted.SumKnown(),
              1e-9);
  // Monday 10:00 watched for ten minutes: a glimpse, FreMEn answers; after an hour of looking
  // the slot's own mean does.
  at = mapstore::LayerSelector::At(ParseRfc3339("2026-12-14T09:15:00Z").value());
  EXPECT_NEAR(layers.Query("mall", maps::LayerName::kPresence, at).Get(walked),
              *layers.BuildCellSpectra("mall").at(tile).Predict(offset, 10.25 * 3600), 1e-9);
  for (int k = 3; k <= 8; ++k)
    store->ImportMission(testing::CorridorMission("m" + std::to_string(k)));
  ASSERT_GE(store->ReadSlotLayer("mall", maps::StoredLayer::kObservedSeconds, mon10_).Get(walked),
            CellPresenceConfig{}.min_histogram_seconds);
  EXPECT_NEAR(layers.Query("mall", maps::LayerName::kPresence, at).Get(walked),
              mon_ps.Get(walked) / mon_obs.Get(walked), 1e-9);
  EXPECT_THROW(layers.Query("mall", maps::LayerName::kDirt, at), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::planning
