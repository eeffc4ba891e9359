#include "sim/lidar_sim.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <set>

#include "geometry/frames.h"
#include "maps/static_map.h"
#include "perception/lidar/background.h"
#include "perception/lidar/human_detector.h"
#include "sim/ray_cast.h"

namespace cleanmap::sim {
namespace {

TEST(LidarSimTest, SeesAPersonAndTheWallsFromTheSensorPose) {
  World world;
  world.boxes.push_back({{9.8, -20, 0}, {10.2, 20, 3}, 90.0f, true});  // a wall at x = 10
  world.people.push_back({1, 5.0, 2.0, 0.25, 1.75});
  geometry::Extrinsics mount;
  mount.translation = {0.0, 0.0, 1.2};
  const geometry::Pose2D pose{1.0, 2.0, 0.0};  // robot at (1, 2) facing +x
  const auto cloud = RenderVlp16(world, geometry::MapFromSensor(pose, mount), {}, 1);
  EXPECT_GT(cloud.size(), 15000u);  // beams above the walls see nothing (no ceiling)
  int person = 0, wall = 0;
  for (const auto& p : cloud) {
    // Straight ahead the person 4 m away (front surface 3.75 m); beside them the wall, 8.8 m.
    if (p.z > -1.0 && p.z < 0.4) {
      person += std::abs(p.y) < 0.2 && std::abs(p.x - 3.75) < 0.1;
      wall += p.y > 1.0 && p.y < 2.0 && std::abs(p.x - 8.8) < 0.1;
    }
  }
  EXPECT_GT(person, 10);
  EXPECT_GT(wall, 0);
  // The floor lies 1.2 m below the sensor.
  int floor = 0;
  for (const auto& p : cloud) floor += std::abs(p.z + 1.2f) < 0.05f;
  EXPECT_GT(floor, 5000);
}

// What the shipped FLOBOT model, trained on real people, makes of simulated ones: the share of
// people alone in an empty hall, 2.5-12 m from a lidar at 0.8 m, whose cluster it calls a person.
// (What makes the difference is mostly the spread of the returns' intensity, which the model's 25
// histogram bins and intensity statistics weigh: returns of 25 +- 5 uniformly, as the simulator
// once drew every person, are recognised about half the time at these ranges.)
double ShareRecognised(bool bodies) {
  const perception::HumanDetector detector{perception::HumanDetectorConfig{}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int recognised = 0, people = 0;
  for (int k = 0; k < 40; ++k) {
    const double r = 2.5 + 9.5 * unit(rng), bearing = 2 * M_PI * unit(rng);
    const double x = r * std::cos(bearing), y = r * std::sin(bearing);
    BodyPose pose;
    pose.heading = 2 * M_PI * unit(rng);
    pose.swing = 0.3 * std::sin(2 * M_PI * unit(rng));
    WorldPerson body =
        PersonWithBody(1, x, y, 0.17 + 0.08 * unit(rng), 1.55 + 0.35 * unit(rng), pose);
    body.torso_reflectivity = static_cast<float>(5 + 75 * unit(rng));
    body.legs_reflectivity = static_cast<float>(5 + 45 * unit(rng));
    body.arms_reflectivity = static_cast<float>(30 + 20 * unit(rng));
    body.head_reflectivity = static_cast<float>(10 + 30 * unit(rng));
    World world;
    world.people.push_back(bodies ? body : WorldPerson{1, x, y, 0.22, body.height});
    Eigen::Isometry3d lidar = Eigen::Isometry3d::Identity();
    lidar.translation() = Eigen::Vector3d(0, 0, 0.8);
    ++people;
    for (const auto& c : detector.Candidates(RenderVlp16(world, lidar, {}, k), 0.8f)) {
      if (std::hypot(c.centroid.x() - x, c.centroid.y() - y) < 0.5 && c.is_person) {
        ++recognised;
        break;
      }
    }
  }
  return static_cast<double>(recognised) / people;
}

TEST(LidarSimTest, TheShippedModelRecognisesSimulatedBodies) {
  EXPECT_GE(ShareRecognised(true), 0.9);
  EXPECT_GE(ShareRecognised(false), 0.7);  // plain cylinders of one cloth, most of the time
}

// A VLP-16 frame of `world` from a sensor at the origin, `height` above the floor, with 3 cm of
// range noise.
perception::LidarCloud NoisyScan(const World& world, double height, unsigned seed) {
  Eigen::Isometry3d map_from_sensor = Eigen::Isometry3d::Identity();
  map_from_sensor.translation() = Eigen::Vector3d(0, 0, height);
  Vlp16Config vlp16;
  vlp16.range_noise_m = 0.03;
  return RenderVlp16(world, map_from_sensor, vlp16, seed);
}

// How many of the world's people have a candidate (a cluster that passed the volume filter)
// centred within 0.4 m of them, and how many candidates are on nobody.
std::pair<int, int> Candidates(const World& world, const perception::LidarCloud& cloud,
                               double height, const perception::HumanDetectorConfig& config) {
  std::set<size_t> found;
  int elsewhere = 0;
  for (const perception::ClusterIndices& c :
       perception::VolumeFilteredClusters(cloud, static_cast<float>(height), config)) {
    const Eigen::Vector3f centre = perception::Centroid(cloud, c);
    bool on_someone = false;
    for (size_t k = 0; k < world.people.size(); ++k) {
      if (std::hypot(centre.x() - world.people[k].x, centre.y() - world.people[k].y) < 0.4) {
        found.insert(k);
        on_someone = true;
      }
    }
    elsewhere += on_someone ? 0 : 1;
  }
  return {static_cast<int>(found.size()), elsewhere};
}

// People standing at counters (a chest freezer, a check-in desk: 0.95 m high, 1.2 x 0.6 m) all
// round the sensor, 3-13 m away, at every heading, touching them: from above nothing parts
// them from the counter; only their upper bodies rising over it do.
World PeopleAtCounters() {
  World world;
  const double ranges[] = {3.0, 5.5, 7.5, 9.5, 11.0, 13.0};
  for (int k = 0; k < 12; ++k) {
    const double bearing = k * M_PI / 6.0 + 0.1, range = ranges[k % 6];
    const double heading = k * 2.4;  // all round, in no order
    const Eigen::Vector2d at(range * std::cos(bearing), range * std::sin(bearing));
    BodyPose pose;
    pose.heading = heading;
    world.people.push_back(PersonWithBody(k + 1, at.x(), at.y(), 0.21, 1.72, pose));
    const Eigen::Vector2d c = at + 0.4 * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    WorldBox counter{
        {c.x() - 0.3, c.y() - 0.6, 0.0}, {c.x() + 0.3, c.y() + 0.6, 0.95}, 60.0f, false};
    counter.yaw = heading;
    world.boxes.push_back(counter);
  }
  return world;
}

TEST(LidarSimTest, PeopleAtCountersAreCutOutOfThem) {
  const double height = 0.8;
  const World world = PeopleAtCounters();
  const perception::LidarCloud cloud = NoisyScan(world, height, 3);
  auto people_found = [&](const perception::HumanDetectorConfig& config) {
    return Candidates(world, cloud, height, config).first;
  };
  perception::HumanDetectorConfig from_above_only;
  from_above_only.volume.upper_body_height = 0.0f;
  EXPECT_GE(people_found(perception::HumanDetectorConfig{}), 10) << "of 12";
  EXPECT_LE(people_found(from_above_only), 4) << "of 12";
}

// A supermarket aisle: 17 m shelves 1.8 m high on both sides, their faces 1.5 m from the sensor's
// line, and shoppers looking at them a short step (0.2 m) from the face, 4-14 m away along the
// aisle and across its end. Glued to a shelf by the rings' tolerance, each is part of a cluster
// many metres wide.
World ShoppersAtShelves() {
  World world;
  world.boxes.push_back({{-1.0, 1.5, 0.0}, {16.0, 2.5, 1.8}, 70.0f, true});
  world.boxes.push_back({{-1.0, -2.5, 0.0}, {16.0, -1.5, 1.8}, 70.0f, true});
  world.boxes.push_back({{-12.0, 7.0, 0.0}, {-4.0, 8.0, 1.8}, 70.0f, true});  // across the end
  int id = 0;
  for (const double x : {4.0, 6.0, 8.0, 10.0, 12.0, 14.0}) {
    const double side = id % 2 == 0 ? 1.0 : -1.0;
    BodyPose pose;
    pose.heading = side * M_PI / 2;  // facing the shelf
    world.people.push_back(PersonWithBody(++id, x, side * (1.5 - 0.2 - 0.21), 0.21, 1.72, pose));
  }
  for (const double x : {-10.0, -8.0, -6.0}) {
    BodyPose pose;
    pose.heading = M_PI / 2;
    world.people.push_back(PersonWithBody(++id, x, 7.0 - 0.2 - 0.21, 0.21, 1.72, pose));
  }
  return world;
}

TEST(LidarSimTest, ShoppersAtLongShelvesAreCandidatesAndTheShelvesAreNot) {
  const double height = 0.8;
  const World world = ShoppersAtShelves();
  const perception::LidarCloud cloud = NoisyScan(world, height, 5);
  auto candidates = [&](const perception::HumanDetectorConfig& config) {
    return Candidates(world, cloud, height, config);
  };
  perception::HumanDetectorConfig glued;  // as before: clusters over 3 m are never split
  glued.volume.min_standoff = 0.0f;
  const auto [found, elsewhere] = candidates(perception::HumanDetectorConfig{});
  const auto [found_glued, elsewhere_glued] = candidates(glued);
  std::cout << "shoppers at shelves: " << found << " of " << world.people.size() << " candidates ("
            << found_glued << " without splitting wide clusters), " << elsewhere << " on nobody ("
            << elsewhere_glued << ")\n";
  EXPECT_GE(found, 6);
  EXPECT_GT(found, found_glued);
  EXPECT_LE(elsewhere, elsewhere_glued + 1);
}

// Twelve pairs 0.5 m apart centre to centre, side by side, all round the sensor at `ranges`
// (each used twice), the pair k facing k * heading_step: the one on the left `left_tall`, the
// other tall(k).
World PairsAround(const std::array<double, 6>& ranges, double bearing_offset, double heading_step,
                  double left_tall, const std::function<double(int)>& tall) {
  World world;
  int id = 0;
  for (int k = 0; k < 12; ++k) {
    const double bearing = k * M_PI / 6.0 + bearing_offset, range = ranges[k % 6];
    const double heading = k * heading_step;
    const Eigen::Vector2d centre(range * std::cos(bearing), range * std::sin(bearing));
    const Eigen::Vector2d side(-std::sin(heading), std::cos(heading));  // left of the heading
    for (const double s : {-0.25, 0.25}) {
      BodyPose pose;
      pose.heading = heading;
      const Eigen::Vector2d at = centre + s * side;
      world.people.push_back(
          PersonWithBody(++id, at.x(), at.y(), 0.21, s < 0 ? left_tall : tall(k), pose));
    }
  }
  return world;
}

// Pairs standing shoulder to shoulder (a couple at a shelf end, two talking side by side), 3-12
// m away, facing all ways: from above and at the shoulders nothing parts them; their heads stand
// apart.
World PairsSideBySide() {
  return PairsAround({3.0, 5.0, 7.0, 9.0, 10.5, 12.0}, 0.2, 2.1, 1.72, [](int) { return 1.62; });
}

TEST(LidarSimTest, PeopleSideBySideAreTwoCandidates) {
  const double height = 0.8;
  const World world = PairsSideBySide();
  const perception::LidarCloud cloud = NoisyScan(world, height, 4);
  perception::HumanDetectorConfig shoulders_only;  // the upper bodies looked for at 1.1 m alone
  shoulders_only.volume.upper_body_highest = 0.0f;
  shoulders_only.volume.min_body_separation = 0.0f;
  const auto [found, elsewhere] = Candidates(world, cloud, height, {});
  const auto [found_before, elsewhere_before] = Candidates(world, cloud, height, shoulders_only);
  std::cout << "pairs side by side: " << found << " of " << world.people.size() << " candidates ("
            << found_before << " without the upper-body split), " << elsewhere << " on nobody\n";
  // Measured 16: 12 parted by heads alone, 8 by neither.
  EXPECT_GE(found, 12);
  EXPECT_GT(found, found_before);
  EXPECT_LE(elsewhere, 1);
}

// Pairs where only one head rises over the other: a 1.8 m adult beside someone 1.35-1.45 m
// tall (a teenager, a short adult), 2-10 m away at every bearing and heading. Near the sensor
// the highest beam passes over both heads.
World PairsWithOneHeadAbove() {
  return PairsAround({2.0, 3.0, 4.5, 6.0, 8.0, 10.0}, 0.4, 1.7, 1.8,
                     [](int k) { return 1.35 + 0.01 * (k % 11); });
}

TEST(LidarSimTest, PairsWithOneHeadAboveTheOtherAreTwoCandidates) {
  const double height = 0.8;
  const World world = PairsWithOneHeadAbove();
  const perception::LidarCloud cloud = NoisyScan(world, height, 6);
  perception::HumanDetectorConfig heads_only;  // parted only where two heads come apart
  heads_only.volume.min_body_separation = 0.0f;
  const auto [found, elsewhere] = Candidates(world, cloud, height, {});
  const auto [found_before, elsewhere_before] = Candidates(world, cloud, height, heads_only);
  std::cout << "pairs with one head above: " << found << " of " << world.people.size()
            << " candidates (" << found_before << " parted by heads alone), " << elsewhere
            << " on nobody (" << elsewhere_before << ")\n";
  // Measured 21 (17 by heads alone).
  EXPECT_GE(found, 20);
  EXPECT_GT(found, found_before);
  EXPECT_LE(elsewhere, elsewhere_before);
}

// A supermarket's cross aisle: rows of shelves 12 m long and 1 m wide either side of it, 2 m
// aisles between them, their ends on the cross aisle; the sensor in it. Beside eight of the ends
// stands a shopper in line with the end's face, a hand's breadth from the shelf's side, 3-9 m
// away: the rings' tolerance glues them to the face, and no cut from above or along the face
// parts them.
World ShoppersBesideShelfEnds(bool with_people) {
  World world;
  int id = 0;
  for (const double x : {-9.0, -6.0, -3.0, 3.0, 6.0, 9.0}) {
    for (const double side : {1.0, -1.0}) {
      const double y0 = side * 1.5, y1 = side * 13.5;
      world.boxes.push_back(
          {{x - 0.5, std::min(y0, y1), 0.0}, {x + 0.5, std::max(y0, y1), 1.8}, 70.0f, true});
      if (!with_people || (id % 3 == 2 && id < 12)) {
        ++id;
        continue;
      }
      const double beside = (id % 2 == 0 ? 1.0 : -1.0) * (0.5 + 0.1 + 0.21);
      BodyPose pose;
      pose.heading = side > 0 ? -M_PI / 2 : M_PI / 2;  // facing the cross aisle
      world.people.push_back(PersonWithBody(++id, x + beside, side * 1.55, 0.21, 1.7, pose));
    }
  }
  return world;
}

// The site's structure as a robot mapped it before, without anyone there: along the cross aisle
// and into the aisles.
maps::StructureGrid MappedShelves(const World& empty, double height) {
  std::vector<Eigen::Vector3d> stops;
  for (double x = -10.0; x <= 10.0; x += 2.0) stops.emplace_back(x, 0.0, height);
  for (const double x : {-7.5, -4.5, 4.5, 7.5}) {
    for (const double y : {-6.0, 6.0}) stops.emplace_back(x, y, height);
  }
  maps::OccupancyBuilder builder{maps::StaticMapConfig{}};
  for (size_t k = 0; k < stops.size(); ++k) {
    Eigen::Isometry3d map_from_sensor = Eigen::Isometry3d::Identity();
    map_from_sensor.translation() = stops[k];
    std::vector<Eigen::Vector3f> points;
    for (const auto& p : RenderVlp16(empty, map_from_sensor, {}, static_cast<unsigned>(20 + k))) {
      points.push_back((map_from_sensor * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>());
    }
    builder.AddScan(points, stops[k]);
  }
  return builder.Structure(1.2, 1.0);
}

TEST(LidarSimTest, ShoppersBesideShelfEndsAreCandidatesOnceTheShelvesAreMapped) {
  const double height = 0.8;
  const maps::StructureGrid structure = MappedShelves(ShoppersBesideShelfEnds(false), height);
  const World world = ShoppersBesideShelfEnds(true);
  const perception::LidarCloud cloud = NoisyScan(world, height, 6);
  Eigen::Isometry3d map_from_sensor = Eigen::Isometry3d::Identity();
  map_from_sensor.translation() = Eigen::Vector3d(0, 0, height);
  const perception::LidarCloud off_structure = perception::WithoutStructure(
      cloud, map_from_sensor, [&](double x, double y) { return structure.Near(x, y, 0.1); });
  const auto [found, elsewhere] = Candidates(world, off_structure, height, {});
  const auto [found_glued, elsewhere_glued] = Candidates(world, cloud, height, {});
  std::cout << "shoppers beside shelf ends: " << found << " of " << world.people.size()
            << " candidates off the mapped structure (" << found_glued << " among every return), "
            << elsewhere << " on nobody (" << elsewhere_glued << ")\n";
  // Measured 8 of 8 and 1 on nobody (4 and 6 among every return).
  EXPECT_GE(found, 7);
  EXPECT_GT(found, found_glued);
  EXPECT_LT(elsewhere, elsewhere_glued);
}

}  // namespace
}  // namespace cleanmap::sim
