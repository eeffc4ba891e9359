// MapStore: missions and their raw data. EndMission and ImportMission compose the missions,
// samples, static map and layer repositories in one transaction, so a mission's contribution is
// replaced together with what it was computed from.
#include <algorithm>
#include <limits>
#include <tuple>

#include "common/errors.h"
#include "common/time_format.h"
#include "maps/zone_cells.h"
#include "mapstore/database.h"
#include "mapstore/limits.h"
#include "mapstore/map_store.h"
#include "mapstore/repositories.h"

namespace cleanmap::mapstore {
namespace {

// The imported mission as stored: ended, its span defaulting to that of its poses, tracks and
// dirt. Throws InvalidInput if the span is not a mission's.
maps::Mission ImportedMission(const maps::MissionData& data) {
  maps::Mission m = data.mission;
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  auto widen = [&](double t) {
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
  };
  for (const auto& p : data.poses) widen(p.t);
  for (const auto& track : data.tracks) {
    for (const auto& p : track.points) widen(p.t);
  }
  for (const auto& o : data.dirt) widen(o.t);
  if (!m.start_t && t_min <= t_max) m.start_t = t_min;
  if (!m.end_t && t_min <= t_max) m.end_t = t_max;
  ValidateSpan(m);
  m.ended = true;
  return m;
}

// After a write to an open mission: its samples must still fit one mission's span from its
// start (48 h), or ending it would fail; a sample decades away is refused with the write that
// carries it, which then stores nothing.
void RequireEndable(SampleRepository& samples, const maps::Mission& m) {
  const auto span = samples.TimeSpan(m.id);
  if (!span) return;
  const double start = m.start_t.value_or(span->first);
  const double first = std::min(start, span->first), last = std::max(start, span->second);
  if (last - first <= kMaxMissionSeconds) return;
  throw InvalidInput("mission '" + m.id + "' would span " + FormatRfc3339(first) + " to " +
                     FormatRfc3339(last) + "; a mission spans at most 48 h");
}

std::optional<std::pair<double, double>> SpanOf(const maps::Mission& m) {
  if (!m.start_t || !m.end_t) return std::nullopt;
  return std::pair{*m.start_t, *m.end_t};
}

int SlotCount(const maps::Site& site) { return 7 * 24 * 60 / site.slot_minutes; }

// Per slot the mission spans, when its samples were seen (none for a mission without a span).
std::map<int, double> SampleTimesOf(const maps::Site& site, const maps::Mission& m) {
  if (!m.start_t || !m.end_t || !(*m.end_t > *m.start_t)) return {};
  return maps::SlotSampleTimes(maps::SlotScheme(site.timezone, site.slot_minutes), *m.start_t,
                               *m.end_t);
}

}  // namespace

// ------------------------------------------------------------------------------- missions

void MapStore::CreateMission(const maps::Mission& mission) {
  ValidateId(mission.id, "mission");
  if (mission.start_t && !ValidInstant(*mission.start_t)) {
    throw InvalidInput("mission start time must be in 1970-9999");
  }
  if (!mission.robot.empty() && !ValidName(mission.robot, 64)) {
    throw InvalidInput("robot name must be 1..64 characters without control characters");
  }
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  repos_->sites.Get(mission.site_id);
  if (repos_->missions.ExistsAtSite(mission.id, mission.site_id)) {
    return;  // idempotent: the mission exists as asked
  }
  maps::Mission m = mission;
  m.ended = false;
  m.end_t.reset();
  repos_->missions.Upsert(m);
  Commit(tx);
}

std::optional<maps::Mission> MapStore::FindMission(const std::string& id) {
  std::lock_guard lock(mutex_);
  return repos_->missions.Find(id);
}

MissionSummary MapStore::GetMissionSummary(const std::string& id) {
  std::lock_guard lock(mutex_);
  MissionSummary summary = repos_->missions.Summary(id);
  summary.pose_count = static_cast<int64_t>(repos_->samples.ReadPoses(id).size());
  summary.dirt_observation_count = static_cast<int64_t>(repos_->samples.ReadDirt(id).size());
  return summary;
}

std::vector<maps::Mission> MapStore::ListMissions(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  repos_->sites.Get(site_id);
  return repos_->missions.List(site_id);
}

// ------------------------------------------------------------------------------ raw data

void MapStore::AddPoses(const std::string& mission_id, std::span<const maps::Pose> poses) {
  ValidatePoses(poses);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Mission mission = repos_->missions.Get(mission_id);
  RequireOpen(mission);
  repos_->samples.InsertPoses(mission_id, poses);
  RequireEndable(repos_->samples, mission);
  Commit(tx);
}

void MapStore::AddTracks(const std::string& mission_id, std::span<const maps::Track> tracks) {
  ValidateTracks(tracks);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Mission mission = repos_->missions.Get(mission_id);
  RequireOpen(mission);
  repos_->samples.MergeTracks(mission_id, tracks);
  RequireEndable(repos_->samples, mission);
  Commit(tx);
}

void MapStore::AddDirtObservations(const std::string& mission_id,
                                   std::span<const maps::DirtObservation> observations) {
  ValidateDirt(observations);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Mission mission = repos_->missions.Get(mission_id);
  RequireOpen(mission);
  repos_->samples.InsertDirt(mission_id, observations);
  RequireEndable(repos_->samples, mission);
  Commit(tx);
}

void MapStore::AddDetections(const std::string& mission_id, const std::string& detector,
                             std::span<const maps::Detection> detections) {
  ValidateDetections(detector, detections);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Mission mission = repos_->missions.Get(mission_id);
  RequireOpen(mission);
  repos_->samples.InsertDetections(mission_id, detector, detections);
  RequireEndable(repos_->samples, mission);
  Commit(tx);
}

void MapStore::AddFloorFrame(const std::string& mission_id, const maps::Pose& pose,
                             std::span<const maps::DirtObservation> cells,
                             std::span<const maps::FloorObjectSighting> objects,
                             const maps::FloorImage* image) {
  ValidatePoses(std::span<const maps::Pose>(&pose, 1));
  ValidateDirt(cells);
  ValidateFloorObjects(objects);
  if (image) ValidateFloorImage(*image);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Mission mission = repos_->missions.Get(mission_id);
  RequireOpen(mission);
  repos_->samples.InsertPoses(mission_id, std::span<const maps::Pose>(&pose, 1));
  repos_->samples.InsertDirt(mission_id, cells);
  repos_->samples.InsertFloorObjects(mission_id, objects);
  if (image) {
    repos_->KeepFloorImage(repos_->sites.Get(mission.site_id), mission_id, *image,
                           config_.clock->Now());
  }
  RequireEndable(repos_->samples, mission);
  Commit(tx);
}

void MapStore::Repositories::KeepFloorImage(const maps::Site& site, const std::string& mission_id,
                                            const maps::FloorImage& image, double now) {
  const int days = site.floor_image_days;
  if (days > 0 && image.pose.t >= now - days * 86400.0) floor_images.Insert(mission_id, image);
}

std::vector<FloorImageInfo> MapStore::ListFloorImages(const std::string& site_id,
                                                      const std::optional<std::string>& mission_id,
                                                      int64_t after, int limit) {
  std::lock_guard lock(mutex_);
  repos_->sites.Get(site_id);  // NotFound
  return repos_->floor_images.List(site_id, mission_id, after, limit);
}

std::optional<std::string> MapStore::ReadFloorImage(const std::string& site_id, int64_t id,
                                                    FloorImagePart part) {
  std::lock_guard lock(mutex_);
  return repos_->floor_images.ReadPng(site_id, id, part);
}

bool MapStore::DeleteFloorImage(const std::string& site_id, int64_t id) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const bool deleted = repos_->floor_images.Delete(site_id, id);
  Commit(tx);
  return deleted;
}

