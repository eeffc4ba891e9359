#include "planning/mission_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "tests/testing/scratch_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::planning {
namespace {

double At(const char* rfc3339) { return ParseRfc3339(rfc3339).value(); }

// A robot driving along y = 0 from x = 0 to x = 60 at 1 m/s, on a UTC site.
maps::MissionData Drive(const std::string& id, double t0) {
  maps::MissionData m;
  m.mission.id = id;
  m.mission.site_id = "shop";
  m.mission.start_t = t0;
  m.mission.end_t = t0 + 60;
  m.mission.ended = true;
  for (int k = 0; k <= 60; ++k) m.poses.push_back({t0 + k, static_cast<double>(k), 0.0, 0.0});
  return m;
}

// A person standing at (x, y) from t0 + from to t0 + to.
maps::Track Standing(const std::string& id, double t0, double x, double y, int from, int to) {
  maps::Track track{id, {}};
  for (int k = from; k <= to; ++k) track.points.push_back({t0 + k, x, y});
  return track;
}

class MissionReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = testing::ScratchStore(dir_);
    store_->CreateSite({"shop", "shop", "UTC", 0.2, 60});
  }

  testing::TempDir dir_{"mission_report_test"};
  std::unique_ptr<mapstore::MapStore> store_;
};

TEST_F(MissionReportTest, PeopleMetAreThoseWhoCameWithinRangeNotEveryoneTheLidarTracked) {
  const double t0 = At("2026-12-07T10:00:00Z");
  maps::MissionData m = Drive("morning", t0);
  m.tracks.push_back(Standing("beside the path", t0, 20.0, 3.0, 10, 30));  // 3 m at t0 + 20
  m.tracks.push_back(Standing("across the hall", t0, 30.0, 15.0, 0, 60));  // never nearer than 15
  // In sight only while the robot was 10.6-13.9 m away, gone before it came nearer.
  m.tracks.push_back(Standing("left early", t0, 50.0, 7.0, 38, 42));
  store_->ImportMission(m);

  const MissionReport report = BuildMissionReport(*store_, "morning");
  EXPECT_EQ(report.people_met, 1);
  EXPECT_NEAR(report.closest_approach_m, 3.0, 1e-9);

  MissionReportConfig config;
  config.met_range_m = 12.0;
  EXPECT_EQ(BuildMissionReport(*store_, "morning", config).people_met, 2);
  config.met_range_m = 20.0;
  EXPECT_EQ(BuildMissionReport(*store_, "morning", config).people_met, 3);
}

TEST_F(MissionReportTest, RollingPeopleMetCountsOtherMissionsByTheSameRange) {
  const double t0 = At("2026-12-07T10:00:00Z"), t1 = At("2026-12-08T10:00:00Z");
  maps::MissionData monday = Drive("monday", t0);
  monday.tracks.push_back(Standing("near", t0, 5.0, 1.0, 0, 10));
  monday.tracks.push_back(Standing("far", t0, 5.0, 30.0, 0, 10));
  store_->ImportMission(monday);
  maps::MissionData tuesday = Drive("tuesday", t1);
  tuesday.tracks.push_back(Standing("near", t1, 40.0, -2.0, 35, 45));
  store_->ImportMission(tuesday);

  const MissionReport report = BuildMissionReport(*store_, "tuesday");
  EXPECT_EQ(report.people_met, 1);
  EXPECT_EQ(report.rolling.missions, 2);
  EXPECT_EQ(report.rolling.people_met, 2);
}

TEST_F(MissionReportTest, DirtSpotsNameTheZoneTheyAreIn) {
  store_->PutZone("shop", {"till", {{20, -2}, {30, -2}, {30, 2}, {20, 2}}});
  store_->PutZone("shop", {"aisle", {{0, -2}, {10, -2}, {10, 2}, {0, 2}}});
  const double t0 = At("2026-12-07T10:00:00Z");
  maps::MissionData m = Drive("morning", t0);
  for (double x : {5.1, 5.3, 25.1, 45.1}) m.dirt.push_back({t0 + x, x, 0.1, 20, true});
  store_->ImportMission(m);

  const MissionReport report = BuildMissionReport(*store_, "morning");
  ASSERT_EQ(report.dirt_spots.size(), 3u);
  EXPECT_EQ(report.dirt_spots[0].zone, "aisle");  // the largest: two cells
  EXPECT_NEAR(report.dirt_spots[0].x, 5.2, 1e-9);
  auto zone_at = [&](double x) {
    for (const auto& spot : report.dirt_spots) {
      if (std::abs(spot.x - x) < 1e-6) return spot.zone;
    }
    return std::string("no spot there");
  };
  EXPECT_EQ(zone_at(25.1), "till");
  EXPECT_EQ(zone_at(45.1), "");  // in no zone
  // The report carries what its page needs: the site's clock and what "met" means.
  EXPECT_EQ(report.site.timezone, "UTC");
  EXPECT_EQ(report.met_range_m, 10.0);
  ASSERT_EQ(report.zones.size(), 2u);
  EXPECT_EQ(report.zones[0].zone, "aisle");
  EXPECT_EQ(report.zones[0].polygon.size(), 4u);
}

}  // namespace
}  // namespace cleanmap::planning
