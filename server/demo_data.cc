#include "server/demo_data.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/time_format.h"
#include "missionlog/mission_files.h"

namespace cleanmap::server {
namespace {

// Share of the recorded crowd present at a local hour of a weekday (0 = Monday): shops open
// 09-20, busy at lunch and after work, Saturday busiest, Sunday quiet.
double Busyness(int weekday, int hour) {
  if (hour < 8 || hour > 20) return 0.0;
  if (weekday == 6) return hour >= 10 && hour <= 13 ? 0.25 : 0.05;
  double share = 0.2;
  if (hour >= 12 && hour <= 13) share = 0.9;
  if (hour >= 17 && hour <= 19) share = 0.8;
  if (hour == 8) share = 0.05;
  if (weekday == 5) share = std::min(1.0, share + 0.3);
  return share;
}

}  // namespace

DemoSummary SeedDemo(mapstore::MapStore& store, const DemoConfig& config) {
  if (!store.FindSite(config.site_id)) {
    maps::Site site;
    site.id = config.site_id;
    site.name = "Shopping street (UCY zara01 pedestrians)";
    site.timezone = "Europe/Rome";
    store.CreateSite(site);
  }
  store.PutZone(config.site_id,
                {"street-south", {{-5.0, 5.0}, {2.5, 5.0}, {2.5, 13.0}, {-5.0, 13.0}}});
  store.PutZone(config.site_id,
                {"street-north", {{-5.0, 13.0}, {2.5, 13.0}, {2.5, 21.0}, {-5.0, 21.0}}});
  store.PutZone(config.site_id,
                {"shop-front", {{2.5, 12.0}, {6.5, 12.0}, {6.5, 20.0}, {2.5, 20.0}}});
  // Local midnight in Rome in winter is 23:00Z the day before.
  const double week_start = ParseRfc3339(config.week_start + "T00:00:00+01:00").value();
  const std::vector<maps::Track> crowd =
      missionlog::ReadObsmat(config.obsmat_path, 0.0, 1.0 / 25.0);
  std::mt19937 rng(config.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Persistent dirt spots on the street (x, y, radius in m).
  const std::vector<std::array<double, 3>> spots = {
      {-3.0, 8.0, 0.5}, {2.5, 14.0, 0.35}, {5.0, 18.5, 0.6}};
  DemoSummary summary;
  for (int day = 0; day < 7; ++day) {
    for (int hour = 8; hour <= 20; hour += 2) {
      const double share = Busyness(day, hour);
      maps::MissionData m;
      m.mission.id = config.site_id + "-" + std::to_string(day) + "-" + std::to_string(hour);
      m.mission.site_id = config.site_id;
      m.mission.robot = "flobot-demo";
      const double t0 = week_start + day * 86400.0 + hour * 3600.0 + 600.0;
      m.mission.start_t = t0;
      m.mission.end_t = t0 + 420.0;
      for (const auto& track : crowd) {
        if (unit(rng) >= share) continue;
        maps::Track shifted{track.id, {}};
        for (const auto& p : track.points) shifted.points.push_back({t0 + p.t, p.x, p.y});
        summary.track_points += static_cast<int64_t>(shifted.points.size());
        m.tracks.push_back(std::move(shifted));
      }
      // The robot sweeps the street in lanes 2 m apart at 0.5 m/s, one pose per second.
      double x = -7.0, y = 5.0, dir = 1.0;
      for (int s = 0; s <= 420; ++s) {
        m.poses.push_back({t0 + s, x, y, dir > 0 ? M_PI / 2 : -M_PI / 2});
        // The floor camera sees the 3x3 cells ahead of the robot.
        for (int di = -1; di <= 1; ++di) {
          for (int dj = 1; dj <= 3; ++dj) {
            const double cx = x + 0.2 * di, cy = y + dir * 0.2 * dj;
            bool in_spot = false;
            for (const auto& sp : spots) in_spot |= std::hypot(cx - sp[0], cy - sp[1]) < sp[2];
            const bool dirty = in_spot ? unit(rng) < 0.85 : unit(rng) < 0.03;
            const double score = dirty ? 20.0 + 10.0 * unit(rng) : 5.0 * unit(rng);
            m.dirt.push_back({t0 + s, cx, cy, score, dirty});
          }
        }
        y += 0.5 * dir;
        if (y > 21.0 || y < 5.0) {
          dir = -dir;
          y += 0.5 * dir;
          x += 2.0;
          if (x > 6.5) x = -7.0;
        }
      }
      summary.dirt_observations += static_cast<int64_t>(m.dirt.size());
      store.ImportMission(m);
      ++summary.missions;
    }
  }
  return summary;
}

}  // namespace cleanmap::server