int64_t MapStore::DeleteExpiredFloorImages() {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const int64_t deleted = repos_->floor_images.DeleteExpired(config_.clock->Now());
  Commit(tx);
  return deleted;
}

void MapStore::AddSensorFrame(const std::string& mission_id, const std::string& detector,
                              const maps::Pose& pose, std::span<const maps::Detection> detections) {
  ValidatePoses(std::span<const maps::Pose>(&pose, 1));
  ValidateDetections(detector, detections);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Mission mission = repos_->missions.Get(mission_id);
  RequireOpen(mission);
  repos_->samples.InsertPoses(mission_id, std::span<const maps::Pose>(&pose, 1));
  repos_->samples.InsertDetections(mission_id, detector, detections);
  RequireEndable(repos_->samples, mission);
  Commit(tx);
}

std::vector<maps::Detection> MapStore::ReadDetections(const std::string& mission_id,
                                                      const std::string& detector) {
  std::lock_guard lock(mutex_);
  return repos_->samples.ReadDetections(mission_id, detector);
}

std::vector<std::string> MapStore::ListDetectors(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  return repos_->samples.ListDetectors(mission_id);
}

std::vector<maps::FloorObjectSighting> MapStore::ReadFloorObjects(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  return repos_->samples.ReadFloorObjects(mission_id);
}

