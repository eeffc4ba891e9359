#include "maps/mission_contribution.h"

#include <limits>
#include <string>

#include "common/errors.h"
#include "maps/dirt_filter.h"
#include "maps/time_slots.h"
#include "maps/track_fusion.h"

namespace cleanmap::maps {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void MoveHumanLayers(HumanLayersBySlot layers_by_slot, MissionContribution* out) {
  for (auto& [slot, layers] : layers_by_slot) {
    out->emplace(ContributionKey{StoredLayer::kPasses, slot}, std::move(layers.passes));
    out->emplace(ContributionKey{StoredLayer::kPersonSeconds, slot},
                 std::move(layers.person_seconds));
    out->emplace(ContributionKey{StoredLayer::kObservedSeconds, slot},
                 std::move(layers.observed_seconds));
  }
}

// People and where the robot looked: passes, person-seconds and observed seconds per slot.
void AddHumanLayers(const std::string& mission_id, const MissionRecord& record,
                    const geometry::GridGeometry& geometry, const SlotScheme& slots,
                    const HumanLayerConfig& config, MissionContribution* out) {
  HumanLayerAccumulator human(geometry, slots, config);
  geometry::CellIndex box_min{std::numeric_limits<int32_t>::max(),
                              std::numeric_limits<int32_t>::max()};
  geometry::CellIndex box_max{std::numeric_limits<int32_t>::min(),
                              std::numeric_limits<int32_t>::min()};
  double track_t0 = std::numeric_limits<double>::infinity(), track_t1 = -track_t0;
  for (const auto& points : record.tracks) {
    human.AddTrack(points, record.poses.size() >= 2 ? std::span<const Pose>(record.poses)
                                                    : std::span<const Pose>());
    for (const auto& p : points) {
      const geometry::CellIndex c = geometry.CellOf({p.x, p.y});
      box_min = {std::min(box_min.i, c.i), std::min(box_min.j, c.j)};
      box_max = {std::max(box_max.i, c.i), std::max(box_max.j, c.j)};
      track_t0 = std::min(track_t0, p.t);
      track_t1 = std::max(track_t1, p.t);
    }
  }
  if (record.static_map) human.UseStaticMap(*record.static_map);
  if (record.poses.size() >= 2) {
    human.AddFootprintPath(record.poses);
  } else if (track_t0 <= track_t1) {
    const double cells = (double(box_max.i) - box_min.i + 1) * (double(box_max.j) - box_min.j + 1);
    if (cells > kMaxObservedBoxCells) {
      throw InvalidInput("mission '" + mission_id +
                         "' has no robot poses and its tracks spread over " +
                         std::to_string(static_cast<int64_t>(cells)) +
                         " cells; send the robot's poses so the observed area is known");
    }
    human.AddObservedBox(box_min, box_max, record.start_t.value_or(track_t0),
                         record.end_t.value_or(track_t1));
  }
  MoveHumanLayers(human.Release(), out);
}

// The mission's median-filtered dirt state and score, and per slot which cells it observed and
// found dirty.
void AddDirtLayers(std::vector<DirtObservation> dirt, const geometry::GridGeometry& geometry,
                   const SlotScheme& slots, MissionContribution* out) {
  if (dirt.empty()) return;
  TiledLayer& state =
      out->try_emplace(ContributionKey{StoredLayer::kDirtState, kMissionOnlySlot}, kNaN)
          .first->second;
  TiledLayer& score =
      out->try_emplace(ContributionKey{StoredLayer::kDirtScore, kMissionOnlySlot}, kNaN)
          .first->second;
  for (const CellDirtState& cell : MedianFilterDirt(geometry, std::move(dirt))) {
    state.At(cell.cell) = cell.dirty ? 1.0 : 0.0;
    score.At(cell.cell) = cell.median_score;
    const int slot = slots.SlotAt(cell.median_t);
    (*out)[ContributionKey{StoredLayer::kDirtObserved, slot}].At(cell.cell) += 1.0;
    TiledLayer& dirty = (*out)[ContributionKey{StoredLayer::kDirtDirty, slot}];
    if (cell.dirty) dirty.At(cell.cell) += 1.0;
  }
}

// The part of a track within [from, to], cut where it crosses them.
std::vector<TrackPoint> ClipTrack(const std::vector<TrackPoint>& points, double from, double to) {
  std::vector<TrackPoint> out;
  auto at = [&](size_t k, double t) {
    const TrackPoint& a = points[k - 1];
    const TrackPoint& b = points[k];
    const double f = (t - a.t) / (b.t - a.t);
    return TrackPoint{t, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
  };
  for (size_t k = 0; k < points.size(); ++k) {
    const TrackPoint& p = points[k];
    if (k > 0 && points[k - 1].t < from && p.t > from) out.push_back(at(k, from));
    if (p.t >= from && p.t <= to) out.push_back(p);
    if (k > 0 && points[k - 1].t < to && p.t > to) out.push_back(at(k, to));
  }
  return out;
}

}  // namespace

bool IsHumanLayer(StoredLayer layer) {
  return layer == StoredLayer::kPasses || layer == StoredLayer::kPersonSeconds ||
         layer == StoredLayer::kObservedSeconds;
}

MissionContribution ComputeJointHumanLayers(const std::vector<const MissionRecord*>& records,
                                            const HumanLayerConfig& config, double from,
                                            double to) {
  MissionContribution out;
  if (records.empty()) return out;
  const Site& site = *records.front()->site;
  HumanLayerAccumulator human(geometry::GridGeometry(site.cell_size),
                              SlotScheme(site.timezone, site.slot_minutes), config);
  std::vector<std::span<const Pose>> robots;
  std::vector<std::vector<std::vector<TrackPoint>>> tracks;
  for (const MissionRecord* r : records) {
    robots.emplace_back(r->poses);
    tracks.emplace_back();
    for (const auto& points : r->tracks) {
      auto clipped = ClipTrack(points, from, to);
      if (clipped.size() >= 2) tracks.back().push_back(std::move(clipped));
    }
  }
  for (const auto& person : FuseRobotTracks(tracks)) human.AddTrack(person, robots);
  if (records.front()->static_map) human.UseStaticMap(*records.front()->static_map);
  human.AddFootprintPaths(robots, from, to);
  MoveHumanLayers(human.Release(), &out);
  return out;
}

MissionContribution ComputeMissionContribution(const std::string& mission_id,
                                               const MissionRecord& record,
                                               const HumanLayerConfig& config) {
  const geometry::GridGeometry geometry(record.site->cell_size);
  const SlotScheme slots(record.site->timezone, record.site->slot_minutes);
  MissionContribution out;
  AddHumanLayers(mission_id, record, geometry, slots, config, &out);
  AddDirtLayers(record.dirt, geometry, slots, &out);
  return out;
}

}  // namespace cleanmap::maps
