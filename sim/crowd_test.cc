#include "sim/crowd.h"

#include <gtest/gtest.h>

#include "common/errors.h"

namespace cleanmap::sim {
namespace {

// Monday 2026-12-07 in Europe/Rome (UTC+1).
constexpr double kMonday0000 = 1796598000;

// Mean number of people on site over the hour starting at t.
double PeopleOnSite(const std::vector<PersonTrack>& people, double t) {
  int n = 0;
  for (double s = t; s < t + 3600; s += 60) {
    for (const auto& p : people) n += p.points.front().t <= s && s <= p.points.back().t;
  }
  return n / 60.0;
}

TEST(CrowdTest, FollowsTheSitesHoursAndStaysInTheAisles) {
  const SiteLayout shop = MakeSiteLayout("supermarket");
  const auto day = SimulateCrowd(shop, kMonday0000, kMonday0000 + 86400, "Europe/Rome", {}, 3);
  ASSERT_GT(day.size(), 300u);
  const double night = PeopleOnSite(day, kMonday0000 + 3 * 3600);
  const double morning = PeopleOnSite(day, kMonday0000 + 8 * 3600);
  const double lunch = PeopleOnSite(day, kMonday0000 + 12 * 3600);
  EXPECT_EQ(night, 0);
  EXPECT_GT(morning, 3);
  EXPECT_GT(lunch, 3.5 * morning) << "morning " << morning << " lunch " << lunch;
  for (const auto& p : day) {
    for (const auto& q : p.points) {
      ASSERT_TRUE(q.x > 0 && q.x < shop.width && q.y > 0 && q.y < shop.depth);
      for (const auto& box : shop.boxes) {
        const bool inside =
            q.x > box.min.x() && q.x < box.max.x() && q.y > box.min.y() && q.y < box.max.y();
        ASSERT_FALSE(inside) << "person " << p.id << " inside a shelf at " << q.x << "," << q.y;
      }
    }
    for (size_t k = 1; k < p.points.size(); ++k) {
      const auto& a = p.points[k - 1];
      const auto& b = p.points[k];
      ASSERT_LE(std::hypot(b.x - a.x, b.y - a.y) / (b.t - a.t), 1.4);  // walking pace
    }
  }
  // Deterministic for a seed.
  const auto again = SimulateCrowd(shop, kMonday0000, kMonday0000 + 86400, "Europe/Rome", {}, 3);
  ASSERT_EQ(again.size(), day.size());
  EXPECT_EQ(again[17].points.size(), day[17].points.size());
  EXPECT_THROW(SimulateCrowd(shop, 0, 1, "Mars/Base", {}, 1), InvalidInput);
  EXPECT_THROW(MakeSiteLayout("castle"), InvalidInput);
}

TEST(CrowdTest, WorldAtPlacesPeopleAlongTheirTracks) {
  const SiteLayout airport = MakeSiteLayout("airport");
  const double t0 = kMonday0000 + 7 * 3600;
  const auto people = SimulateCrowd(airport, t0, t0 + 600, "Europe/Rome", {}, 5);
  ASSERT_FALSE(people.empty());
  const auto& p = people.front();
  const double t = 0.5 * (p.points.front().t + p.points.back().t);
  const World w = WorldAt(airport, people, t);
  const auto it = std::find_if(w.people.begin(), w.people.end(),
                               [&](const WorldPerson& q) { return q.id == p.id; });
  ASSERT_NE(it, w.people.end());
  EXPECT_GE(w.boxes.size(), airport.boxes.size());
  int walls = 0;
  for (const auto& b : w.boxes) walls += b.wall;
  int layout_walls = 0;
  for (const auto& b : airport.boxes) layout_walls += b.wall;
  EXPECT_EQ(walls, layout_walls);  // luggage is not structure
  EXPECT_TRUE(it->legs);
  EXPECT_NEAR((it->left_leg - it->right_leg).norm(), 0.2, 0.2);
}

TEST(CrowdTest, PeopleCarryWhatTheSiteSuggests) {
  const double t0 = kMonday0000 + 12 * 3600;
  auto share = [&](const char* site, Carrying what) {
    const auto people = SimulateCrowd(MakeSiteLayout(site), t0, t0 + 3600, "Europe/Rome", {}, 9);
    int n = 0;
    for (const auto& p : people) n += p.carrying == what;
    return static_cast<double>(n) / static_cast<double>(people.size());
  };
  EXPECT_NEAR(share("airport", Carrying::kLuggage), 0.6, 0.12);
  EXPECT_NEAR(share("supermarket", Carrying::kTrolley), 0.35, 0.12);
  EXPECT_EQ(share("supermarket", Carrying::kLuggage), 0.0);
  // A trolley is pushed ahead of its walker, off the structure's truth.
  const SiteLayout shop = MakeSiteLayout("supermarket");
  const auto people = SimulateCrowd(shop, t0, t0 + 600, "Europe/Rome", {}, 9);
  const auto pusher = std::find_if(people.begin(), people.end(), [](const PersonTrack& p) {
    return p.carrying == Carrying::kTrolley;
  });
  ASSERT_NE(pusher, people.end());
  const World w = WorldAt(shop, people, pusher->points[pusher->points.size() / 2].t);
  EXPECT_EQ(w.boxes.size(),
            shop.boxes.size() + static_cast<size_t>(std::count_if(
                                    people.begin(), people.end(), [&](const PersonTrack& p) {
                                      const double t = pusher->points[pusher->points.size() / 2].t;
                                      return p.carrying != Carrying::kNothing &&
                                             p.points.front().t <= t && t <= p.points.back().t;
                                    })));
}

}  // namespace
}  // namespace cleanmap::sim