std::vector<maps::Pose> MapStore::ReadMissionPoses(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  return repos_->samples.ReadPoses(mission_id);
}

std::vector<maps::Track> MapStore::ReadMissionTracks(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  return repos_->samples.ReadTracks(mission_id);
}

// ------------------------------------------------------------------------- contributions

void MapStore::EndMission(const std::string& mission_id, std::optional<double> end_t,
                          std::span<const maps::Track> tracks, const maps::StaticMap* static_map) {
  if (end_t && !ValidInstant(*end_t)) throw InvalidInput("mission end time must be in 1970-9999");
  ValidateTracks(tracks);
  if (static_map) ValidateStaticMap(*static_map);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  maps::Mission m = repos_->missions.Get(mission_id);
  if (repos_->missions.RawDeletedAt(mission_id)) {
    throw Conflict("mission '" + mission_id +
                       "' had its trajectories and detections deleted after the retention time; "
                       "re-import it to change its data",
                   "mission-ended");
  }
  const auto before = m.ended ? SpanOf(m) : std::nullopt;
  if (!tracks.empty()) repos_->samples.MergeTracks(mission_id, tracks);
  if (const auto span = repos_->samples.TimeSpan(mission_id)) {
    // A retried end (no time given) keeps the end the mission got the first time.
    if (!end_t && !(m.ended && m.end_t)) end_t = span->second;
    if (!m.start_t) m.start_t = span->first;
  }
  m.end_t = end_t ? end_t : m.end_t;
  ValidateSpan(m);
  m.ended = true;
  repos_->missions.Upsert(m);
  if (static_map) repos_->ReplaceStaticMap(m.site_id, *static_map);
  repos_->RecomputeMission(mission_id, before);
  Commit(tx);
}

int MapStore::DeleteRawData(double ended_before) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const double now = config_.clock->Now();
  const std::vector<std::string> ids = repos_->missions.EndedBeforeWithRawData(ended_before);
  for (const std::string& id : ids) {
    repos_->samples.DeleteTracksAndDetections(id);
    repos_->missions.SetRawDeletedAt(id, now);
  }
  Commit(tx);
  return static_cast<int>(ids.size());
}

