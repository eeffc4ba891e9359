#include "api/report_json.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "tests/testing/scratch_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

double At(const char* rfc3339) { return ParseRfc3339(rfc3339).value(); }

maps::MissionData Drive(const std::string& id, const std::string& site, double t0) {
  maps::MissionData m;
  m.mission = {id, site, "flobot-1", t0, t0 + 600, true};
  for (int k = 0; k <= 60; ++k) m.poses.push_back({t0 + 10 * k, static_cast<double>(k), 0, 0});
  return m;
}

class ReportJsonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = testing::ScratchStore(dir_);
    store_->CreateSite({"rome", "Via Roma", "Europe/Rome", 0.2, 60});
    store_->CreateSite({"ny", "Fifth Avenue", "America/New_York", 0.2, 60});
    store_->PutZone("rome", {"entrance", {{0, -2}, {10, -2}, {10, 2}, {0, 2}}});
  }

  json Report(const std::string& mission) {
    return MissionReportToJson(planning::BuildMissionReport(*store_, mission));
  }

  testing::TempDir dir_{"report_json_test"};
  std::unique_ptr<mapstore::MapStore> store_;
};

TEST_F(ReportJsonTest, UtcInstantsKeepTheirFieldsAndGainLocalOnesWithTheOffset) {
  const double t0 = At("2026-12-07T09:05:00Z");
  maps::MissionData m = Drive("rome-1", "rome", t0);
  m.floor_objects.push_back({t0 + 40, 4.0, 0.5, 0.3, 0.2, 0.1});
  m.dirt.push_back({t0 + 50, 5.1, 0.1, 20, true});
  store_->ImportMission(m);
  const json r = Report("rome-1");
  EXPECT_EQ(r["timezone"], "Europe/Rome");
  EXPECT_EQ(r["site_name"], "Via Roma");
  EXPECT_EQ(r["start"], "2026-12-07T09:05:00Z");
  EXPECT_EQ(r["start_local"], "2026-12-07T10:05:00+01:00");
  EXPECT_EQ(r["end"], "2026-12-07T09:15:00Z");
  EXPECT_EQ(r["end_local"], "2026-12-07T10:15:00+01:00");
  ASSERT_EQ(r["floor_objects"].size(), 1u);
  EXPECT_EQ(r["floor_objects"][0]["first_seen"], "2026-12-07T09:05:40Z");
  EXPECT_EQ(r["floor_objects"][0]["first_seen_local"], "2026-12-07T10:05:40+01:00");
  ASSERT_EQ(r["dirt_spots"].size(), 1u);
  EXPECT_EQ(r["dirt_spots"][0]["zone"], "entrance");
  EXPECT_EQ(r["people"]["met_range_m"], 10.0);
  EXPECT_TRUE(r["people"]["closest_approach_m"].is_null());
}

TEST_F(ReportJsonTest, NewYorkOffsetsFollowDaylightSavingAcrossTheChange) {
  // Ten minutes of cleaning over the spring change of 2026-03-08 read 01:55 EST to 03:05 EDT.
  store_->ImportMission(Drive("ny-dst", "ny", At("2026-03-08T06:55:00Z")));
  const json dst = Report("ny-dst");
  EXPECT_EQ(dst["timezone"], "America/New_York");
  EXPECT_EQ(dst["start_local"], "2026-03-08T01:55:00-05:00");
  EXPECT_EQ(dst["end_local"], "2026-03-08T03:05:00-04:00");
  EXPECT_EQ(dst["duration_s"], 600.0);
  store_->ImportMission(Drive("ny-summer", "ny", At("2026-07-06T14:05:00Z")));
  EXPECT_EQ(Report("ny-summer")["start_local"], "2026-07-06T10:05:00-04:00");
  EXPECT_TRUE(Report("ny-summer")["dirt_spots"].empty());
}

TEST_F(ReportJsonTest, AMissionNotStartedHasNullTimesBothWays) {
  store_->CreateMission({"pending", "rome", "flobot-1", std::nullopt, std::nullopt, false});
  const json r = Report("pending");
  EXPECT_TRUE(r["start"].is_null());
  EXPECT_TRUE(r["start_local"].is_null());
  EXPECT_TRUE(r["end_local"].is_null());
}

}  // namespace
}  // namespace cleanmap::api
