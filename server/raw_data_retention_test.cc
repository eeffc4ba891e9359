#include "server/raw_data_retention.h"

#include <gtest/gtest.h>

#include <sstream>

#include "common/clock.h"
#include "tests/testing/corridor_mission.h"
#include "tests/testing/scratch_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::server {
namespace {

class RawDataRetentionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = testing::ScratchStore(dir_, clock_);
    store_->CreateSite(testing::RomeMall());
    store_->ImportMission(testing::CorridorMission("m1"));
    store_->ImportMission(testing::CorridorMission("m2", 3));  // three weeks later
  }
  int Tracks(const std::string& mission) {
    return static_cast<int>(store_->GetMissionSummary(mission).track_count);
  }

  testing::TempDir dir_{"retention"};
  // Four weeks and a day after m1 (2026-12-07): m1 ended over 28 days ago, m2 8 days ago.
  std::shared_ptr<FakeClock> clock_ =
      std::make_shared<FakeClock>(ParseRfc3339("2027-01-05T10:00:00Z").value());
  std::unique_ptr<mapstore::MapStore> store_;
};

TEST_F(RawDataRetentionTest, DeletesWhatEndedLongerAgoThanTheRetentionTime) {
  std::ostringstream log;
  {
    RawDataRetention retention(*store_, 28, std::chrono::hours(1), log);
    retention.RunOnce();  // after the thread's first pass, or as it: m1 has gone either way
    EXPECT_EQ(Tracks("m1"), 0);
    EXPECT_EQ(Tracks("m2"), 2);
    clock_->Advance(21 * 86400.0);               // m2 is 29 days old
    EXPECT_EQ(retention.RunOnce().missions, 1);  // the thread sleeps for an hour now
    EXPECT_EQ(Tracks("m2"), 0);
  }
  EXPECT_NE(log.str().find("of 1 mission(s) that ended over 28 days ago"), std::string::npos)
      << log.str();
}

TEST_F(RawDataRetentionTest, ZeroDaysKeepsEverything) {
  std::ostringstream log;
  RawDataRetention retention(*store_, 0, std::chrono::hours(1), log);
  EXPECT_EQ(retention.RunOnce().missions, 0);
  EXPECT_EQ(Tracks("m1"), 2);
  EXPECT_EQ(log.str(), "");
}

// Floor images go when their site's time is up, whatever raw_days says.
TEST_F(RawDataRetentionTest, FloorImagesGoWhenTheirSitesTimeIsUp) {
  maps::Site lab = testing::RomeMall();
  lab.id = "lab";
  lab.floor_image_days = 3;
  store_->CreateSite(lab);
  store_->CreateMission({"scrub", "lab", "r", std::nullopt, std::nullopt, false});
  const double now = clock_->Now();
  for (const double age_days : {3.2, 2.5}) {
    const maps::FloorImage image{{now - age_days * 86400.0, 0, 0, 0}, "colour", "depth"};
    store_->AddFloorFrame("scrub", image.pose, {}, {}, &image);
  }
  std::ostringstream log;
  RawDataRetention retention(*store_, 0, std::chrono::hours(1), log);
  retention.RunOnce();  // after the thread's first pass, or as it
  ASSERT_EQ(store_->ListFloorImages("lab").size(), 1u);
  EXPECT_EQ(store_->ListFloorImages("lab")[0].pose.t, now - 2.5 * 86400.0);
  clock_->Advance(86400.0);
  EXPECT_EQ(retention.RunOnce().floor_images, 1);
  EXPECT_TRUE(store_->ListFloorImages("lab").empty());
  EXPECT_EQ(Tracks("m1"), 2);  // raw_days 0: trajectories kept
  EXPECT_NE(log.str().find("deleted 1 floor image(s)"), std::string::npos) << log.str();
}

}  // namespace
}  // namespace cleanmap::server