void MapStore::ImportMission(const maps::MissionData& data, const maps::StaticMap* static_map) {
  ValidateId(data.mission.id, "mission");
  if (static_map) ValidateStaticMap(*static_map);
  ValidatePoses(data.poses);
  ValidateTracks(data.tracks);
  ValidateDirt(data.dirt);
  for (const auto& [detector, detections] : data.detections) {
    ValidateDetections(detector, detections);
  }
  for (const maps::FloorImage& image : data.floor_images) ValidateFloorImage(image);
  const maps::Mission m = ImportedMission(data);

  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Site site = repos_->sites.Get(m.site_id);
  repos_->missions.ExistsAtSite(m.id, m.site_id);  // Conflict for a mission of another site
  const std::optional<maps::Mission> stored = repos_->missions.Find(m.id);
  const auto before = stored && stored->ended ? SpanOf(*stored) : std::nullopt;
  repos_->missions.Upsert(m);
  repos_->missions.SetRawDeletedAt(m.id, std::nullopt);  // whole again
  SampleRepository& samples = repos_->samples;
  samples.DeleteMissionData(m.id);
  samples.InsertPoses(m.id, data.poses);
  samples.MergeTracks(m.id, data.tracks);
  samples.InsertDirt(m.id, data.dirt);
  for (const auto& [detector, detections] : data.detections) {
    samples.InsertDetections(m.id, detector, detections);
  }
  samples.InsertFloorObjects(m.id, data.floor_objects);
  repos_->floor_images.DeleteMission(m.id);
  for (const maps::FloorImage& image : data.floor_images) {
    repos_->KeepFloorImage(site, m.id, image, config_.clock->Now());
  }
  if (static_map) repos_->ReplaceStaticMap(m.site_id, *static_map);
  repos_->RecomputeMission(m.id, before);
  Commit(tx);
}

maps::MissionRecord MapStore::Repositories::RecordOf(const maps::Mission& m, const maps::Site& site,
                                                     const maps::StaticMap* static_map) {
  maps::MissionRecord record;
  record.site = &site;
  record.start_t = m.start_t;
  record.end_t = m.end_t;
  record.poses = samples.ReadPoses(m.id);
  record.tracks = samples.ReadTrackPoints(m.id);
  record.dirt = samples.ReadDirt(m.id);
  record.static_map = static_map;
  return record;
}

namespace {

bool StartsBefore(const maps::Mission& a, const maps::Mission& b) {
  return std::tie(a.start_t, a.id) < std::tie(b.start_t, b.id);
}

// fresh's human layers replaced by with's minus without's: what one mission adds to the robots
// that were there before it.
void ReplaceHumanLayers(const maps::MissionContribution& with,
                        const maps::MissionContribution& without,
                        maps::MissionContribution* fresh) {
  std::erase_if(*fresh, [](const auto& entry) { return maps::IsHumanLayer(entry.first.first); });
  for (const auto& [key, layer] : with) (*fresh)[key] = layer;
  for (const auto& [key, layer] : without) (*fresh)[key].Add(layer, -1.0);
}

}  // namespace

std::vector<maps::Mission> MapStore::Repositories::Predecessors(const maps::Mission& mission) {
  std::vector<maps::Mission> out;
  if (!mission.start_t || !mission.end_t) return out;
  for (maps::Mission& other :
       missions.EndedOverlapping(mission.site_id, *mission.start_t, *mission.end_t)) {
    if (other.id != mission.id && StartsBefore(other, mission) &&
        out.size() < kMaxConcurrentMissions) {
      out.push_back(std::move(other));
    }
  }
  return out;
}

void MapStore::Repositories::RecomputeMission(const std::string& mission_id,
                                              std::optional<std::pair<double, double>> before) {
  const maps::Mission m = missions.Get(mission_id);
  const maps::Site site = sites.Get(m.site_id);
  // The site's static map as it stands now decides what the robots could see; missions computed
  // before the map existed keep their plain footprints until they are recomputed.
  const std::optional<maps::StaticMap> static_map = static_maps.Find(site.id);
  const maps::StaticMap* map = static_map ? &*static_map : nullptr;
  StoreWithPredecessors(site, m, map);
  // The missions that started after it at the same time count what it saw as seen: theirs are
  // made again, over its span now and before this change.
  maps::Mission old = m;
  if (before) std::tie(old.start_t, old.end_t) = *before;
  std::set<std::string> done{m.id};
  for (const maps::Mission* span : {&m, static_cast<const maps::Mission*>(&old)}) {
    if (!span->start_t || !span->end_t || (span == &old && !before)) continue;
    for (const maps::Mission& z :
         missions.EndedOverlapping(site.id, *span->start_t, *span->end_t)) {
      if (done.count(z.id) || !(StartsBefore(m, z) || StartsBefore(old, z))) continue;
      done.insert(z.id);
      StoreWithPredecessors(site, z, map);
    }
  }
}

