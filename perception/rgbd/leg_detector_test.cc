#include "perception/rgbd/leg_detector.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>
#include <set>

namespace cleanmap::perception {
namespace {

// A camera 0.55 m above a flat floor, looking along it (optical frame: the floor is y = 0.55).
constexpr double kCameraHeight = 0.55;

struct Rgb {
  int r, g, b;
};

class Scene {
 public:
  explicit Scene(bool floor = true) {
    if (!floor) return;
    for (double x = -2.0; x <= 2.0; x += 0.01) {
      for (double z = 0.5; z <= 4.5; z += 0.01) Add(x, kCameraHeight, z, {150, 140, 120});
    }
  }
  // A vertical cylinder standing on the floor at (x, z), with some colour noise.
  void Leg(double x, double z, Rgb colour, double radius = 0.06, double height = 0.8) {
    for (double h = 0.0; h <= height; h += 0.01) {
      for (double a = 0; a < 2 * M_PI; a += 0.1) {
        Add(x + radius * std::cos(a), kCameraHeight - h, z + radius * std::sin(a), Noisy(colour));
      }
    }
  }
  // A line of points from x0 to x1 at height h: the mixed pixels a depth camera leaves across
  // the gap between two things close together.
  void Bridge(double x0, double x1, double z, double h, Rgb colour) {
    for (double x = x0; x <= x1; x += 0.005) Add(x, kCameraHeight - h, z, colour);
  }
  // An axis-aligned box standing on the floor.
  void Box(double x, double z, double width, double depth, double height, Rgb colour) {
    for (double h = 0.0; h <= height; h += 0.01) {
      for (double u = -width / 2; u <= width / 2; u += 0.01) {
        for (double w : {-depth / 2, depth / 2}) Add(x + u, kCameraHeight - h, z + w, colour);
      }
    }
  }
  const std::vector<ColouredPoint>& points() const { return points_; }

 private:
  void Add(double x, double y, double z, Rgb c) {
    points_.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z),
                       static_cast<uint8_t>(c.r), static_cast<uint8_t>(c.g),
                       static_cast<uint8_t>(c.b)});
  }
  Rgb Noisy(Rgb c) {
    std::uniform_int_distribution<int> d(-12, 12);
    auto clamp = [](int v) { return std::clamp(v, 0, 255); };
    return {clamp(c.r + d(rng_)), clamp(c.g + d(rng_)), clamp(c.b + d(rng_))};
  }
  std::vector<ColouredPoint> points_;
  std::mt19937 rng_{5};
};

constexpr Rgb kJeans{40, 60, 140}, kRed{200, 30, 30};

TEST(RgbdLegsTest, EveryColourFallsInABinWhiteAndBlackIncluded) {
  EXPECT_EQ(ColourBin(0, 0, 0), 0);
  EXPECT_EQ(ColourBin(255, 255, 255), kColourBins - 1);
  std::set<int> used;
  for (int r = 0; r < 256; r += 5) {
    for (int g = 0; g < 256; g += 5) {
      for (int b = 0; b < 256; b += 5) {
        const int bin =
            ColourBin(static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(b));
        ASSERT_GE(bin, 0);
        ASSERT_LT(bin, kColourBins);
        used.insert(bin);
      }
    }
  }
  EXPECT_EQ(used.size(), static_cast<size_t>(kColourBins));
  // Shared between levels, a colour's weights sum to one, inside the histogram.
  for (const Rgb c : {Rgb{255, 255, 255}, Rgb{0, 0, 0}, Rgb{200, 30, 130}, Rgb{128, 255, 1}}) {
    ColourHistogram h{};
    AddColour(h, static_cast<uint8_t>(c.r), static_cast<uint8_t>(c.g), static_cast<uint8_t>(c.b));
    double sum = 0;
    for (const float w : h) sum += w;
    EXPECT_NEAR(sum, 1.0, 1e-6);
  }
  ColourHistogram white{}, black{};
  AddColour(white, 255, 255, 255);
  AddColour(black, 0, 0, 0);
  EXPECT_FLOAT_EQ(white[kColourBins - 1], 1.0f);
  EXPECT_FLOAT_EQ(black[0], 1.0f);
  // Two shades of one colour on either side of a level still share bins.
  ColourHistogram light{}, shade{};
  AddColour(light, 40, 60, 135);
  AddColour(shade, 40, 60, 120);
  EXPECT_GT(HistogramSimilarity(light, shade), 0.9);
  // A white and a black leg are legs like any other: their histograms are full, not lost.
  Scene scene;
  scene.Leg(-0.1, 2.0, {255, 255, 255});
  scene.Leg(0.1, 2.0, {255, 255, 255});
  scene.Leg(1.0, 2.5, {0, 0, 0});
  scene.Leg(1.2, 2.5, {0, 0, 0});
  const RgbdLegs found = DetectRgbdLegs(scene.points(), RgbdLegConfig{});
  ASSERT_EQ(found.legs.size(), 4u);
  EXPECT_EQ(found.pairs.size(), 2u);
}

