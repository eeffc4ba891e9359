// The tracker on real pedestrian trajectories (UCY zara01, ETH seq_eth): detections are the
// annotated positions with 5 cm noise, 10 % misses and clutter; CLEAR-MOT against the annotation.
//
// Why the MOTA floor of 0.7: a track starts only after seq_size = 2 detections, so each of the
// 148 (360) people is missed in about their first frame or two (3-8 % of the 5,024 (8,908)
// instances; ETH's people are seen for fewer frames each); a detection miss (10 %) leaves a
// coasting track that is not reported in that frame, which alone costs up to 10 %; clutter rarely
// forms two detections within 1 s in one place; groups walking shoulder to shoulder cost some
// identity switches. Measured: 0.81-0.82 on zara01 and 0.76-0.79 on ETH across the three
// filters and two associations, so 0.7 fails only on a real regression.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "missionlog/mission_files.h"
#include "perception/tracking/clear_mot.h"
#include "perception/tracking/identity_score.h"
#include "perception/tracking/people_tracker.h"
#include "perception/tracking/track_stitching.h"
#include "server/cli.h"
#include "tests/testing/simulated_detections.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

perception::ClearMot TrackAndScore(const testing::SimulatedSequence& seq,
                                   perception::FilterKind filter,
                                   perception::Association association) {
  perception::TrackerConfig config;
  config.filter = filter;
  config.detectors[0].noise_std = {0.05, 0.05};
  config.detectors[0].seq_size = 2;
  config.detectors[0].seq_time = 1.0;
  config.detectors[0].association = association;
  perception::PeopleTracker tracker(config);
  perception::MotFrames hypotheses;
  for (const auto& [t, z] : seq.detections) {
    tracker.Process("default", t, z);
    auto& frame = hypotheses[t];
    for (const auto& track : tracker.live_tracks()) {
      if (track.last_update == t) frame.push_back({track.id, track.state(0), track.state(2)});
    }
  }
  return perception::ScoreClearMot(seq.truth, hypotheses, 0.5);
}

// The trajectories as the map keeps them: every track's whole history once the sequence is over
// (its confirming detections too), pieces stitched, each read at the annotation's frames and
// interpolated across the frames it coasted through.
perception::MotFrames StoredTrajectories(const testing::SimulatedSequence& seq) {
  perception::TrackerConfig config;
  config.detectors[0].noise_std = {0.05, 0.05};
  config.detectors[0].seq_size = 2;
  config.detectors[0].seq_time = 1.0;
  config.detectors[0].association = perception::Association::kNnJpda;
  perception::PeopleTracker tracker(config);
  for (const auto& [t, z] : seq.detections) tracker.Process("default", t, z);
  perception::MotFrames hypotheses;
  for (const auto& track :
       perception::StitchTracks(tracker.TakeFinished(true), perception::StitchingConfig{})) {
    const auto& p = track.points;
    for (const auto& [t, objects] : seq.truth) {
      const auto b =
          std::lower_bound(p.begin(), p.end(), t, [](const auto& q, double v) { return q.t < v; });
      if (b == p.end() || (b->t > t && (b == p.begin() || b->t - (b - 1)->t > 2.0))) continue;
      const auto a = b->t > t ? b - 1 : b;
      const double f = b->t > a->t ? (t - a->t) / (b->t - a->t) : 0.0;
      hypotheses[t].push_back({track.id, a->x + f * (b->x - a->x), a->y + f * (b->y - a->y)});
    }
  }
  return hypotheses;
}

struct Sequence {
  const char* name;
  const char* obsmat;
  double seconds_per_frame;
};

class TrackingMotaTest : public ::testing::TestWithParam<Sequence> {};

TEST_P(TrackingMotaTest, RealTrajectoriesAreTrackedWell) {
  const auto tracks = missionlog::ReadObsmat(GetParam().obsmat, 0.0, GetParam().seconds_per_frame);
  const auto seq = testing::SimulateDetections(tracks, testing::DetectionNoise{});
  for (auto filter : {perception::FilterKind::kUkf, perception::FilterKind::kEkf,
                      perception::FilterKind::kParticle}) {
    for (auto association :
         {perception::Association::kNearestNeighbour, perception::Association::kNnJpda}) {
      const auto score = TrackAndScore(seq, filter, association);
      RecordProperty(std::string(GetParam().name) + "_mota_" + std::to_string(int(filter)) +
                         std::to_string(int(association)),
                     std::to_string(score.mota()));
      EXPECT_GT(score.mota(), 0.7)
          << "filter " << int(filter) << " association " << int(association) << ": misses "
          << score.misses << " fp " << score.false_positives << " switches "
          << score.identity_switches;
      EXPECT_LT(score.motp(), 0.1);
    }
  }
}