void MapStore::Repositories::StoreWithPredecessors(const maps::Site& site, const maps::Mission& m,
                                                   const maps::StaticMap* static_map) {
  const maps::MissionRecord record = RecordOf(m, site, static_map);
  maps::MissionContribution fresh = maps::ComputeMissionContribution(m.id, record, human);
  const maps::MissionContribution alone = fresh;
  std::vector<maps::MissionRecord> records;
  if (record.poses.size() >= 2) {
    for (const maps::Mission& p : Predecessors(m)) {
      maps::MissionRecord r = RecordOf(p, site, static_map);
      if (r.poses.size() >= 2) records.push_back(std::move(r));
    }
  }
  if (!records.empty()) {
    std::vector<const maps::MissionRecord*> joint;
    for (const maps::MissionRecord& r : records) joint.push_back(&r);
    const maps::MissionContribution without =
        maps::ComputeJointHumanLayers(joint, human, *m.start_t, *m.end_t);
    joint.push_back(&record);
    ReplaceHumanLayers(maps::ComputeJointHumanLayers(joint, human, *m.start_t, *m.end_t), without,
                       &fresh);
  }
  StoreMission(site, m, fresh, alone);
}

void MapStore::Repositories::StoreMission(const maps::Site& site, const maps::Mission& m,
                                          const maps::MissionContribution& fresh,
                                          const maps::MissionContribution& alone) {
  const LayerRepository::AggregatesMoved moved = layers.StoreContribution(site.id, m.id, fresh);
  const std::vector<maps::Zone> zone_list = zones.List(site.id);
  UpdateZoneSlotSums(site, zone_list, moved.slots, moved.dirt);
  const std::vector<maps::ZoneMissionSums> before = zone_sums.ReadMission(m.id);
  const std::vector<maps::ZoneMissionSums> after = maps::ZoneSumsOf(
      zone_list, geometry::GridGeometry(site.cell_size), alone, SampleTimesOf(site, m));
  zone_sums.ReplaceMission(m.id, after);
  UpdateZoneMoments(site, zone_list, before, after);
  sites.BumpDataVersion(site.id);
}

std::vector<maps::ZoneMissionSums> MapStore::Repositories::StoredZoneSums(
    const maps::Mission& mission, const std::vector<maps::Zone>& zone_list,
    const maps::Site& site) {
  // A mission that shared its time with robots before it stores what it added to theirs; its
  // samples are what it saw, made again from what it recorded.
  // (Once its raw data is gone, its stored presence: what it added, not all it saw.)
  const bool stored =
      Predecessors(mission).empty() || missions.RawDeletedAt(mission.id).has_value();
  const std::optional<maps::StaticMap> map = stored ? std::nullopt : static_maps.Find(site.id);
  const maps::MissionContribution presence =
      stored ? layers.ReadMissionPresence(mission.id)
             : maps::ComputeMissionContribution(
                   mission.id, RecordOf(mission, site, map ? &*map : nullptr), human);
  return maps::ZoneSumsOf(zone_list, geometry::GridGeometry(site.cell_size), presence,
                          SampleTimesOf(site, mission));
}

