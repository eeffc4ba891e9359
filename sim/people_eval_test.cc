#include "sim/people_eval.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/testing/temp_dir.h"

namespace cleanmap::sim {
namespace {

// A 20 s mission: the robot stands at the origin; person 1 walks along y = 2 from x = -3 to x = 3,
// in sight all the time; person 2 stands behind a wall (x in [4, 5]) at (8, 0), out of sight.
class PeopleEvalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    log_.dir = dir_.path();
    log_.info.site = {"s", "s", "UTC", 0.2, 60};
    log_.info.mission_id = "m";
    log_.info.start_t = 1000;
    log_.info.end_t = 1020;
    for (double t = 1000; t <= 1020; t += 1) log_.poses.push_back({t, 0, 0, 0});
    std::filesystem::create_directories(dir_.path() / "truth");
    std::ofstream people(dir_.path() / "truth" / "people.csv");
    people << "track_id,t,x,y,carrying\n";
    for (int k = 0; k <= 40; ++k) {
      const double t = 1000 + 0.5 * k;
      people << "1," << t + 0.1 << "," << Walker(t + 0.1) << ",2,\n";
      people << "2," << t + 0.3 << ",8,0,\n";
    }
    std::ofstream walls(dir_.path() / "truth" / "walls.csv");
    walls << "min_x,min_y,max_x,max_y,height\n4,-3,5,3,2\n";
  }
  static double Walker(double t) { return -3.0 + 0.3 * (t - 1000); }
  // The walker as a tracker would report it, at 10 Hz between t0 and t1.
  static maps::Track WalkerTrack(const std::string& id, double t0, double t1) {
    maps::Track track{id, {}};
    for (double t = t0; t <= t1 + 1e-9; t += 0.1) track.points.push_back({t, Walker(t), 2.05});
    return track;
  }
  // Person-seconds of the tracks, by the store's rules.
  maps::TiledLayer Layer(const std::vector<maps::Track>& tracks) const {
    return PersonSecondsOf(log_, tracks, {});
  }

  testing::TempDir dir_{"people_eval"};
  missionlog::MissionLog log_;
};

TEST_F(PeopleEvalTest, OnlyThePersonInSightIsTruth) {
  const auto truth = VisibleTruth(log_, 10.0);
  ASSERT_EQ(truth.size(), 1u);  // person 2 is behind the wall
  EXPECT_EQ(truth[0].id.substr(0, 2), "1#");
  EXPECT_EQ(truth[0].points.size(), 41u);
  EXPECT_TRUE(VisibleTruth(log_, 1.0).empty());  // never within 1 m
}

TEST_F(PeopleEvalTest, StructureLowerThanTheLidarHidesNobody) {
  log_.info.lidar_mount.translation.z() = 0.8;
  EXPECT_EQ(VisibleTruth(log_, 10.0).size(), 1u);  // the 2 m wall still hides person 2
  std::ofstream(dir_.path() / "truth" / "walls.csv")
      << "min_x,min_y,max_x,max_y,height\n4,-3,5,3,0.5\n";  // a bench
  const auto truth = VisibleTruth(log_, 10.0);
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[1].id.substr(0, 2), "2#");
}

TEST_F(PeopleEvalTest, AFaithfulTrackScoresOneEverywhere) {
  const std::vector<maps::Track> tracks = {WalkerTrack("a", 1000.1, 1020.1)};
  const PeopleEval e = EvaluatePeople(log_, tracks, Layer(tracks), {}, {});
  EXPECT_NEAR(e.ratio(), 1.0, 0.05);
  EXPECT_GT(e.cosine(), 0.95);
  EXPECT_NEAR(e.precision(), 1.0, 1e-9);
  EXPECT_EQ(e.people_in_sight, 1);
  EXPECT_DOUBLE_EQ(e.tracks_per_person(), 1.0);
  EXPECT_EQ(e.mot.identity_switches, 0);
  EXPECT_EQ(e.mot.false_positives, 0);
  EXPECT_GT(e.mot.mota(), 0.95);
  EXPECT_GT(e.identity.idf1(), 0.95);
}

TEST_F(PeopleEvalTest, APersonInPiecesAndAPhantomCostIdentityAndPrecision) {
  // The walker in two pieces with a 2 s hole, and a phantom track in a corner for 10 s.
  std::vector<maps::Track> tracks = {WalkerTrack("a", 1000.1, 1009.0),
                                     WalkerTrack("b", 1011.0, 1020.1)};
  maps::Track phantom{"c", {}};
  for (double t = 1005; t <= 1015; t += 0.1) phantom.points.push_back({t, -6.0, -6.0});
  tracks.push_back(phantom);
  const PeopleEval e = EvaluatePeople(log_, tracks, Layer(tracks), {}, {});
  EXPECT_DOUBLE_EQ(e.tracks_per_person(), 3.0);
  EXPECT_EQ(e.mot.identity_switches, 1);
  EXPECT_GT(e.mot.false_positives, 15);  // the phantom, every 0.5 s frame of its 10 s
  EXPECT_LT(e.identity.idf1(), 0.6);
  EXPECT_LT(e.precision(), 0.7);  // a third of the person-seconds are the phantom's
  EXPECT_GT(e.ratio(), 1.2);
}

TEST_F(PeopleEvalTest, ATrackOnTheHiddenPersonIsNeitherRightNorWrong) {
  maps::Track hidden{"h", {}};
  // From 1000.5: at 1000.0 the simulator has not placed person 2 yet (its first sample is 1000.3).
  for (double t = 1000.5; t <= 1020; t += 0.1) hidden.points.push_back({t, 8.0, 0.1});
  const std::vector<maps::Track> tracks = {WalkerTrack("a", 1000.1, 1020.1), hidden};
  const PeopleEval e = EvaluatePeople(log_, tracks, Layer(tracks), {}, {});
  EXPECT_EQ(e.mot.false_positives, 0);
  EXPECT_GT(e.identity.idf1(), 0.95);
  // Nor does it count as a second track of the one person in sight.
  EXPECT_EQ(e.tracks, 1);
  EXPECT_EQ(e.tracks_out_of_sight, 1);
  EXPECT_DOUBLE_EQ(e.tracks_per_person(), 1.0);
}

TEST_F(PeopleEvalTest, CountsSightingsWithSomeoneInFront) {
  // Person 3 stands at (0, 4): the walker crosses the robot's line of sight to them while within
  // 0.2 m of x = 0 (0.3 m/s: about 1.3 s of the 20).
  {
    std::ofstream people(dir_.path() / "truth" / "people.csv", std::ios::app);
    for (int k = 0; k <= 40; ++k) people << "3," << 1000 + 0.5 * k + 0.2 << ",0,4,\n";
  }
  const std::vector<maps::Track> tracks = {WalkerTrack("a", 1000.1, 1020.1)};
  const PeopleEval e = EvaluatePeople(log_, tracks, Layer(tracks), {}, {});
  EXPECT_GE(e.sightings, 75);  // the walker's and person 3's, every 0.5 s
  EXPECT_GE(e.sightings_behind_people, 2);
  EXPECT_LE(e.sightings_behind_people, 3);
  EXPECT_NEAR(e.behind_people_share(), 2.5 / 80, 0.02);
}

}  // namespace
}  // namespace cleanmap::sim
