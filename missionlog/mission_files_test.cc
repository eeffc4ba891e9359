#include "missionlog/mission_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "common/errors.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::missionlog {
namespace {

class MissionFilesTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const auto path = dir_.File(name);
    std::ofstream(path) << text;
    return path;
  }
  testing::TempDir dir_{"files_test"};
};

TEST_F(MissionFilesTest, ReadsTheThreeImportFormats) {
  const auto tracks =
      ReadTracksCsv(Write("t.csv", "track_id,t,x,y\n7,10,1,2\n8,10,0,0\n7,10.4,1.2,2\n"));
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, "7");
  EXPECT_EQ(tracks[0].points.size(), 2u);
  const auto poses = ReadPosesCsv(Write("p.csv", "t,x,y,yaw\n2026-12-07T10:00:00+01:00,1,2,0.5\n"));
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses[0].t, 1796634000.0);
  const auto dirt = ReadDirtCsv(Write("d.csv", "t,x,y,score,dirty\n1,0,0,3.5,true\n2,0,0,1,0\n"));
  ASSERT_EQ(dirt.size(), 2u);
  EXPECT_TRUE(dirt[0].dirty);
  EXPECT_FALSE(dirt[1].dirty);
  EXPECT_THROW(ReadDirtCsv(Write("bad.csv", "t,x,y,score,dirty\n1,0,0,3.5,maybe\n")), InvalidInput);
  // An optional samples column weighs each observation; without it each counts once.
  EXPECT_EQ(dirt[0].samples, 1);
  const auto weighed =
      ReadDirtCsv(Write("w.csv", "t,x,y,score,dirty,samples\n1,0,0,3.5,true,640\n"));
  ASSERT_EQ(weighed.size(), 1u);
  EXPECT_EQ(weighed[0].samples, 640);
  EXPECT_THROW(ReadDirtCsv(Write("w2.csv", "t,x,y,score,dirty,samples\n1,0,0,3.5,true,-2\n")),
               InvalidInput);
  EXPECT_THROW(ReadTracksCsv(dir_.File("missing.csv")), InvalidInput);
}

TEST_F(MissionFilesTest, ReadsRealEthObsmat) {
  const auto tracks =
      ReadObsmat("../shared/data/trajectories/eth/seq_eth/obsmat.txt", 1000.0, 1.0 / 15.0);
  size_t points = 0;
  for (const auto& t : tracks) points += t.points.size();
  EXPECT_EQ(tracks.size(), 360u);  // the dataset README: 360 people, 8,908 rows
  EXPECT_EQ(points, 8908u);
  // Annotations are 6 video frames = 0.4 s apart.
  EXPECT_NEAR(tracks[0].points[1].t - tracks[0].points[0].t, 0.4, 1e-9);
  EXPECT_THROW(ReadObsmat(Write("o.txt", "1 2 3\n"), 0, 1), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::missionlog