TEST(RgbdLegsTest, APairOfLegsIsFoundAndFurnitureIsNot) {
  Scene scene;
  scene.Leg(-0.1, 2.0, kJeans);
  scene.Leg(0.12, 2.05, kJeans);
  scene.Box(1.2, 3.0, 0.6, 0.4, 0.9, {120, 120, 120});    // a cabinet: too wide
  scene.Box(-1.0, 1.5, 0.3, 0.2, 0.12, {120, 120, 120});  // a shoebox: too low
  scene.Leg(-1.4, 3.5, kRed, 0.05, 0.25);                 // a bollard too short for a leg
  const RgbdLegs found = DetectRgbdLegs(scene.points(), RgbdLegConfig{});
  ASSERT_TRUE(found.floor);
  EXPECT_NEAR(found.floor->normal.dot(Eigen::Vector3d(0, -1, 0)), 1.0, 1e-3);
  EXPECT_NEAR(found.floor->offset, kCameraHeight, 0.02);
  EXPECT_GE(found.clusters, 5);
  ASSERT_EQ(found.legs.size(), 2u);
  for (const RgbdLeg& leg : found.legs) {  // what of it is in the band, 0.1 to 0.6 m
    EXPECT_LE(leg.foot_height, 0.12);
    EXPECT_NEAR(leg.height, 0.5, 0.03);
    EXPECT_NEAR(leg.width, 0.12, 0.04);
  }
  ASSERT_EQ(found.pairs.size(), 1u);
  const LegPair& pair = found.pairs[0];
  EXPECT_GE(pair.similarity, 0.95);
  EXPECT_NEAR(pair.position.x(), 0.01, 0.03);
  EXPECT_NEAR(pair.position.y(), kCameraHeight, 0.03);  // on the floor
  EXPECT_NEAR(pair.position.z(), 2.025, 0.03);
}

TEST(RgbdLegsTest, TwoLegsJoinedByMixedPixelsAreCutApart) {
  Scene scene;
  scene.Leg(-0.08, 2.0, kJeans);  // 4 cm apart, farther than the cluster tolerance...
  scene.Leg(0.08, 2.0, kJeans);
  scene.Bridge(-0.03, 0.03, 1.97, 0.3, kJeans);  // ...but one cluster through the bridge
  const RgbdLegs found = DetectRgbdLegs(scene.points(), RgbdLegConfig{});
  EXPECT_EQ(found.clusters, 1);
  ASSERT_EQ(found.legs.size(), 2u);
  ASSERT_EQ(found.pairs.size(), 1u);
  EXPECT_NEAR(found.pairs[0].position.x(), 0.0, 0.03);
  RgbdLegConfig whole;
  whole.split_gap_share = -1;  // never cut: one 0.28 m "leg", and nobody
  const RgbdLegs uncut = DetectRgbdLegs(scene.points(), whole);
  EXPECT_EQ(uncut.legs.size(), 1u);
  EXPECT_TRUE(uncut.pairs.empty());
}

