#include "planning/mission_report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "geometry/grid_geometry.h"
#include "maps/zone_cells.h"

namespace cleanmap::planning {
namespace {

// Cells whose centre lies within half the deck width of the robot's path.
maps::TiledLayer SweptCells(const std::vector<maps::Pose>& poses, const geometry::GridGeometry& g,
                            const MissionReportConfig& c, double* path_length) {
  maps::TiledLayer swept(std::numeric_limits<double>::quiet_NaN());
  const double r = c.deck_width_m / 2, s = g.cell_size();
  auto stamp = [&](double x, double y) {
    for (int32_t j = static_cast<int32_t>(std::floor((y - r) / s));
         j <= static_cast<int32_t>(std::floor((y + r) / s)); ++j) {
      for (int32_t i = static_cast<int32_t>(std::floor((x - r) / s));
           i <= static_cast<int32_t>(std::floor((x + r) / s)); ++i) {
        const geometry::Position centre = g.CellCentre({i, j});
        if (std::hypot(centre.x - x, centre.y - y) <= r) swept.At({i, j}) = 1.0;
      }
    }
  };
  *path_length = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    stamp(poses[k].x, poses[k].y);
    if (k == 0 || poses[k].t - poses[k - 1].t > c.max_pose_gap_s) continue;
    const double dx = poses[k].x - poses[k - 1].x, dy = poses[k].y - poses[k - 1].y;
    const double length = std::hypot(dx, dy);
    *path_length += length;
    const int steps = static_cast<int>(std::ceil(length / (s / 2)));
    for (int n = 1; n < steps; ++n) {
      stamp(poses[k - 1].x + dx * n / steps, poses[k - 1].y + dy * n / steps);
    }
  }
  return swept;
}

int CountKnown(const maps::TiledLayer& layer) {
  int n = 0;
  for (const auto& [t, tile] : layer.tiles()) {
    for (double v : tile) n += !std::isnan(v);
  }
  return n;
}

// Dirty cells grouped into spots: cells within `reach` cells of each other (Chebyshev) belong
// together. Sorted by area, largest first; those under the minimum are dropped.
std::vector<DirtSpot> DirtSpots(const maps::TiledLayer& state, const geometry::GridGeometry& g,
                                const MissionReportConfig& config) {
  const int reach = 1 + static_cast<int>(std::floor(config.spot_merge_m / g.cell_size() + 1e-9));
  std::set<geometry::CellIndex> dirty;
  for (const auto& [t, tile] : state.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (tile[static_cast<size_t>(k)] != 1.0) continue;
      dirty.insert({t.ti * geometry::kTileCells + k % geometry::kTileCells,
                    t.tj * geometry::kTileCells + k / geometry::kTileCells});
    }
  }
  std::vector<DirtSpot> spots;
  while (!dirty.empty()) {
    std::vector<geometry::CellIndex> stack = {*dirty.begin()};
    dirty.erase(dirty.begin());
    DirtSpot spot;
    double sx = 0, sy = 0;
    while (!stack.empty()) {
      const geometry::CellIndex c = stack.back();
      stack.pop_back();
      const geometry::Position p = g.CellCentre(c);
      sx += p.x, sy += p.y;
      ++spot.cells;
      for (int dj = -reach; dj <= reach; ++dj) {
        for (int di = -reach; di <= reach; ++di) {
          const auto n = dirty.find({c.i + di, c.j + dj});
          if (n != dirty.end()) stack.push_back(*n), dirty.erase(n);
        }
      }
    }
    spot.x = sx / spot.cells;
    spot.y = sy / spot.cells;
    spot.area_m2 = spot.cells * g.cell_size() * g.cell_size();
    if (spot.area_m2 >= config.min_spot_m2 - 1e-12) spots.push_back(spot);
  }
  std::sort(spots.begin(), spots.end(), [](const DirtSpot& a, const DirtSpot& b) {
    return a.area_m2 != b.area_m2 ? a.area_m2 > b.area_m2 : std::tie(a.x, a.y) < std::tie(b.x, b.y);
  });
  for (size_t k = 0; k < spots.size(); ++k) spots[k].number = static_cast<int>(k) + 1;
  return spots;
}

std::vector<ObjectMet> MergeSightings(std::vector<maps::FloorObjectSighting> sightings,
                                      double merge) {
  std::sort(sightings.begin(), sightings.end(),
            [](const maps::FloorObjectSighting& a, const maps::FloorObjectSighting& b) {
              return a.t < b.t;
            });
  std::vector<ObjectMet> objects;
  for (const auto& s : sightings) {
    ObjectMet* near = nullptr;
    for (auto& o : objects) {
      if (std::hypot(o.x - s.x, o.y - s.y) <= merge) near = &o;
    }
    if (!near) {
      objects.push_back({s.x, s.y, s.width, s.length, s.height, 1, s.t});
      continue;
    }
    near->x = (near->x * near->sightings + s.x) / (near->sightings + 1);
    near->y = (near->y * near->sightings + s.y) / (near->sightings + 1);
    if (s.width * s.length > near->width * near->length) {
      near->width = s.width;
      near->length = s.length;
    }
    near->height = std::max(near->height, s.height);
    ++near->sightings;
  }
  return objects;
}