// The map's trajectories keep people whole: on zara01 MOTA 0.949 and IDF1 0.905 (live output
// above: 0.81-0.82 MOTA), on ETH 0.926 and 0.885. Without stitching IDF1 is 0.869 and 0.850;
// stitching up to 8 s without the ambiguity test joins people in groups (zara01 IDF1 0.796).
TEST_P(TrackingMotaTest, StoredTrajectoriesKeepPeopleWhole) {
  const auto tracks = missionlog::ReadObsmat(GetParam().obsmat, 0.0, GetParam().seconds_per_frame);
  const auto seq = testing::SimulateDetections(tracks, testing::DetectionNoise{});
  const perception::MotFrames stored = StoredTrajectories(seq);
  const auto mot = perception::ScoreClearMot(seq.truth, stored, 0.5);
  const auto identity = perception::ScoreIdentities(seq.truth, stored, 0.5);
  RecordProperty(std::string(GetParam().name) + "_stored_mota", std::to_string(mot.mota()));
  RecordProperty(std::string(GetParam().name) + "_stored_idf1", std::to_string(identity.idf1()));
  EXPECT_GE(mot.mota(), 0.9) << "switches " << mot.identity_switches << " misses " << mot.misses
                             << " fp " << mot.false_positives;
  EXPECT_GE(identity.idf1(), 0.8);
}

void PrintTo(const Sequence& s, std::ostream* os) { *os << s.name; }

// `cleanmap track` and `cleanmap eval-tracks` through CSV files, as an integrator would use them.
TEST(TrackingCliTest, TrackAndEvaluateFromCsvFiles) {
  testing::TempDir dir("tracking_cli");
  const auto tracks =
      missionlog::ReadObsmat("../shared/data/trajectories/ucy/zara01/obsmat.txt", 0.0, 1.0 / 25.0);
  const auto seq = testing::SimulateDetections(tracks, testing::DetectionNoise{});
  {
    std::ofstream gt(dir.File("gt.csv")), det(dir.File("det.csv"));
    gt.precision(12);
    det.precision(12);
    gt << "track_id,t,x,y\n";
    for (const auto& [t, objects] : seq.truth) {
      for (const auto& o : objects) gt << o.id << "," << t << "," << o.x << "," << o.y << "\n";
    }
    det << "t,detector,x,y\n";
    for (const auto& [t, z] : seq.detections) {
      for (const auto& p : z) det << t << ",lidar," << p.x() << "," << p.y() << "\n";
    }
  }
  std::ostringstream out, err;
  ASSERT_EQ(server::RunCli({"track", "--detections", dir.File("det.csv"), "--out",
                            dir.File("tracks.csv"), "--noise", "0.05", "--seq-size", "2"},
                           out, err),
            0)
      << err.str();
  out.str("");
  ASSERT_EQ(server::RunCli(
                {"eval-tracks", "--gt", dir.File("gt.csv"), "--tracks", dir.File("tracks.csv")},
                out, err),
            0)
      << err.str();
  const auto score = nlohmann::json::parse(out.str());
  EXPECT_GT(score["mota"].get<double>(), 0.7) << out.str();
  EXPECT_EQ(score["ground_truth"], 5024);
  EXPECT_EQ(
      server::RunCli({"track", "--detections", dir.File("gt.csv"), "--out", dir.File("x.csv")}, out,
                     err),
      2);  // no detector column
}

INSTANTIATE_TEST_SUITE_P(
    RealData, TrackingMotaTest,
    ::testing::Values(
        Sequence{"zara01", "../shared/data/trajectories/ucy/zara01/obsmat.txt", 1.0 / 25.0},
        Sequence{"eth", "../shared/data/trajectories/eth/seq_eth/obsmat.txt", 1.0 / 15.0}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace cleanmap