void MapStore::Repositories::UpdateZoneMoments(const maps::Site& site,
                                               const std::vector<maps::Zone>& zone_list,
                                               const std::vector<maps::ZoneMissionSums>& before,
                                               const std::vector<maps::ZoneMissionSums>& after) {
  if (before.empty() && after.empty()) return;
  std::map<std::string, maps::PresenceMoments> moments = zone_sums.ReadMoments(site.id);
  const std::vector<bool> open = maps::OpenSlotsOf(site);
  const geometry::GridGeometry geometry(site.cell_size);
  for (const maps::Zone& zone : zone_list) {
    const int cells = static_cast<int>(maps::ZoneCells(zone.polygon, geometry).size());
    auto it = moments.try_emplace(zone.name, SlotCount(site)).first;
    bool touched = false;
    for (const auto* rows : {&before, &after}) {
      const double sign = rows == &before ? -1.0 : 1.0;
      for (const maps::ZoneMissionSums& row : *rows) {
        if (row.zone != zone.name) continue;
        it->second.Add(maps::SampleOf(row.sums, cells, row.slot, row.t),
                       maps::SlotIsOpen(open, row.slot), sign);
        touched = true;
      }
    }
    if (!touched) continue;
    if (it->second.Empty()) {
      zone_sums.DeleteMoments(site.id, zone.name);  // not rounding leftovers fitted as data
    } else {
      zone_sums.WriteMoments(site.id, zone.name, it->second);
    }
  }
}

std::map<std::string, maps::PresenceMoments> MapStore::Repositories::MomentsFromRows(
    const maps::Site& site, const std::vector<maps::Zone>& zone_list,
    const std::map<std::string, std::vector<MissionZoneSums>>& rows) {
  std::map<std::string, maps::PresenceMoments> out;
  const std::vector<bool> open = maps::OpenSlotsOf(site);
  const geometry::GridGeometry geometry(site.cell_size);
  for (const maps::Zone& zone : zone_list) {
    const auto zone_rows = rows.find(zone.name);
    if (zone_rows == rows.end()) continue;
    const int cells = static_cast<int>(maps::ZoneCells(zone.polygon, geometry).size());
    maps::PresenceMoments& m = out.try_emplace(zone.name, SlotCount(site)).first->second;
    for (const MissionZoneSums& row : zone_rows->second) {
      m.Add(maps::SampleOf(row.sums, cells, row.slot, row.t), maps::SlotIsOpen(open, row.slot));
    }
  }
  return out;
}

void MapStore::Repositories::RebuildZoneMoments(const maps::Site& site,
                                                const std::vector<maps::Zone>& zone_list) {
  for (const maps::Zone& zone : zone_list) zone_sums.DeleteMoments(site.id, zone.name);
  for (const auto& [zone, m] : MomentsFromRows(site, zone_list, zone_sums.Read(site.id))) {
    zone_sums.WriteMoments(site.id, zone, m);
  }
}

std::set<int> MapStore::Repositories::AllSlots(const maps::Site& site) {
  std::set<int> slots;
  for (int slot = 0; slot < SlotCount(site); ++slot) slots.insert(slot);
  return slots;
}