TEST(RgbdLegsTest, LegsOfOtherColoursOrTooFarApartAreNotPaired) {
  Scene scene;
  scene.Leg(-0.1, 2.0, kJeans);
  scene.Leg(0.1, 2.0, kRed);    // beside it, but another colour
  scene.Leg(1.6, 2.0, kJeans);  // the same jeans, 1.7 m from the first
  const RgbdLegs found = DetectRgbdLegs(scene.points(), RgbdLegConfig{});
  ASSERT_EQ(found.legs.size(), 3u);
  EXPECT_TRUE(found.pairs.empty());
  RgbdLegConfig wide;
  wide.max_pair_distance = 2.0;
  const RgbdLegs paired = DetectRgbdLegs(scene.points(), wide);
  ASSERT_EQ(paired.pairs.size(), 1u);
  EXPECT_NEAR(paired.pairs[0].position.x(), 0.75, 0.03);
  // Two pieces of one post, one above the other (2 cm apart along the floor), are no pair of
  // legs; 15 cm apart they would be.
  const CameraFloor floor{{0, -1, 0}, kCameraHeight};
  auto piece = [](double x, double y, double z) {
    return RgbdLeg{{x, y, z}, 0.1, 0.4, 0.08, 100, {1.0f}};
  };
  EXPECT_TRUE(PairLegs({piece(0.5, 0.3, 2.5), piece(0.5, 0.0, 2.52)}, floor, {}).empty());
  EXPECT_EQ(PairLegs({piece(0.5, 0.3, 2.5), piece(0.65, 0.3, 2.5)}, floor, {}).size(), 1u);
}

TEST(RgbdLegsTest, WithoutAFloorThereAreNoLegs) {
  // A wall 4 m off and two legs before it, the camera tilted up so that its view's lower edge
  // (a plane through the camera) passes above the floor everywhere up to the wall.
  Scene scene(/*floor=*/false);
  scene.Box(0.0, 4.0, 4.0, 0.0, 1.5, {200, 200, 190});
  scene.Leg(-0.1, 2.0, kJeans);
  scene.Leg(0.1, 2.0, kJeans);
  std::vector<ColouredPoint> in_view;
  for (const ColouredPoint& p : scene.points()) {
    if (p.y < 0.1 * p.z) in_view.push_back(p);
  }
  const RgbdLegs found = DetectRgbdLegs(in_view, RgbdLegConfig{});
  EXPECT_FALSE(found.floor);
  EXPECT_TRUE(found.legs.empty());
  EXPECT_TRUE(DetectRgbdLegs({}, RgbdLegConfig{}).legs.empty());
}

}  // namespace
}  // namespace cleanmap::perception

namespace cleanmap::perception {
namespace {

std::vector<ColouredPoint> ReadColouredPcd(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  if (pcl::io::loadPCDFile(path, cloud) != 0) return {};
  std::vector<ColouredPoint> points;
  for (const auto& q : cloud) points.push_back({q.x, q.y, q.z, q.r, q.g, q.b});
  return points;
}

// PCL's five_people.pcd, an organised 640x480 Kinect cloud of five people standing in a room.
// PCL's people-detection test gives its ground plane as ax + by + cz + d = 0 with (a, b, c, d) =
// (-0.0103586, 0.997011, 0.0765573, -1.26614): the floor fitted here is that plane.
TEST(RgbdLegsTest, TheFloorOfARealKinectCloudIsPclsGroundPlane) {
  const auto points = ReadColouredPcd("../shared/data/pointclouds/pcl/five_people.pcd");
  ASSERT_EQ(points.size(), 640u * 480u);
  const RgbdLegs found = DetectRgbdLegs(points, RgbdLegConfig{});
  ASSERT_TRUE(found.floor);
  const Eigen::Vector4d pcl_plane(-0.0103586, 0.997011, 0.0765573, -1.26614);
  const double norm = pcl_plane.head<3>().norm();
  const Eigen::Vector3d up = -pcl_plane.head<3>() / norm;  // PCL's normal points down (+y)
  EXPECT_GT(found.floor->normal.dot(up), std::cos(2.0 * M_PI / 180.0));
  EXPECT_NEAR(found.floor->offset, -pcl_plane[3] / norm, 0.06);
  // The people stand in the band above it; whatever passes as a leg stands on the floor.
  EXPECT_GE(found.clusters, 5);
  for (const RgbdLeg& leg : found.legs) EXPECT_LE(leg.foot_height, 0.2);
  // The five walk away side by side 2 to 3 m from the camera, between x = -1.2 and 1.6 m (read
  // off the picture): four legs are found there, on three of them (the woman's two, cut apart,
  // and one each of the men left and centre), though most of their legs still touch too
  // closely to tell apart.
  int on_people = 0;
  for (const RgbdLeg& leg : found.legs) {
    on_people += leg.centre.x() > -1.2 && leg.centre.x() < 1.6 && leg.centre.z() > 1.8 &&
                 leg.centre.z() < 3.0;
  }
  EXPECT_GE(on_people, 4);
}

}  // namespace
}  // namespace cleanmap::perception
