#include "planning/planner.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "tests/testing/scratch_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::planning {
namespace {

double At(const char* rfc3339) { return ParseRfc3339(rfc3339).value(); }

// A UTC site with an aisle where one person stands through Monday 10:00-10:30, a hall that is
// empty but half dirty on Monday 14:00-14:30, and a closet the robot never saw.
class PlannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = testing::ScratchStore(dir_);
    store_->CreateSite({"shop", "shop", "UTC", 0.2, 60});
    store_->PutZone("shop", {"aisle", {{0, 0}, {4, 0}, {4, 2}, {0, 2}}});
    store_->PutZone("shop", {"hall", {{10, 0}, {14, 0}, {14, 2}, {10, 2}}});
    store_->PutZone("shop", {"closet", {{30, 0}, {32, 0}, {32, 2}, {30, 2}}});
    store_->ImportMission(Mission("morning", At("2026-12-07T10:00:00Z"), true, false));
    store_->ImportMission(Mission("afternoon", At("2026-12-07T14:00:00Z"), false, true));
  }

  static maps::MissionData Mission(const std::string& id, double t0, bool person, bool dirt) {
    maps::MissionData m;
    m.mission.id = id;
    m.mission.site_id = "shop";
    for (int k = 0; k <= 1800; ++k) m.poses.push_back({t0 + k, 5.0, 1.0, 0.0});
    if (person) {
      maps::Track standing{"p", {}};
      for (int k = 0; k <= 1800; ++k) standing.points.push_back({t0 + k, 1.01, 1.01});
      m.tracks.push_back(standing);
    }
    for (double x = 10.1; x < 14.0; x += 0.2) {
      for (double y = 0.1; y < 2.0; y += 0.2) {
        m.dirt.push_back({t0 + 60, x, y, 1.0, dirt && x < 12.0});
      }
    }
    for (double x = 0.1; x < 4.0; x += 0.2) m.dirt.push_back({t0 + 60, x, 0.5, 1.0, false});
    return m;
  }

  testing::TempDir dir_{"planner_test"};
  std::unique_ptr<mapstore::MapStore> store_;
};

TEST_F(PlannerTest, ModelSummarisesZonesPerSlot) {
  const SiteModel model = BuildSiteModel(*store_, "shop");
  ASSERT_EQ(model.zones.size(), 3u);
  const ZoneModel* aisle = model.FindZone("aisle");
  ASSERT_NE(aisle, nullptr);
  EXPECT_EQ(aisle->cell_count, 20 * 10);
  EXPECT_NEAR(aisle->by_slot[10].presence_sum, 1.0, 1e-9);  // one person, all the time
  EXPECT_EQ(aisle->by_slot[10].observed_cells, 200);
  EXPECT_EQ(aisle->by_slot[11].observed_cells, 0);
  EXPECT_NEAR(aisle->prior_people, 0.5, 1e-9);  // mean of 1 (mon-10) and 0 (mon-14)
  EXPECT_EQ(model.FindZone("closet")->by_slot[10].observed_cells, 0);
  EXPECT_EQ(model.data_version, store_->DataVersion("shop"));
}

