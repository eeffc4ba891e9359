#include "maps/static_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSensorHeight = 0.8;

// A shelf (a box from the floor up) or a person (an upright cylinder) on the floor plan.
struct Shelf {
  double x0, y0, x1, y1, height;
};
struct Person {
  double x, y, radius, height;
};

// Horizontal distance along (cos a, sin a) from (x, y) to the first hit of each shape, if any.
std::optional<double> HitShelf(const Shelf& s, double x, double y, double a) {
  double near = 0.0, far = std::numeric_limits<double>::infinity();
  const double d[2] = {std::cos(a), std::sin(a)}, o[2] = {x, y};
  const double lo[2] = {s.x0, s.y0}, hi[2] = {s.x1, s.y1};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return std::nullopt;
      continue;
    }
    double t0 = (lo[k] - o[k]) / d[k], t1 = (hi[k] - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0), far = std::min(far, t1);
  }
  if (near > far) return std::nullopt;
  return near;
}

std::optional<double> HitPerson(const Person& p, double x, double y, double a) {
  const double dx = x - p.x, dy = y - p.y, b = dx * std::cos(a) + dy * std::sin(a);
  const double c = dx * dx + dy * dy - p.radius * p.radius, disc = b * b - c;
  if (disc < 0 || -b - std::sqrt(disc) < 0) return std::nullopt;
  return -b - std::sqrt(disc);
}

// A 16-beam scan (-15 to +15 degrees, 1 degree azimuth) from (x, y) at the sensor height: the
// nearest shape a beam meets below its top, else the floor, else nothing.
std::vector<Eigen::Vector3f> Scan(double x, double y, const std::vector<Shelf>& shelves,
                                  const std::vector<Person>& people) {
  std::vector<Eigen::Vector3f> points;
  for (int e = -15; e <= 15; e += 2) {
    const double slope = std::tan(e * kPi / 180.0);
    for (int k = 0; k < 360; ++k) {
      const double a = k * kPi / 180.0;
      double best = slope < 0 ? kSensorHeight / -slope : 30.0;  // the floor, or out of range
      auto consider = [&](std::optional<double> d, double height) {
        if (d && *d < best && kSensorHeight + *d * slope <= height) best = *d;
      };
      for (const Shelf& s : shelves) consider(HitShelf(s, x, y, a), s.height);
      for (const Person& p : people) consider(HitPerson(p, x, y, a), p.height);
      if (best >= 30.0) continue;
      points.emplace_back(static_cast<float>(x + best * std::cos(a)),
                          static_cast<float>(y + best * std::sin(a)),
                          static_cast<float>(std::max(0.0, kSensorHeight + best * slope)));
    }
  }
  return points;
}

class StructureTest : public ::testing::Test {
 protected:
  // A robot drives along y = 0 past a shelf end (its face at x = 6) while a shopper stands at
  // (3, 2) for the first half and leaves, and another stands at (2, -2) all the time.
  void Drive(OccupancyBuilder& builder) const {
    for (int k = 0; k <= 20; ++k) {
      std::vector<Person> people = {stays_};
      if (k < 10) people.push_back(leaves_);
      const double x = -1.0 + 0.2 * k;
      builder.AddScan(Scan(x, 0.0, {shelf_}, people), Eigen::Vector3d(x, 0.0, kSensorHeight));
    }
  }

  const Shelf shelf_{6.0, 1.0, 7.0, 5.0, 1.8};
  const Person leaves_{3.0, 2.0, 0.2, 1.7};
  const Person stays_{2.0, -2.0, 0.2, 1.7};
  StaticMapConfig config_;
};

TEST_F(StructureTest, AShelfFaceIsStructureAndWhereSomeoneStoodIsNot) {
  OccupancyBuilder builder(config_);
  Drive(builder);
  const StructureGrid structure = builder.Structure(1.2, 1.0);
  EXPECT_GT(structure.columns(), 10u);
  // A lidar "person" on the face (its cluster's centroid is on the face).
  EXPECT_TRUE(structure.Near(5.98, 2.5, 0.12));
  EXPECT_TRUE(structure.Near(6.05, 1.2, 0.12));
  // A shopper beside the shelf: their centre is a body's half width from the face.
  EXPECT_FALSE(structure.Near(5.78, 2.5, 0.12));
  // Where one stood and left, the rays went through later, whatever the size.
  EXPECT_FALSE(structure.Near(3.0, 2.0, 0.3));
  EXPECT_FALSE(builder.Structure(0.0, 1.0).Near(3.0, 2.0, 0.12));
  // One who stood all the time was never seen through, but is no structure's size.
  EXPECT_FALSE(structure.Near(2.0, -2.0, 0.3));
  EXPECT_TRUE(builder.Structure(0.0, 1.0).Near(2.0, -2.0, 0.3));
  EXPECT_FALSE(structure.empty());
  EXPECT_TRUE(StructureGrid().empty());
}

TEST_F(StructureTest, AStoredMapKeepsWhatWasSeenFree) {
  OccupancyBuilder first(config_);
  Drive(first);
  OccupancyBuilder loaded(config_);
  loaded.Load(first.Project(0.2).octree);
  const StructureGrid structure = loaded.Structure(1.2, 1.0);
  // Without its counts (as stored before they were) the map says occupied, not how often seen
  // through: such columns are structure unless the caller says they are not.
  EXPECT_EQ(loaded.Structure(1.2, 1.0, /*uncounted=*/false).columns(), 0u);
  EXPECT_TRUE(structure.Near(5.98, 2.5, 0.12));
  EXPECT_FALSE(structure.Near(3.0, 2.0, 0.3));
  EXPECT_FALSE(structure.Near(5.78, 2.5, 0.12));
  // Its counts come with it: the map goes on as if it had never been stored.
  OccupancyBuilder whole(config_), resumed(config_);
  Drive(whole);
  Drive(whole);
  const StaticMap stored = first.Project(0.2);
  EXPECT_EQ(stored.column_counts.size() % kColumnCountBytes, 0u);
  EXPECT_GT(stored.column_counts.size(), 1000 * kColumnCountBytes);
  resumed.Load(stored.octree, stored.column_counts);
  Drive(resumed);
  for (const double share : {0.0, 0.5, 1.0}) {
    const StructureGrid a = whole.Structure(0.0, share), b = resumed.Structure(0.0, share);
    EXPECT_EQ(a.columns(), b.columns()) << share;
    EXPECT_EQ(a.Near(2.0, -2.0, 0.3), b.Near(2.0, -2.0, 0.3)) << share;
  }
  EXPECT_EQ(resumed.Project(0.2).column_counts, whole.Project(0.2).column_counts);
  EXPECT_THROW(OccupancyBuilder(config_).Load(stored.octree, std::string(17, '\0')), InvalidInput);
  std::string far = std::string(16, '\0');
  far[3] = 0x7f;  // i = 2^30: no such column
  EXPECT_THROW(OccupancyBuilder(config_).Load("", far), InvalidInput);
  // With nothing seen, nothing is structure.
  EXPECT_EQ(OccupancyBuilder(config_).Structure(1.2, 1.0).columns(), 0u);
  EXPECT_FALSE(StructureGrid().Near(5.98, 2.5, 0.12));
}

}  // namespace
}  // namespace cleanmap::maps