MapStore::Repositories::SlotSumsByZone MapStore::Repositories::ZoneSlotSumsOf(
    const maps::Site& site, const std::vector<maps::Zone>& zone_list, const std::set<int>& slots,
    bool whole_week_dirt) {
  using maps::StoredLayer;
  SlotSumsByZone out;
  if (zone_list.empty()) return out;
  const geometry::GridGeometry geometry(site.cell_size);
  std::vector<std::vector<geometry::CellIndex>> cells;
  for (const maps::Zone& zone : zone_list) cells.push_back(maps::ZoneCells(zone.polygon, geometry));
  for (const int slot : slots) {
    if (slot < 0) continue;
    const maps::TiledLayer observed =
        layers.ReadSlotLayer(site.id, StoredLayer::kObservedSeconds, slot);
    const maps::TiledLayer people =
        layers.ReadSlotLayer(site.id, StoredLayer::kPersonSeconds, slot);
    const maps::TiledLayer floor_seen =
        layers.ReadSlotLayer(site.id, StoredLayer::kDirtObserved, slot);
    const maps::TiledLayer dirty = layers.ReadSlotLayer(site.id, StoredLayer::kDirtDirty, slot);
    for (size_t z = 0; z < zone_list.size(); ++z) {
      maps::ZoneSlotSums& sums = out[zone_list[z].name][slot];
      // A slot never observed has nothing to add up: a big zone's cells are not visited for it.
      if (!observed.tiles().empty())
        maps::AddZonePresence(cells[z], observed, people, &sums.presence);
      if (!floor_seen.tiles().empty()) maps::AddZoneDirt(cells[z], floor_seen, dirty, &sums);
    }
  }
  if (!whole_week_dirt) return out;
  // One read per layer of every slot over the zones' tiles.
  geometry::TileIndex lo{std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  geometry::TileIndex hi{std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::min()};
  for (const auto& zone_cells : cells) {
    for (const geometry::CellIndex& c : zone_cells) {
      const geometry::TileIndex t = geometry::GridGeometry::TileOf(c);
      lo = {std::min(lo.ti, t.ti), std::min(lo.tj, t.tj)};
      hi = {std::max(hi.ti, t.ti), std::max(hi.tj, t.tj)};
    }
  }
  maps::TiledLayer floor_seen(0.0), dirty(0.0);
  for (const auto& [slot, layer] :
       layers.ReadSlotLayers(site.id, StoredLayer::kDirtObserved, lo, hi)) {
    floor_seen.Add(layer);
  }
  for (const auto& [slot, layer] :
       layers.ReadSlotLayers(site.id, StoredLayer::kDirtDirty, lo, hi)) {
    dirty.Add(layer);
  }
  for (size_t z = 0; z < zone_list.size(); ++z) {
    maps::ZoneSlotSums& sums = out[zone_list[z].name][maps::kWholeWeekSlot];
    if (!floor_seen.tiles().empty()) maps::AddZoneDirt(cells[z], floor_seen, dirty, &sums);
  }
  return out;
}

void MapStore::Repositories::UpdateZoneSlotSums(const maps::Site& site,
                                                const std::vector<maps::Zone>& zone_list,
                                                const std::set<int>& slots, bool whole_week_dirt) {
  for (const auto& [zone, by_slot] : ZoneSlotSumsOf(site, zone_list, slots, whole_week_dirt)) {
    for (const auto& [slot, sums] : by_slot) zone_sums.WriteSlotSums(site.id, zone, slot, sums);
  }
}

void MapStore::Repositories::RecomputeZoneSums(const std::string& site_id, const maps::Zone& zone) {
  const maps::Site site = sites.Get(site_id);
  zone_sums.DeleteZone(site_id, zone.name);
  for (const maps::Mission& m : missions.List(site_id)) {
    zone_sums.Insert(m.id, StoredZoneSums(m, {zone}, site));
  }
  RebuildZoneMoments(site, {zone});
  zone_sums.DeleteSlotSums(site_id, zone.name);
  UpdateZoneSlotSums(site, {zone}, AllSlots(site), true);
}

void MapStore::Repositories::FillPendingZoneSums() {
  for (const std::string& site_id : zone_sums.PendingSites()) {
    const maps::Site site = sites.Get(site_id);
    const std::vector<maps::Zone> zone_list = zones.List(site_id);
    for (const maps::Mission& m : missions.List(site_id)) {
      zone_sums.ReplaceMission(m.id, StoredZoneSums(m, zone_list, site));
    }
    RebuildZoneMoments(site, zone_list);
    for (const maps::Zone& zone : zone_list) zone_sums.DeleteSlotSums(site_id, zone.name);
    UpdateZoneSlotSums(site, zone_list, AllSlots(site), true);
    zone_sums.ClearPending(site_id);
  }
}

}  // namespace cleanmap::mapstore