// The closest a track came to the robot (its points, sorted by time as the store keeps them,
// against the robot's first pose at or after each), stopping once it is within `enough`;
// infinity without poses.
double ClosestApproach(const maps::Track& track, const std::vector<maps::Pose>& poses,
                       double enough = 0.0) {
  double closest = std::numeric_limits<double>::infinity();
  if (poses.empty() || track.points.empty()) return closest;
  auto it = std::lower_bound(poses.begin(), poses.end(), track.points.front().t,
                             [](const maps::Pose& q, double v) { return q.t < v; });
  for (const auto& p : track.points) {
    while (it != poses.end() && it->t < p.t) ++it;
    const maps::Pose& robot = it == poses.end() ? poses.back() : *it;
    closest = std::min(closest, std::hypot(p.x - robot.x, p.y - robot.y));
    if (closest <= enough) break;
  }
  return closest;
}

// Whether a track that came `approach` close counts as someone met. Without poses (a mission
// posted without them) the range cannot be checked, so every track does.
bool Met(const std::vector<maps::Pose>& poses, const MissionReportConfig& config, double approach) {
  return poses.empty() || approach <= config.met_range_m;
}

// People met (tracks that came within met_range_m) and the closest any came.
void PeopleMet(const std::vector<maps::Track>& tracks, const std::vector<maps::Pose>& poses,
               const MissionReportConfig& config, MissionReport* report) {
  report->people_met = 0;
  double closest = std::numeric_limits<double>::infinity();
  for (const auto& track : tracks) {
    const double approach = ClosestApproach(track, poses);
    report->people_met += Met(poses, config, approach);
    closest = std::min(closest, approach);
  }
  if (std::isfinite(closest)) report->closest_approach_m = closest;
}

// The first zone (ListZones gives them by name) that holds p; "" if none does.
std::string ZoneOf(const std::vector<maps::Zone>& zones, geometry::Position p) {
  for (const maps::Zone& zone : zones) {
    if (maps::PolygonContains(zone.polygon, p)) return zone.name;
  }
  return "";
}

}  // namespace

MissionReport BuildMissionReport(mapstore::MapStore& store, const std::string& mission_id,
                                 const MissionReportConfig& config) {
  MissionReport r;
  r.summary = store.GetMissionSummary(mission_id);  // NotFound for an unknown mission
  const maps::Mission& m = r.summary.mission;
  r.site = store.GetSite(m.site_id);
  const maps::Site& site = r.site;
  const geometry::GridGeometry g(site.cell_size);
  r.met_range_m = config.met_range_m;
  if (m.start_t && m.end_t) r.duration_s = *m.end_t - *m.start_t;
  const std::vector<maps::Pose> poses = store.ReadMissionPoses(mission_id);
  r.coverage = SweptCells(poses, g, config, &r.path_length_m);
  r.covered_m2 = CountKnown(r.coverage) * site.cell_size * site.cell_size;
  const std::vector<maps::Zone> zones = store.ListZones(m.site_id);
  for (const maps::Zone& zone : zones) {
    ZoneCoverage z{zone.name, 0, 0, 0, zone.polygon};
    const auto cells = maps::ZoneCells(zone.polygon, g);
    int covered = 0;
    for (const auto& c : cells) covered += !std::isnan(r.coverage.Get(c));
    const double cell_area = site.cell_size * site.cell_size;
    z.area_m2 = static_cast<double>(cells.size()) * cell_area;
    z.covered_m2 = covered * cell_area;
    z.missed_m2 = z.area_m2 - z.covered_m2;
    r.zones.push_back(z);
  }
  r.dirt_spots =
      DirtSpots(store.ReadMissionLayer(mission_id, maps::StoredLayer::kDirtState), g, config);
  r.dirt_spots_total = static_cast<int>(r.dirt_spots.size());
  for (const DirtSpot& spot : r.dirt_spots) r.dirt_area_m2 += spot.area_m2;
  if (static_cast<int>(r.dirt_spots.size()) > config.max_spots) {
    r.dirt_spots.resize(static_cast<size_t>(std::max(0, config.max_spots)));
  }
  for (DirtSpot& spot : r.dirt_spots) spot.zone = ZoneOf(zones, {spot.x, spot.y});
  r.objects = MergeSightings(store.ReadFloorObjects(mission_id), config.object_merge_m);
  PeopleMet(store.ReadMissionTracks(mission_id), poses, config, &r);
  // The site's last 30 days up to this mission's end.
  const double end = m.end_t.value_or(m.start_t.value_or(0));
  for (const maps::Mission& other : store.ListMissions(m.site_id)) {
    const double other_end = other.end_t.value_or(other.start_t.value_or(0));
    if (!other.ended || other_end > end || other_end < end - config.rolling_days * 86400) continue;
    ++r.rolling.missions;
    if (other.id == mission_id) {
      r.rolling.covered_m2 += r.covered_m2;
      r.rolling.dirt_spots += r.dirt_spots_total;
      r.rolling.people_met += r.people_met;
      continue;
    }
    double length = 0;
    const std::vector<maps::Pose> other_poses = store.ReadMissionPoses(other.id);
    const maps::TiledLayer swept = SweptCells(other_poses, g, config, &length);
    r.rolling.covered_m2 += CountKnown(swept) * site.cell_size * site.cell_size;
    r.rolling.dirt_spots += static_cast<int>(
        DirtSpots(store.ReadMissionLayer(other.id, maps::StoredLayer::kDirtState), g, config)
            .size());
    for (const maps::Track& track : store.ReadMissionTracks(other.id)) {
      // Only whether they came within range: the search stops there.
      r.rolling.people_met +=
          Met(other_poses, config, ClosestApproach(track, other_poses, config.met_range_m));
    }
  }
  return r;
}

}  // namespace cleanmap::planning