TEST_F(PlannerTest, WhenToCleanPrefersObservedEmptyTimesAndDoesNotTrustMissingData) {
  const SiteModel model = BuildSiteModel(*store_, "shop");
  CleaningWindowQuery q;
  q.zone = "aisle";
  q.from = At("2026-12-07T09:00:00Z");
  q.to = At("2026-12-07T16:00:00Z");
  q.duration_s = 1800;
  q.step_s = 1800;
  q.limit = 100;
  const auto windows = WhenToClean(model, q);
  ASSERT_EQ(windows.size(), 14u);  // starts 09:00, 09:30, ..., 15:30
  EXPECT_DOUBLE_EQ(windows[0].start, At("2026-12-07T14:00:00Z"));
  EXPECT_DOUBLE_EQ(windows[1].start, At("2026-12-07T14:30:00Z"));
  EXPECT_DOUBLE_EQ(windows[0].expected_people, 0.0);
  EXPECT_TRUE(windows[0].has_data);
  EXPECT_DOUBLE_EQ(windows[0].observed_fraction, 1.0);
  EXPECT_GT(windows[0].confidence, 0.9);
  // Unobserved hours are assumed as busy as the zone's average, not empty.
  EXPECT_FALSE(windows[2].has_data);
  EXPECT_NEAR(windows[2].expected_people, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(windows[2].assumed_seconds, 1800);
  EXPECT_EQ(windows[2].confidence, 0.0);
  // The busy morning comes last.
  EXPECT_NEAR(windows.back().expected_people, 1.0, 1e-9);
  EXPECT_GE(windows.back().start, At("2026-12-07T10:00:00Z"));
  EXPECT_LT(windows.back().start, At("2026-12-07T11:00:00Z"));
}

TEST_F(PlannerTest, AnotherWeekdayTakesTheSameHoursOfTheDaysSeen) {
  const SiteModel model = BuildSiteModel(*store_, "shop");
  const ZoneModel* aisle = model.FindZone("aisle");
  // Thursday was never seen; Monday at 10:00 someone stood in the aisle and at 14:00 nobody.
  const CleaningWindow busy =
      EvaluateWindow(model, *aisle, At("2026-12-10T10:00:00Z"), At("2026-12-10T10:30:00Z"));
  EXPECT_NEAR(busy.expected_people, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(busy.assumed_seconds, 1800);
  EXPECT_DOUBLE_EQ(busy.pooled_seconds, 1800);
  EXPECT_FALSE(busy.has_data);
  const CleaningWindow quiet =
      EvaluateWindow(model, *aisle, At("2026-12-10T14:00:00Z"), At("2026-12-10T14:30:00Z"));
  EXPECT_NEAR(quiet.expected_people, 0.0, 1e-9);
  // Saturday is not a weekday, but no weekend was seen either: any day's 10:00 stands in.
  EXPECT_NEAR(EvaluateWindow(model, *aisle, At("2026-12-12T10:00:00Z"), At("2026-12-12T10:30:00Z"))
                  .expected_people,
              1.0, 1e-9);
  // An hour no day was seen at still gets the zone's mean, not another hour's figure.
  const CleaningWindow night =
      EvaluateWindow(model, *aisle, At("2026-12-10T03:00:00Z"), At("2026-12-10T03:30:00Z"));
  EXPECT_NEAR(night.expected_people, aisle->prior_people, 1e-9);
  EXPECT_DOUBLE_EQ(night.pooled_seconds, 0);
}

TEST_F(PlannerTest, WhenToCleanValidatesItsWindow) {
  const SiteModel model = BuildSiteModel(*store_, "shop");
  CleaningWindowQuery q;
  q.zone = "aisle";
  q.from = At("2026-12-07T09:00:00Z");
  q.to = q.from + 600;
  EXPECT_THROW(WhenToClean(model, q), InvalidInput);  // shorter than the duration
  q.to = q.from + 30 * 86400.0;
  EXPECT_THROW(WhenToClean(model, q), InvalidInput);
  q.to = q.from + 86400;
  q.zone = "roof";
  EXPECT_THROW(WhenToClean(model, q), NotFound);
}

TEST_F(PlannerTest, WhereToCleanRanksDirtyEmptyZonesFirst) {
  const SiteModel model = BuildSiteModel(*store_, "shop");
  const auto now = WhereToClean(model, At("2026-12-07T14:05:00Z"), 1800);
  ASSERT_EQ(now.size(), 3u);
  EXPECT_EQ(now[0].zone, "hall");
  EXPECT_NEAR(now[0].dirty_fraction, 0.5, 1e-9);
  EXPECT_NEAR(now[0].expected_dirty_m2, 4.0, 1e-9);
  EXPECT_FALSE(now[0].dirt_from_whole_week);
  EXPECT_NE(now[0].reason.find("50% of the floor"), std::string::npos) << now[0].reason;
  EXPECT_EQ(now[1].zone, "aisle");
  EXPECT_EQ(now[2].zone, "closet");
  EXPECT_FALSE(now[2].dirt_known);
  // On Tuesday there is no dirt data for the slot: the week's pooled figure is used. The morning
  // mission saw the hall clean, so its dirty half was dirty in 1 of 2 missions: 0.5 * 0.5.
  const auto tuesday = WhereToClean(model, At("2026-12-08T14:05:00Z"), 1800);
  EXPECT_EQ(tuesday[0].zone, "hall");
  EXPECT_TRUE(tuesday[0].dirt_from_whole_week);
  EXPECT_NEAR(tuesday[0].dirty_fraction, 0.25, 1e-9);
}

TEST_F(PlannerTest, DataVersionMovesWithMissionsAndZones) {
  const int64_t v0 = store_->DataVersion("shop");
  store_->PutZone("shop", {"new", {{0, 0}, {1, 0}, {0, 1}}});
  const int64_t v1 = store_->DataVersion("shop");
  EXPECT_GT(v1, v0);
  store_->ImportMission(Mission("evening", At("2026-12-07T18:00:00Z"), false, false));
  EXPECT_GT(store_->DataVersion("shop"), v1);
}

// `people` standing in the aisle for 20 minutes from t0.
maps::MissionData Crowd(const std::string& id, double t0, int people) {
  maps::MissionData m;
  m.mission.id = id;
  m.mission.site_id = "shop";
  for (int k = 0; k <= 1200; k += 2) m.poses.push_back({t0 + k, 5.0, 1.0, 0.0});
  for (int p = 0; p < people; ++p) {
    maps::Track standing{"p" + std::to_string(p), {}};
    for (int k = 0; k <= 1200; k += 2) standing.points.push_back({t0 + k, 0.5 + p * 0.6, 1.01});
    standing.points.back().t = t0 + 1200;
    m.tracks.push_back(standing);
  }
  return m;
}

void ExpectSameFremen(const ZoneModel& zone, const SiteModel& model) {
  const FremenModel from_samples =
      FitFremen(OpenSamples(zone.samples, model.slots, model.open_slots), FremenConfig{});
  EXPECT_EQ(zone.fremen.order(), from_samples.order());
  for (double t = At("2026-12-16T00:00:00Z"); t < At("2026-12-23T00:00:00Z"); t += 5400) {
    ASSERT_NEAR(zone.fremen.Predict(t), from_samples.Predict(t), 1e-6) << FormatRfc3339(t);
  }
}

// The store keeps each zone's sums as missions end and are replaced; the FreMEn model fitted
// from them is the one fitted to the zone's samples, and it follows a rhythm (more people in the
// afternoon) into days never seen.
TEST_F(PlannerTest, ZoneModelsFromStoredSumsAreThoseOfTheirSamples) {
  const double monday = At("2026-12-07T00:00:00Z");
  for (int day = 0; day < 9; ++day) {
    for (const int hour : {8, 11, 15, 18}) {
      store_->ImportMission(Crowd("d" + std::to_string(day) + "h" + std::to_string(hour),
                                  monday + day * 86400.0 + hour * 3600.0, hour >= 15 ? 5 : 1));
    }
  }
  SiteModel model = BuildSiteModel(*store_, "shop", ZoneSamples::kIncluded);
  const ZoneModel* aisle = model.FindZone("aisle");
  ASSERT_NE(aisle, nullptr);
  EXPECT_EQ(aisle->samples.size(), 2u + 9 * 4);
  EXPECT_EQ(aisle->scores.test_samples, aisle->samples.size());
  ExpectSameFremen(*aisle, model);
  // Afternoons are busier than mornings on a day no mission saw.
  EXPECT_GT(aisle->fremen.Predict(At("2026-12-17T16:10:00Z")),
            2.0 * aisle->fremen.Predict(At("2026-12-17T08:10:00Z")));
  // Replaced missions leave the sums as if they had been imported so at first.
  store_->ImportMission(Crowd("d3h15", monday + 3 * 86400.0 + 15 * 3600.0, 0));
  store_->ImportMission(Crowd("d4h8", monday + 4 * 86400.0 + 8 * 3600.0, 4));
  model = BuildSiteModel(*store_, "shop", ZoneSamples::kIncluded);
  ExpectSameFremen(*model.FindZone("aisle"), model);
  EXPECT_TRUE(BuildSiteModel(*store_, "shop").FindZone("aisle")->samples.empty());
}

}  // namespace
}  // namespace cleanmap::planning
