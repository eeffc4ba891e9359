#include "perception/lidar/human_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tests/testing/vlp16_scene.h"

namespace cleanmap::perception {
namespace {

// People all round the sensor, 2-15 m away, some on the ring boundaries (5, 8, 11, 14 m), as
// thin as a person is deep: 24 bearings, 15 degrees apart, so eight stand on a sensor axis or
// close to it. The VLP-16's datasheet range accuracy (3 cm).
testing::SceneConfig PeopleAllRound(float sensor_height, unsigned seed) {
  testing::SceneConfig scene;
  scene.sensor_height = sensor_height;
  scene.seed = seed;
  scene.range_noise = 0.03f;
  scene.hall_half_x = scene.hall_half_y = 18.0f;
  const float ranges[] = {2.2f,  5.0f,  3.5f, 8.0f, 6.5f, 11.0f,
                          12.5f, 14.0f, 9.5f, 4.2f, 7.3f, 10.2f};
  for (int k = 0; k < 24; ++k) {
    const float bearing = static_cast<float>(k) * static_cast<float>(M_PI) / 12.0f;
    const float range = ranges[k % 12];
    const float radius = k % 3 == 0 ? 0.15f : (k % 3 == 1 ? 0.2f : 0.25f);
    const float height = k % 4 == 0 ? 1.2f : 1.6f + 0.05f * static_cast<float>(k % 5);  // children
    scene.people.push_back({range * std::cos(bearing), range * std::sin(bearing), radius, height});
  }
  return scene;
}

// How many of the scene's people have a candidate (a cluster that passed the volume filter)
// centred within 0.4 m of them, and how many candidates are on nobody.
std::pair<int, int> PeopleWithCandidates(const HumanDetector& detector,
                                         const testing::SceneConfig& scene,
                                         const LidarCloud& cloud) {
  std::set<size_t> found;
  int elsewhere = 0;
  for (const HumanCandidate& c : detector.Candidates(cloud, scene.sensor_height)) {
    bool on_someone = false;
    for (size_t k = 0; k < scene.people.size(); ++k) {
      if (std::hypot(c.centroid.x() - scene.people[k].x, c.centroid.y() - scene.people[k].y) <
          0.4f) {
        found.insert(k);
        on_someone = true;
      }
    }
    elsewhere += on_someone ? 0 : 1;
  }
  return {static_cast<int>(found.size()), elsewhere};
}

HumanDetectorConfig Reference() {
  HumanDetectorConfig config;
  config.ground.model = GroundModel::kPassThrough;
  config.clustering.join_across_rings = false;
  config.volume.frame = VolumeFrame::kSensorAxes;
  config.volume.split_tolerance = 0.0f;
  return config;
}

TEST(HumanDetectorTest, EveryVisiblePersonIsACandidateAtEveryBearingAndMountHeight) {
  const HumanDetector detector{HumanDetectorConfig{}};
  for (const float height : {0.6f, 0.8f, 1.1f}) {
    for (const unsigned seed : {1u, 2u}) {
      const testing::SceneConfig scene = PeopleAllRound(height, seed);
      const auto [found, elsewhere] =
          PeopleWithCandidates(detector, scene, testing::RenderVlp16(scene));
      EXPECT_GE(found, 23) << "of 24, lidar at " << height << " m, seed " << seed;
      EXPECT_EQ(elsewhere, 0) << "lidar at " << height << " m, seed " << seed;
    }
  }
}

// The reference at the paper's own mount height: its pass-through sits on the floor and its box
// is measured along the sensor's axes, and it misses people this scene places everywhere.
TEST(HumanDetectorTest, TheReferenceMissesPeopleAtAPaperHeightMount) {
  const HumanDetector reference{Reference()};
  const testing::SceneConfig scene = PeopleAllRound(0.8f, 1);
  const auto [found, elsewhere] =
      PeopleWithCandidates(reference, scene, testing::RenderVlp16(scene));
  EXPECT_LE(found, 20) << "of 24";
  (void)elsewhere;
}

// A person standing on a ring boundary (its visible surface straddling it) is cut in two by
// per-ring clustering; joined, each is one cluster.
TEST(HumanDetectorTest, PeopleOnRingBoundariesAreOneCandidate) {
  testing::SceneConfig scene;
  scene.hall_half_x = scene.hall_half_y = 18.0f;
  for (const float boundary : {5.0f, 8.0f, 11.0f, 14.0f}) {
    const float r = boundary + 0.15f;  // the centre: the surface facing the sensor is 0.25 m nearer
    for (const float bearing : {0.4f, 2.0f, 3.6f, 5.2f}) {
      const float a = bearing + boundary;  // other bearings on each boundary
      scene.people.push_back({r * std::cos(a), r * std::sin(a), 0.25f, 1.75f});
    }
  }
  const LidarCloud cloud = testing::RenderVlp16(scene);
  HumanDetectorConfig split;
  split.clustering.join_across_rings = false;
  auto pieces_per_person = [&](const HumanDetectorConfig& config) {
    std::vector<int> pieces(scene.people.size(), 0);
    const ClusterIndices above =
        PointsAboveGround(cloud, scene.sensor_height, -0.8f, 2.0f, config.ground);
    for (const ClusterIndices& c : ClusterInRings(cloud, above, config.clustering)) {
      const Eigen::Vector3f centre = Centroid(cloud, c);
      for (size_t k = 0; k < scene.people.size(); ++k) {
        if (std::hypot(centre.x() - scene.people[k].x, centre.y() - scene.people[k].y) < 0.45f) {
          ++pieces[k];
        }
      }
    }
    return pieces;
  };
  const std::vector<int> joined = pieces_per_person(HumanDetectorConfig{});
  for (size_t k = 0; k < joined.size(); ++k) EXPECT_EQ(joined[k], 1) << "person " << k;
  const std::vector<int> apart = pieces_per_person(split);
  EXPECT_GE(std::count(apart.begin(), apart.end(), 2), 8);
}

}  // namespace
}  // namespace cleanmap::perception
