#include "sim/crowd.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <utility>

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

// Where a person is at time t, if on site, and whether they stood still over the second before.
std::optional<std::pair<Eigen::Vector2d, bool>> StandingAt(const PersonTrack& p, double t) {
  auto at = [&](double s) -> std::optional<Eigen::Vector2d> {
    const auto it = std::lower_bound(p.points.begin(), p.points.end(), s,
                                     [](const TruthPoint& q, double v) { return q.t < v; });
    if (it == p.points.begin() || it == p.points.end()) return std::nullopt;
    const TruthPoint& a = *(it - 1);
    const double f = (s - a.t) / (it->t - a.t);
    return Eigen::Vector2d(a.x + f * (it->x - a.x), a.y + f * (it->y - a.y));
  };
  const auto now = at(t), before = at(t - 1.0);
  if (!now || !before) return std::nullopt;
  return std::make_pair(*now, (*now - *before).norm() < 0.1);
}

// Pairs of people standing still closer than 0.5 m (bodies touching or overlapping), over the
// busy hour, sampled every 2 s.
int StandingTooClose(const std::vector<PersonTrack>& people, double t0) {
  int close = 0;
  for (double t = t0; t < t0 + 3600; t += 2.0) {
    std::vector<Eigen::Vector2d> standing;
    for (const PersonTrack& p : people) {
      const auto s = StandingAt(p, t);
      if (s && s->second) standing.push_back(s->first);
    }
    for (size_t a = 0; a < standing.size(); ++a) {
      for (size_t b = a + 1; b < standing.size(); ++b) {
        close += (standing[a] - standing[b]).norm() < 0.5 ? 1 : 0;
      }
    }
  }
  return close;
}

TEST(CrowdTest, PeopleStandingAtOneStopKeepTheirDistance) {
  const SiteLayout shop = MakeSiteLayout("supermarket");
  const double noon = kMonday0000 + 12 * 3600;
  CrowdConfig overlapping;
  overlapping.personal_space_m = 0.0;  // as before: everyone at a stop on one line across it
  const int before =
      StandingTooClose(SimulateCrowd(shop, noon, noon + 3600, "Europe/Rome", overlapping, 3), noon);
  const int after =
      StandingTooClose(SimulateCrowd(shop, noon, noon + 3600, "Europe/Rome", {}, 3), noon);
  EXPECT_GT(before, 200);
  EXPECT_LT(after, before / 20) << "before " << before;
}

// Pairs of people whose bodies overlap (centres closer than the sum of their radii), over the
// busy hour, sampled every 2 s.
int Overlapping(const std::vector<PersonTrack>& people, double t0) {
  int overlapping = 0;
  for (double t = t0; t < t0 + 3600; t += 2.0) {
    std::vector<std::pair<Eigen::Vector2d, double>> bodies;
    for (const PersonTrack& p : people) {
      if (const auto s = StandingAt(p, t)) bodies.emplace_back(s->first, p.radius);
    }
    for (size_t a = 0; a < bodies.size(); ++a) {
      for (size_t b = a + 1; b < bodies.size(); ++b) {
        const double gap =
            (bodies[a].first - bodies[b].first).norm() - bodies[a].second - bodies[b].second;
        overlapping += gap < 0 ? 1 : 0;
      }
    }
  }
  return overlapping;
}

// Two bodies in one place are one blob to a lidar: people passing step aside, and stand where
// nobody before them walks. Measured at noon: 1924 overlapping pairs walking through one another
// against 778 in the supermarket (3789 before people stood beside the shelves), 2603 against 1188
// in the airport; what is left is mostly people simulated earlier walking into later ones.
TEST(CrowdTest, PeopleWalkingByKeepClearOfOneAnother) {
  const double noon = kMonday0000 + 12 * 3600;
  CrowdConfig through;
  through.passing_gap_m = 0.0;
  for (const char* site : {"supermarket", "airport"}) {
    const SiteLayout layout = MakeSiteLayout(site);
    const int before =
        Overlapping(SimulateCrowd(layout, noon, noon + 3600, "Europe/Rome", through, 3), noon);
    const int after =
        Overlapping(SimulateCrowd(layout, noon, noon + 3600, "Europe/Rome", {}, 3), noon);
    EXPECT_GT(before, 1000) << site;
    EXPECT_LT(after, before / 2) << site << ": before " << before;
  }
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
