#include "mapstore/map_store.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "common/errors.h"
#include "maps/dirt_filter.h"
#include "maps/time_slots.h"
#include "mapstore/limits.h"
#include "mapstore/record_blob.h"
#include "mapstore/schema.h"
#include "mapstore/sqlite_db.h"

namespace cleanmap::mapstore {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Finite(double v) { return std::isfinite(v); }

std::string PackPolygon(const std::vector<geometry::Position>& polygon) {
  std::string blob(polygon.size() * 2 * sizeof(double), '\0');
  for (size_t k = 0; k < polygon.size(); ++k) {
    const double v[2] = {polygon[k].x, polygon[k].y};
    std::memcpy(blob.data() + k * sizeof v, v, sizeof v);
  }
  return blob;
}

std::vector<geometry::Position> UnpackPolygon(std::string_view blob) {
  std::vector<geometry::Position> polygon(blob.size() / (2 * sizeof(double)));
  for (size_t k = 0; k < polygon.size(); ++k) {
    double v[2];
    std::memcpy(v, blob.data() + k * sizeof v, sizeof v);
    polygon[k] = {v[0], v[1]};
  }
  return polygon;
}

std::vector<maps::TrackPoint> UnpackTrack(std::string_view blob) {
  std::vector<maps::TrackPoint> points;
  UnpackRecords(blob, &points);
  return points;
}

// Sorts samples by t and drops later duplicates of a key (the first stored wins); same(a, b) is
// only asked for samples with equal t.
template <typename T, typename SameKey>
void SortUnique(std::vector<T>* records, SameKey same) {
  std::stable_sort(records->begin(), records->end(),
                   [](const T& a, const T& b) { return a.t < b.t; });
  std::vector<T> kept;
  kept.reserve(records->size());
  size_t run_start = 0;  // first kept record with the current t
  for (const T& r : *records) {
    if (kept.empty() || kept.back().t != r.t) run_start = kept.size();
    bool duplicate = false;
    for (size_t k = run_start; k < kept.size() && !duplicate; ++k) duplicate = same(kept[k], r);
    if (!duplicate) kept.push_back(r);
  }
  *records = std::move(kept);
}

bool SamePoseKey(const maps::Pose&, const maps::Pose&) {
  return true;
}  // poses are keyed by t alone
bool SameDirtKey(const maps::DirtObservation& a, const maps::DirtObservation& b) {
  return a.x == b.x && a.y == b.y;  // one observation per (t, position)
}

constexpr size_t kChunkRecords = 4096;

// Sorted by t with one point per t (the first given wins, as for every keyed sample).
std::vector<maps::TrackPoint> NormaliseTrack(std::vector<maps::TrackPoint> points) {
  SortUnique(&points, [](const maps::TrackPoint&, const maps::TrackPoint&) { return true; });
  return points;
}

// The message for a sample whose time or position is out of bounds (limits.h), or "".
std::string SampleProblem(double t, double x, double y) {
  if (!ValidInstant(t)) return "a time outside 1970-9999 (or not finite)";
  if (!ValidCoordinate(x) || !ValidCoordinate(y)) {
    return "a position more than 100 km from the map origin (or not finite)";
  }
  return "";
}

void ValidateTracks(std::span<const maps::Track> tracks) {
  for (const maps::Track& track : tracks) {
    if (track.id.empty() || track.id.size() > 128) {
      throw InvalidInput("track id must be 1..128 characters");
    }
    for (size_t k = 0; k < track.points.size(); ++k) {
      const maps::TrackPoint& p = track.points[k];
      if (const std::string problem = SampleProblem(p.t, p.x, p.y); !problem.empty()) {
        throw InvalidInput("track '" + track.id + "' point " + std::to_string(k) + " has " +
                           problem);
      }
    }
  }
}

void ValidatePoses(std::span<const maps::Pose> poses) {
  for (size_t k = 0; k < poses.size(); ++k) {
    const maps::Pose& p = poses[k];
    std::string problem = SampleProblem(p.t, p.x, p.y);
    if (problem.empty() && !Finite(p.yaw)) problem = "a non-finite yaw";
    if (!problem.empty()) throw InvalidInput("pose " + std::to_string(k) + " has " + problem);
  }
}

void ValidateDirt(std::span<const maps::DirtObservation> observations) {
  for (size_t k = 0; k < observations.size(); ++k) {
    const maps::DirtObservation& o = observations[k];
    std::string problem = SampleProblem(o.t, o.x, o.y);
    if (problem.empty() && !Finite(o.score)) problem = "a non-finite score";
    if (!problem.empty()) {
      throw InvalidInput("dirt observation " + std::to_string(k) + " has " + problem);
    }
  }
}

void ValidateSpan(const maps::Mission& m) {
  if (m.start_t && m.end_t) {
    if (*m.end_t < *m.start_t) throw InvalidInput("mission '" + m.id + "' ends before it starts");
    if (*m.end_t - *m.start_t > kMaxMissionSeconds) {
      throw InvalidInput("mission '" + m.id + "' spans " +
                         std::to_string(static_cast<int64_t>((*m.end_t - *m.start_t) / 3600)) +
                         " h; a mission may span at most 48 h");
    }
  }
}

// Cell-wise combination of two fill-0 layers into a NaN-filled result over the union of tiles.
template <typename F>
maps::TiledLayer Combine(const maps::TiledLayer& a, const maps::TiledLayer& b, F f) {
  maps::TiledLayer out(kNaN);
  std::set<geometry::TileIndex> keys;
  for (const auto& [t, tile] : a.tiles()) keys.insert(t);
  for (const auto& [t, tile] : b.tiles()) keys.insert(t);
  static const maps::Tile kZero{};
  for (const geometry::TileIndex& t : keys) {
    const maps::Tile* ta = a.FindTile(t);
    const maps::Tile* tb = b.FindTile(t);
    const maps::Tile& va = ta ? *ta : kZero;
    const maps::Tile& vb = tb ? *tb : kZero;
    maps::Tile& dst = out.MutableTile(t);
    for (int k = 0; k < geometry::kCellsPerTile; ++k) dst[k] = f(va[k], vb[k]);
  }
  return out;
}

bool AllZero(const maps::Tile& tile) {
  return std::all_of(tile.begin(), tile.end(), [](double v) { return v == 0.0; });
}

maps::Mission ReadMissionRow(Statement& s) {
  maps::Mission m;
  m.id = s.ColumnText(0);
  m.site_id = s.ColumnText(1);
  m.robot = s.ColumnText(2);
  if (!s.IsNull(3)) m.start_t = s.ColumnDouble(3);
  if (!s.IsNull(4)) m.end_t = s.ColumnDouble(4);
  m.ended = s.ColumnInt(5) != 0;
  return m;
}

constexpr const char* kMissionColumns = "id, site_id, robot, start_t, end_t, ended";

}  // namespace

void ValidateId(const std::string& id, const char* what) {
  const bool ok = !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
  if (!ok) {
    throw InvalidInput(std::string(what) + " id '" + id +
                       "' must be 1..64 characters of letters, digits, '.', '_' or '-'");
  }
}

MapStore::MapStore(const MapStoreConfig& config) : config_(config) {
  SqliteOptions options;
  options.read_only = config.read_only;
  options.synchronous_full = config.synchronous_full;
  options.busy_timeout_ms = config.busy_timeout_ms;
  db_ = std::make_unique<SqliteDb>(config.path, options);
  if (config.read_only) {
    if (db_->UserVersion() != kSchemaVersion) {
      throw StorageError("database '" + config.path + "' has schema version " +
                         std::to_string(db_->UserVersion()) + "; expected " +
                         std::to_string(kSchemaVersion));
    }
  } else {
    MigrateSchema(*db_);
  }
}

MapStore::~MapStore() = default;

// ---------------------------------------------------------------------------------- sites

void MapStore::CreateSite(const maps::Site& site) {
  ValidateId(site.id, "site");
  if (!(site.cell_size >= 0.01 && site.cell_size <= 10.0)) {
    throw InvalidInput("cell size must be between 0.01 and 10 m");
  }
  const maps::SlotScheme validated(site.timezone, site.slot_minutes);  // throws InvalidInput
  (void)validated;
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  Statement exists = db_->Prepare("SELECT 1 FROM sites WHERE id = ?");
  exists.Bind(1, site.id);
  if (exists.Step()) throw Conflict("site '" + site.id + "' already exists");
  db_->Prepare(
         "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) "
         "VALUES(?, ?, ?, ?, ?, ?)")
      .Bind(1, site.id)
      .Bind(2, site.name.empty() ? site.id : site.name)
      .Bind(3, site.timezone)
      .Bind(4, site.cell_size)
      .Bind(5, site.slot_minutes)
      .Bind(6, config_.clock->Now())
      .Run();
  Commit(tx);
}

std::optional<maps::Site> MapStore::FindSite(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s =
      db_->Prepare("SELECT id, name, timezone, cell_size, slot_minutes FROM sites WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step()) return std::nullopt;
  return maps::Site{s.ColumnText(0), s.ColumnText(1), s.ColumnText(2), s.ColumnDouble(3),
                    static_cast<int>(s.ColumnInt(4))};
}

maps::Site MapStore::GetSite(const std::string& id) {
  std::lock_guard lock(mutex_);
  return GetSiteLocked(id);
}

maps::Site MapStore::GetSiteLocked(const std::string& id) {
  Statement s =
      db_->Prepare("SELECT id, name, timezone, cell_size, slot_minutes FROM sites WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step()) throw NotFound("no site '" + id + "'");
  return maps::Site{s.ColumnText(0), s.ColumnText(1), s.ColumnText(2), s.ColumnDouble(3),
                    static_cast<int>(s.ColumnInt(4))};
}

std::vector<maps::Site> MapStore::ListSites() {
  std::lock_guard lock(mutex_);
  std::vector<maps::Site> sites;
  Statement s =
      db_->Prepare("SELECT id, name, timezone, cell_size, slot_minutes FROM sites ORDER BY id");
  while (s.Step()) {
    sites.push_back(maps::Site{s.ColumnText(0), s.ColumnText(1), s.ColumnText(2), s.ColumnDouble(3),
                               static_cast<int>(s.ColumnInt(4))});
  }
  return sites;
}

// ------------------------------------------------------------------------------- missions

maps::Mission MapStore::GetMissionLocked(const std::string& id) {
  Statement s =
      db_->Prepare(std::string("SELECT ") + kMissionColumns + " FROM missions WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step()) throw NotFound("no mission '" + id + "'");
  return ReadMissionRow(s);
}

void MapStore::UpsertMissionRow(const maps::Mission& m) {
  Statement s = db_->Prepare(
      "INSERT INTO missions(id, site_id, robot, start_t, end_t, ended) VALUES(?, ?, ?, ?, ?, ?) "
      "ON CONFLICT(id) DO UPDATE SET robot = excluded.robot, start_t = excluded.start_t, "
      "end_t = excluded.end_t, ended = excluded.ended");
  s.Bind(1, m.id).Bind(2, m.site_id).Bind(3, m.robot);
  m.start_t ? s.Bind(4, *m.start_t) : s.BindNull(4);
  m.end_t ? s.Bind(5, *m.end_t) : s.BindNull(5);
  s.Bind(6, m.ended ? 1 : 0).Run();
}

void MapStore::CreateMission(const maps::Mission& mission) {
  ValidateId(mission.id, "mission");
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  GetSiteLocked(mission.site_id);
  Statement s = db_->Prepare("SELECT site_id FROM missions WHERE id = ?");
  s.Bind(1, mission.id);
  if (s.Step()) {
    if (s.ColumnText(0) != mission.site_id) {
      throw Conflict("mission '" + mission.id + "' belongs to site '" + s.ColumnText(0) + "'");
    }
    return;  // idempotent: the mission exists as asked
  }
  maps::Mission m = mission;
  m.ended = false;
  m.end_t.reset();
  UpsertMissionRow(m);
  Commit(tx);
}

std::optional<maps::Mission> MapStore::FindMission(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s =
      db_->Prepare(std::string("SELECT ") + kMissionColumns + " FROM missions WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step()) return std::nullopt;
  return ReadMissionRow(s);
}

MissionSummary MapStore::GetMissionSummary(const std::string& id) {
  std::lock_guard lock(mutex_);
  MissionSummary summary;
  summary.mission = GetMissionLocked(id);
  auto count = [&](const char* sql) {
    Statement s = db_->Prepare(sql);
    s.Bind(1, id);
    s.Step();
    return s.ColumnInt(0);
  };
  summary.pose_count = static_cast<int64_t>(ReadPoses(id).size());
  summary.track_count = count("SELECT count(*) FROM tracks WHERE mission_id = ?");
  summary.track_point_count =
      count("SELECT coalesce(sum(point_count), 0) FROM tracks WHERE mission_id = ?");
  summary.dirt_observation_count = static_cast<int64_t>(ReadDirt(id).size());
  summary.detection_count =
      count("SELECT coalesce(sum(count), 0) FROM detection_chunks WHERE mission_id = ?");
  summary.floor_object_count =
      count("SELECT coalesce(sum(count), 0) FROM floor_object_chunks WHERE mission_id = ?");
  return summary;
}

std::vector<maps::Mission> MapStore::ListMissions(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  GetSiteLocked(site_id);
  std::vector<maps::Mission> missions;
  Statement s = db_->Prepare(std::string("SELECT ") + kMissionColumns +
                             " FROM missions WHERE site_id = ? ORDER BY start_t, id");
  s.Bind(1, site_id);
  while (s.Step()) missions.push_back(ReadMissionRow(s));
  return missions;
}

// ------------------------------------------------------------------------------ raw data

template <typename T>
void MapStore::InsertChunks(const char* table, const std::string& mission_id,
                            std::span<const T> records) {
  std::vector<T> sorted(records.begin(), records.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const T& a, const T& b) { return a.t < b.t; });
  Statement s = db_->Prepare(std::string("INSERT OR IGNORE INTO ") + table +
                             "(mission_id, first_t, last_t, count, digest, data) "
                             "VALUES(?, ?, ?, ?, ?, ?)");
  for (size_t begin = 0; begin < sorted.size(); begin += kChunkRecords) {
    const size_t n = std::min(kChunkRecords, sorted.size() - begin);
    const std::span<const T> chunk(sorted.data() + begin, n);
    const std::string blob = PackRecords(chunk);
    s.Bind(1, mission_id).Bind(2, chunk.front().t).Bind(3, chunk.back().t);
    s.Bind(4, static_cast<int64_t>(n)).Bind(5, ChunkDigest(blob)).BindBlob(6, blob).Run();
    s.Reset();
  }
}

template <typename T>
std::vector<T> MapStore::ReadChunks(const char* table, const std::string& mission_id) {
  std::vector<T> records;
  Statement s = db_->Prepare(std::string("SELECT data FROM ") + table +
                             " WHERE mission_id = ? ORDER BY first_t, last_t, count, digest");
  s.Bind(1, mission_id);
  while (s.Step()) UnpackRecords(s.ColumnBlob(0), &records);
  return records;
}

std::vector<maps::Pose> MapStore::ReadPoses(const std::string& mission_id) {
  std::vector<maps::Pose> poses = ReadChunks<maps::Pose>("pose_chunks", mission_id);
  SortUnique(&poses, SamePoseKey);
  return poses;
}

std::vector<maps::DirtObservation> MapStore::ReadDirt(const std::string& mission_id) {
  std::vector<maps::DirtObservation> dirt =
      ReadChunks<maps::DirtObservation>("dirt_chunks", mission_id);
  SortUnique(&dirt, SameDirtKey);
  return dirt;
}

void MapStore::InsertPoses(const std::string& mission_id, std::span<const maps::Pose> poses) {
  InsertChunks("pose_chunks", mission_id, poses);
}

void MapStore::MergeTracks(const std::string& mission_id, std::span<const maps::Track> tracks) {
  // Points of one track may arrive in several calls (or twice): merge by t, first stored wins.
  std::map<std::string, std::vector<maps::TrackPoint>> incoming;
  for (const maps::Track& track : tracks) {
    auto& points = incoming[track.id];
    points.insert(points.end(), track.points.begin(), track.points.end());
  }
  for (auto& [track_id, points] : incoming) {
    std::vector<maps::TrackPoint> merged;
    {
      Statement s = db_->Prepare("SELECT points FROM tracks WHERE mission_id = ? AND track_id = ?");
      s.Bind(1, mission_id).Bind(2, track_id);
      if (s.Step()) merged = UnpackTrack(s.ColumnBlob(0));
    }
    merged.insert(merged.end(), points.begin(), points.end());
    merged = NormaliseTrack(std::move(merged));
    if (merged.empty()) continue;
    db_->Prepare(
           "INSERT OR REPLACE INTO tracks(mission_id, track_id, point_count, t_begin, t_end, "
           "points) VALUES(?, ?, ?, ?, ?, ?)")
        .Bind(1, mission_id)
        .Bind(2, track_id)
        .Bind(3, static_cast<int64_t>(merged.size()))
        .Bind(4, merged.front().t)
        .Bind(5, merged.back().t)
        .BindBlob(6, PackRecords<maps::TrackPoint>(merged))
        .Run();
  }
}

void MapStore::InsertDirt(const std::string& mission_id,
                          std::span<const maps::DirtObservation> observations) {
  InsertChunks("dirt_chunks", mission_id, observations);
}

namespace {

void RequireOpen(const maps::Mission& m) {
  if (m.ended) {
    throw Conflict("mission '" + m.id + "' has ended; re-import it to change its data");
  }
}

}  // namespace

void MapStore::AddPoses(const std::string& mission_id, std::span<const maps::Pose> poses) {
  ValidatePoses(poses);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  RequireOpen(GetMissionLocked(mission_id));
  InsertPoses(mission_id, poses);
  Commit(tx);
}

void MapStore::AddTracks(const std::string& mission_id, std::span<const maps::Track> tracks) {
  ValidateTracks(tracks);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  RequireOpen(GetMissionLocked(mission_id));
  MergeTracks(mission_id, tracks);
  Commit(tx);
}

void MapStore::AddDirtObservations(const std::string& mission_id,
                                   std::span<const maps::DirtObservation> observations) {
  ValidateDirt(observations);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  RequireOpen(GetMissionLocked(mission_id));
  InsertDirt(mission_id, observations);
  Commit(tx);
}

void MapStore::AddFloorFrame(const std::string& mission_id, const maps::Pose& pose,
                             std::span<const maps::DirtObservation> cells,
                             std::span<const maps::FloorObjectSighting> objects) {
  ValidatePoses(std::span<const maps::Pose>(&pose, 1));
  ValidateDirt(cells);
  for (size_t k = 0; k < objects.size(); ++k) {
    const maps::FloorObjectSighting& o = objects[k];
    if (!SampleProblem(o.t, o.x, o.y).empty() || !(o.width >= 0 && o.width < 100) ||
        !(o.length >= 0 && o.length < 100) || !(o.height >= 0 && o.height < 100)) {
      throw InvalidInput("floor object " + std::to_string(k) +
                         " needs a valid time and position and a size within [0, 100) m");
    }
  }
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  RequireOpen(GetMissionLocked(mission_id));
  InsertPoses(mission_id, std::span<const maps::Pose>(&pose, 1));
  InsertDirt(mission_id, cells);
  InsertChunks("floor_object_chunks", mission_id, objects);
  Commit(tx);
}

std::vector<maps::FloorObjectSighting> MapStore::ReadFloorObjects(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  return ReadChunks<maps::FloorObjectSighting>("floor_object_chunks", mission_id);
}

std::vector<maps::Pose> MapStore::ReadMissionPoses(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  return ReadPoses(mission_id);
}

std::vector<maps::Track> MapStore::ReadMissionTracks(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  std::vector<maps::Track> tracks;
  Statement s =
      db_->Prepare("SELECT track_id, points FROM tracks WHERE mission_id = ? ORDER BY track_id");
  s.Bind(1, mission_id);
  while (s.Step()) tracks.push_back({s.ColumnText(0), UnpackTrack(s.ColumnBlob(1))});
  return tracks;
}

namespace {

void ValidateDetections(const std::string& detector, std::span<const maps::Detection> detections) {
  if (detector.empty() || detector.size() > 64) {
    throw InvalidInput("detector name must be 1..64 characters");
  }
  for (size_t k = 0; k < detections.size(); ++k) {
    const maps::Detection& d = detections[k];
    if (!SampleProblem(d.t, d.x, d.y).empty() || !Finite(d.z) ||
        !(d.probability >= 0.0 && d.probability <= 1.0)) {
      throw InvalidInput("detection " + std::to_string(k) +
                         " needs a time in 1970-9999, a position within 100 km, a finite z and "
                         "a probability within [0, 1]");
    }
    const bool sensor_nan =
        std::isnan(d.sensor_x) && std::isnan(d.sensor_y) && std::isnan(d.sensor_yaw);
    if (!sensor_nan && (!SampleProblem(d.t, d.sensor_x, d.sensor_y).empty() ||
                        !Finite(d.sensor_yaw) || std::abs(d.sensor_yaw) > 100.0)) {
      throw InvalidInput("detection " + std::to_string(k) +
                         " has a sensor pose that is not a position within 100 km and a finite "
                         "yaw (radians)");
    }
  }
}

}  // namespace

void MapStore::InsertDetections(const std::string& mission_id, const std::string& detector,
                                std::span<const maps::Detection> detections) {
  std::vector<maps::Detection> sorted(detections.begin(), detections.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const maps::Detection& a, const maps::Detection& b) { return a.t < b.t; });
  Statement s = db_->Prepare(
      "INSERT OR IGNORE INTO detection_chunks(mission_id, detector, first_t, last_t, count, "
      "digest, data, record_fields) VALUES(?, ?, ?, ?, ?, ?, ?, ?)");
  for (size_t begin = 0; begin < sorted.size(); begin += kChunkRecords) {
    const size_t n = std::min(kChunkRecords, sorted.size() - begin);
    const std::span<const maps::Detection> chunk(sorted.data() + begin, n);
    const std::string blob = PackRecords(chunk);
    s.Bind(1, mission_id).Bind(2, detector).Bind(3, chunk.front().t).Bind(4, chunk.back().t);
    s.Bind(5, static_cast<int64_t>(n)).Bind(6, ChunkDigest(blob)).BindBlob(7, blob);
    s.Bind(8, static_cast<int64_t>(RecordFields<maps::Detection>::kCount)).Run();
    s.Reset();
  }
}

void MapStore::AddDetections(const std::string& mission_id, const std::string& detector,
                             std::span<const maps::Detection> detections) {
  ValidateDetections(detector, detections);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  RequireOpen(GetMissionLocked(mission_id));
  InsertDetections(mission_id, detector, detections);
  Commit(tx);
}

void MapStore::AddSensorFrame(const std::string& mission_id, const std::string& detector,
                              const maps::Pose& pose, std::span<const maps::Detection> detections) {
  ValidatePoses(std::span<const maps::Pose>(&pose, 1));
  ValidateDetections(detector, detections);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  RequireOpen(GetMissionLocked(mission_id));
  InsertPoses(mission_id, std::span<const maps::Pose>(&pose, 1));
  InsertDetections(mission_id, detector, detections);
  Commit(tx);
}

std::vector<maps::Detection> MapStore::ReadDetections(const std::string& mission_id,
                                                      const std::string& detector) {
  std::lock_guard lock(mutex_);
  std::vector<maps::Detection> detections;
  Statement s = db_->Prepare(
      "SELECT data, record_fields FROM detection_chunks WHERE mission_id = ? AND detector = ? "
      "ORDER BY first_t, last_t, count, digest");
  s.Bind(1, mission_id).Bind(2, detector);
  while (s.Step()) {
    const int64_t fields = s.ColumnInt(1);
    if (fields == static_cast<int64_t>(RecordFields<maps::Detection>::kCount)) {
      UnpackRecords(s.ColumnBlob(0), &detections);
    } else if (fields == static_cast<int64_t>(RecordFields<DetectionV3>::kCount)) {
      std::vector<DetectionV3> old;
      UnpackRecords(s.ColumnBlob(0), &old);
      for (const auto& d : old) detections.push_back(d.detection);
    } else {
      throw StorageError("detection chunk with " + std::to_string(fields) + " fields per record");
    }
  }
  SortUnique(&detections, [](const maps::Detection& a, const maps::Detection& b) {
    return a.x == b.x && a.y == b.y;
  });
  return detections;
}

std::vector<std::string> MapStore::ListDetectors(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  std::vector<std::string> names;
  Statement s = db_->Prepare(
      "SELECT DISTINCT detector FROM detection_chunks WHERE mission_id = ? ORDER BY detector");
  s.Bind(1, mission_id);
  while (s.Step()) names.push_back(s.ColumnText(0));
  return names;
}

void MapStore::DeleteMissionData(const std::string& mission_id) {
  for (const char* sql :
       {"DELETE FROM pose_chunks WHERE mission_id = ?", "DELETE FROM tracks WHERE mission_id = ?",
        "DELETE FROM dirt_chunks WHERE mission_id = ?",
        "DELETE FROM detection_chunks WHERE mission_id = ?",
        "DELETE FROM floor_object_chunks WHERE mission_id = ?"}) {
    db_->Prepare(sql).Bind(1, mission_id).Run();
  }
}

void MapStore::EndMission(const std::string& mission_id, std::optional<double> end_t,
                          std::span<const maps::Track> tracks, const maps::StaticMap* static_map) {
  if (end_t && !ValidInstant(*end_t)) throw InvalidInput("mission end time must be in 1970-9999");
  ValidateTracks(tracks);
  if (static_map) ValidateStaticMap(*static_map);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  maps::Mission m = GetMissionLocked(mission_id);
  if (!tracks.empty()) MergeTracks(mission_id, tracks);
  if (!end_t) {
    Statement s = db_->Prepare(
        "SELECT max(v) FROM (SELECT max(last_t) AS v FROM pose_chunks WHERE mission_id = ?1 "
        "UNION ALL SELECT max(t_end) FROM tracks WHERE mission_id = ?1 "
        "UNION ALL SELECT max(last_t) FROM dirt_chunks WHERE mission_id = ?1 "
        "UNION ALL SELECT max(last_t) FROM detection_chunks WHERE mission_id = ?1)");
    s.Bind(1, mission_id);
    if (s.Step() && !s.IsNull(0)) end_t = s.ColumnDouble(0);
  }
  if (!m.start_t) {
    Statement s = db_->Prepare(
        "SELECT min(v) FROM (SELECT min(first_t) AS v FROM pose_chunks WHERE mission_id = ?1 "
        "UNION ALL SELECT min(t_begin) FROM tracks WHERE mission_id = ?1 "
        "UNION ALL SELECT min(first_t) FROM dirt_chunks WHERE mission_id = ?1 "
        "UNION ALL SELECT min(first_t) FROM detection_chunks WHERE mission_id = ?1)");
    s.Bind(1, mission_id);
    if (s.Step() && !s.IsNull(0)) m.start_t = s.ColumnDouble(0);
  }
  m.end_t = end_t ? end_t : m.end_t;
  ValidateSpan(m);
  m.ended = true;
  UpsertMissionRow(m);
  if (static_map) PutStaticMapLocked(m.site_id, *static_map);
  RecomputeMission(mission_id);
  Commit(tx);
}

void MapStore::ImportMission(const maps::MissionData& data, const maps::StaticMap* static_map) {
  ValidateId(data.mission.id, "mission");
  if (static_map) ValidateStaticMap(*static_map);
  ValidatePoses(data.poses);
  ValidateTracks(data.tracks);
  ValidateDirt(data.dirt);
  for (const auto& [detector, detections] : data.detections)
    ValidateDetections(detector, detections);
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

  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  GetSiteLocked(m.site_id);
  {
    Statement s = db_->Prepare("SELECT site_id FROM missions WHERE id = ?");
    s.Bind(1, m.id);
    if (s.Step() && s.ColumnText(0) != m.site_id) {
      throw Conflict("mission '" + m.id + "' belongs to site '" + s.ColumnText(0) + "'");
    }
  }
  UpsertMissionRow(m);
  DeleteMissionData(m.id);
  InsertPoses(m.id, data.poses);
  MergeTracks(m.id, data.tracks);
  InsertDirt(m.id, data.dirt);
  for (const auto& [detector, detections] : data.detections) {
    InsertDetections(m.id, detector, detections);
  }
  InsertChunks("floor_object_chunks", m.id,
               std::span<const maps::FloorObjectSighting>(data.floor_objects));
  if (static_map) PutStaticMapLocked(m.site_id, *static_map);
  RecomputeMission(m.id);
  Commit(tx);
}

// ------------------------------------------------------------------------- contributions

void MapStore::RecomputeMission(const std::string& mission_id) {
  const maps::Mission m = GetMissionLocked(mission_id);
  const maps::Site site = GetSiteLocked(m.site_id);
  maps::MissionRecord record;
  record.site = &site;
  record.start_t = m.start_t;
  record.end_t = m.end_t;
  record.poses = ReadPoses(mission_id);
  {
    Statement s = db_->Prepare("SELECT points FROM tracks WHERE mission_id = ? ORDER BY track_id");
    s.Bind(1, mission_id);
    while (s.Step()) record.tracks.push_back(UnpackTrack(s.ColumnBlob(0)));
  }
  record.dirt = ReadDirt(mission_id);
  // The site's static map as it stands now decides what the robot could see; missions computed
  // before the map existed keep their plain footprints until they are recomputed.
  const std::optional<maps::StaticMap> static_map = GetStaticMapLocked(m.site_id);
  if (static_map) record.static_map = &*static_map;
  const maps::MissionContribution fresh =
      maps::ComputeMissionContribution(mission_id, record, config_.human);
  StoreContribution(site.id, mission_id, fresh);
}

// Replaces the mission's stored contribution by `fresh`; the slot aggregates move by exactly the
// difference.
void MapStore::StoreContribution(const std::string& site_id, const std::string& mission_id,
                                 const maps::MissionContribution& fresh) {
  // delta = fresh - stored, per slot-layer tile; the aggregate moves by exactly the delta.
  using TileKey = std::tuple<int, int, int32_t, int32_t>;  // layer, slot, ti, tj
  std::map<TileKey, maps::Tile> delta;
  {
    Statement s = db_->Prepare(
        "SELECT layer, slot, ti, tj, data FROM mission_tiles WHERE mission_id = ? AND slot >= 0");
    s.Bind(1, mission_id);
    maps::Tile old;
    while (s.Step()) {
      maps::DecodeTile(s.ColumnBlob(4), &old);
      maps::Tile& d =
          delta
              .try_emplace(TileKey{
                  static_cast<int>(s.ColumnInt(0)), static_cast<int>(s.ColumnInt(1)),
                  static_cast<int32_t>(s.ColumnInt(2)), static_cast<int32_t>(s.ColumnInt(3))})
              .first->second;
      for (int k = 0; k < geometry::kCellsPerTile; ++k) d[k] -= old[k];
    }
  }
  for (const auto& [key, layer] : fresh) {
    if (key.second == maps::kMissionOnlySlot) continue;
    for (const auto& [t, tile] : layer.tiles()) {
      maps::Tile& d =
          delta.try_emplace(TileKey{static_cast<int>(key.first), key.second, t.ti, t.tj})
              .first->second;
      for (int k = 0; k < geometry::kCellsPerTile; ++k) d[k] += tile[k];
    }
  }
  for (const auto& [key, d] : delta) {
    if (AllZero(d)) continue;
    const auto& [layer, slot, ti, tj] = key;
    maps::Tile aggregate{};
    {
      Statement s = db_->Prepare(
          "SELECT data FROM slot_tiles WHERE site_id = ? AND layer = ? AND slot = ? AND ti = ? "
          "AND tj = ?");
      s.Bind(1, site_id).Bind(2, layer).Bind(3, slot).Bind(4, ti).Bind(5, tj);
      if (s.Step()) maps::DecodeTile(s.ColumnBlob(0), &aggregate);
    }
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      aggregate[k] += d[k];
      // Removing a contribution can leave rounding residue where nothing remains: a cell
      // must not look observed because of 1e-17 s.
      if (std::abs(aggregate[k]) < 1e-9) aggregate[k] = 0.0;
    }
    db_->Prepare(
           "INSERT OR REPLACE INTO slot_tiles(site_id, layer, slot, ti, tj, data) "
           "VALUES(?, ?, ?, ?, ?, ?)")
        .Bind(1, site_id)
        .Bind(2, layer)
        .Bind(3, slot)
        .Bind(4, ti)
        .Bind(5, tj)
        .BindBlob(6, maps::EncodeTile(aggregate))
        .Run();
  }

  BumpDataVersion(site_id);
  db_->Prepare("DELETE FROM mission_tiles WHERE mission_id = ?").Bind(1, mission_id).Run();
  Statement insert = db_->Prepare(
      "INSERT INTO mission_tiles(mission_id, layer, slot, ti, tj, data) VALUES(?, ?, ?, ?, ?, ?)");
  for (const auto& [key, layer] : fresh) {
    for (const auto& [t, tile] : layer.tiles()) {
      if (key.second != maps::kMissionOnlySlot && AllZero(tile)) continue;
      insert.Bind(1, mission_id).Bind(2, static_cast<int>(key.first)).Bind(3, key.second);
      insert.Bind(4, t.ti);
      insert.Bind(5, t.tj).BindBlob(6, maps::EncodeTile(tile)).Run();
      insert.Reset();
    }
  }
}

// -------------------------------------------------------------------------------- layers

maps::TiledLayer MapStore::ReadSlotLayer(const std::string& site_id, maps::StoredLayer layer,
                                         int slot) {
  std::lock_guard lock(mutex_);
  maps::TiledLayer out(0.0);
  Statement s = db_->Prepare(
      "SELECT ti, tj, data FROM slot_tiles WHERE site_id = ? AND layer = ? AND slot = ?");
  s.Bind(1, site_id).Bind(2, static_cast<int>(layer)).Bind(3, slot);
  while (s.Step()) {
    maps::DecodeTile(s.ColumnBlob(2), &out.MutableTile({static_cast<int32_t>(s.ColumnInt(0)),
                                                        static_cast<int32_t>(s.ColumnInt(1))}));
  }
  return out;
}

maps::TiledLayer MapStore::ReadMissionLayer(const std::string& mission_id,
                                            maps::StoredLayer layer) {
  std::lock_guard lock(mutex_);
  const bool state_layer = !maps::IsSlotLayer(layer);
  maps::TiledLayer out(state_layer ? kNaN : 0.0);
  Statement s =
      db_->Prepare("SELECT ti, tj, data FROM mission_tiles WHERE mission_id = ? AND layer = ?");
  s.Bind(1, mission_id).Bind(2, static_cast<int>(layer));
  maps::Tile tile;
  while (s.Step()) {
    maps::DecodeTile(s.ColumnBlob(2), &tile);
    maps::Tile& dst = out.MutableTile(
        {static_cast<int32_t>(s.ColumnInt(0)), static_cast<int32_t>(s.ColumnInt(1))});
    if (state_layer) {
      dst = tile;  // one slot (-1) only
    } else {
      for (int k = 0; k < geometry::kCellsPerTile; ++k) dst[k] += tile[k];
    }
  }
  return out;
}

maps::TiledLayer MapStore::QueryLayer(const std::string& site_id, maps::LayerName layer,
                                      const LayerSelector& which) {
  const maps::Site site = GetSite(site_id);
  if (which.instant()) {
    throw InvalidInput(
        "the presence layer for an instant is predicted by planning::CellPresenceLayers, not "
        "stored");
  }
  const int* slot = which.slot();
  const std::string* mission_id = which.mission_id();
  if (slot) {
    const int slot_count = maps::kMinutesPerWeek / site.slot_minutes;
    if (*slot < 0 || *slot >= slot_count) {
      throw InvalidInput("slot " + std::to_string(*slot) + " is outside 0.." +
                         std::to_string(slot_count - 1));
    }
  } else {
    const auto m = FindMission(*mission_id);
    if (!m || m->site_id != site_id) {
      throw NotFound("no mission '" + *mission_id + "' at site '" + site_id + "'");
    }
  }
  auto read = [&](maps::StoredLayer l) {
    return slot ? ReadSlotLayer(site_id, l, *slot) : ReadMissionLayer(*mission_id, l);
  };
  auto known_where_observed = [&](maps::StoredLayer value_layer) {
    return Combine(read(value_layer), read(maps::StoredLayer::kObservedSeconds),
                   [](double v, double observed) { return observed > 0 || v > 0 ? v : kNaN; });
  };
  switch (layer) {
    case maps::LayerName::kPasses:
      return known_where_observed(maps::StoredLayer::kPasses);
    case maps::LayerName::kPersonSeconds:
      return known_where_observed(maps::StoredLayer::kPersonSeconds);
    case maps::LayerName::kObservedSeconds:
      return Combine(read(maps::StoredLayer::kObservedSeconds), maps::TiledLayer(),
                     [](double v, double) { return v > 0 ? v : kNaN; });
    case maps::LayerName::kPresence:
      return Combine(
          read(maps::StoredLayer::kPersonSeconds), read(maps::StoredLayer::kObservedSeconds),
          [](double ps, double observed) { return observed > 0 ? ps / observed : kNaN; });
    case maps::LayerName::kDirt:
      if (mission_id) return read(maps::StoredLayer::kDirtState);
      return Combine(
          read(maps::StoredLayer::kDirtDirty), read(maps::StoredLayer::kDirtObserved),
          [](double dirty, double observed) { return observed > 0 ? dirty / observed : kNaN; });
    case maps::LayerName::kDirtObserved:
      return Combine(read(maps::StoredLayer::kDirtObserved), maps::TiledLayer(),
                     [](double v, double) { return v > 0 ? v : kNaN; });
    case maps::LayerName::kDirtDirty:
      return Combine(read(maps::StoredLayer::kDirtDirty), read(maps::StoredLayer::kDirtObserved),
                     [](double v, double observed) { return observed > 0 ? v : kNaN; });
    case maps::LayerName::kDirtScore:
      if (!mission_id) {
        throw InvalidInput("dirt_score is kept per mission only; ask with a mission");
      }
      return read(maps::StoredLayer::kDirtScore);
  }
  throw InvalidInput("unknown layer");
}

// --------------------------------------------------------------------------------- zones

void MapStore::PutZone(const std::string& site_id, const maps::Zone& zone) {
  if (zone.name.empty() || zone.name.size() > 128) {
    throw InvalidInput("zone name must be 1..128 characters");
  }
  if (zone.polygon.size() < 3) {
    throw InvalidInput("zone '" + zone.name + "' needs at least 3 vertices, got " +
                       std::to_string(zone.polygon.size()));
  }
  double twice_area = 0.0;
  for (size_t k = 0; k < zone.polygon.size(); ++k) {
    const geometry::Position& a = zone.polygon[k];
    const geometry::Position& b = zone.polygon[(k + 1) % zone.polygon.size()];
    if (!Finite(a.x) || !Finite(a.y)) {
      throw InvalidInput("zone '" + zone.name + "' vertex " + std::to_string(k) + " is not finite");
    }
    twice_area += a.x * b.y - b.x * a.y;
  }
  if (twice_area == 0.0) throw InvalidInput("zone '" + zone.name + "' has zero area");
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  GetSiteLocked(site_id);
  db_->Prepare("INSERT OR REPLACE INTO zones(site_id, name, polygon) VALUES(?, ?, ?)")
      .Bind(1, site_id)
      .Bind(2, zone.name)
      .BindBlob(3, PackPolygon(zone.polygon))
      .Run();
  BumpDataVersion(site_id);
  Commit(tx);
}

std::vector<maps::Zone> MapStore::ListZones(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  GetSiteLocked(site_id);
  std::vector<maps::Zone> zones;
  Statement s = db_->Prepare("SELECT name, polygon FROM zones WHERE site_id = ? ORDER BY name");
  s.Bind(1, site_id);
  while (s.Step()) zones.push_back({s.ColumnText(0), UnpackPolygon(s.ColumnBlob(1))});
  return zones;
}

bool MapStore::DeleteZone(const std::string& site_id, const std::string& name) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  GetSiteLocked(site_id);
  db_->Prepare("DELETE FROM zones WHERE site_id = ? AND name = ?")
      .Bind(1, site_id)
      .Bind(2, name)
      .Run();
  const bool deleted = db_->Changes() > 0;
  if (deleted) BumpDataVersion(site_id);
  Commit(tx);
  return deleted;
}

void MapStore::Commit(Transaction& tx) {
  tx.Commit();
  write_generation_.fetch_add(1, std::memory_order_release);
}

void MapStore::BumpDataVersion(const std::string& site_id) {
  db_->Prepare("UPDATE sites SET data_version = data_version + 1 WHERE id = ?")
      .Bind(1, site_id)
      .Run();
}

int64_t MapStore::DataVersion(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  Statement s = db_->Prepare("SELECT data_version FROM sites WHERE id = ?");
  s.Bind(1, site_id);
  if (!s.Step()) throw NotFound("no site '" + site_id + "'");
  return s.ColumnInt(0);
}

std::map<int, maps::TiledLayer> MapStore::ReadSlotLayers(const std::string& site_id,
                                                         maps::StoredLayer layer,
                                                         geometry::TileIndex min,
                                                         geometry::TileIndex max) {
  std::lock_guard lock(mutex_);
  std::map<int, maps::TiledLayer> layers;
  Statement s = db_->Prepare(
      "SELECT slot, ti, tj, data FROM slot_tiles WHERE site_id = ? AND layer = ? "
      "AND ti BETWEEN ? AND ? AND tj BETWEEN ? AND ?");
  s.Bind(1, site_id).Bind(2, static_cast<int>(layer)).Bind(3, min.ti).Bind(4, max.ti);
  s.Bind(5, min.tj).Bind(6, max.tj);
  while (s.Step()) {
    maps::TiledLayer& out = layers[static_cast<int>(s.ColumnInt(0))];
    maps::DecodeTile(s.ColumnBlob(3), &out.MutableTile({static_cast<int32_t>(s.ColumnInt(1)),
                                                        static_cast<int32_t>(s.ColumnInt(2))}));
  }
  return layers;
}

std::map<std::pair<std::string, int>, maps::TiledLayer> MapStore::ReadMissionSlotLayers(
    const std::string& site_id, maps::StoredLayer layer, geometry::TileIndex min,
    geometry::TileIndex max) {
  std::lock_guard lock(mutex_);
  std::map<std::pair<std::string, int>, maps::TiledLayer> layers;
  Statement s = db_->Prepare(
      "SELECT t.mission_id, t.slot, t.ti, t.tj, t.data FROM mission_tiles t "
      "JOIN missions m ON m.id = t.mission_id WHERE m.site_id = ? AND t.layer = ? "
      "AND t.slot >= 0 AND t.ti BETWEEN ? AND ? AND t.tj BETWEEN ? AND ?");
  s.Bind(1, site_id).Bind(2, static_cast<int>(layer)).Bind(3, min.ti).Bind(4, max.ti);
  s.Bind(5, min.tj).Bind(6, max.tj);
  while (s.Step()) {
    maps::TiledLayer& out = layers[{s.ColumnText(0), static_cast<int>(s.ColumnInt(1))}];
    maps::DecodeTile(s.ColumnBlob(4), &out.MutableTile({static_cast<int32_t>(s.ColumnInt(2)),
                                                        static_cast<int32_t>(s.ColumnInt(3))}));
  }
  return layers;
}

void MapStore::CreateToken(const TokenRecord& token) {
  if (token.name.empty() || token.name.size() > 128) {
    throw InvalidInput("token name must be 1..128 characters");
  }
  if (token.role != "robot" && token.role != "operator" && token.role != "viewer") {
    throw InvalidInput("token role must be robot, operator or viewer, not '" + token.role + "'");
  }
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  Statement exists = db_->Prepare("SELECT 1 FROM tokens WHERE name = ?");
  exists.Bind(1, token.name);
  if (exists.Step()) throw Conflict("a token named '" + token.name + "' exists");
  db_->Prepare("INSERT INTO tokens(name, role, hash, created_at) VALUES(?, ?, ?, ?)")
      .Bind(1, token.name)
      .Bind(2, token.role)
      .BindBlob(3, token.hash)
      .Bind(4, config_.clock->Now())
      .Run();
  Commit(tx);
}

bool MapStore::RevokeToken(const std::string& name) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  db_->Prepare("UPDATE tokens SET revoked_at = ? WHERE name = ? AND revoked_at IS NULL")
      .Bind(1, config_.clock->Now())
      .Bind(2, name)
      .Run();
  const bool revoked = db_->Changes() > 0;
  Commit(tx);
  return revoked;
}

std::vector<TokenRecord> MapStore::ListTokens() {
  std::lock_guard lock(mutex_);
  std::vector<TokenRecord> tokens;
  Statement s =
      db_->Prepare("SELECT name, role, hash, created_at, revoked_at FROM tokens ORDER BY name");
  while (s.Step()) {
    tokens.push_back({s.ColumnText(0), s.ColumnText(1), std::string(s.ColumnBlob(2)),
                      s.ColumnDouble(3), !s.IsNull(4)});
  }
  return tokens;
}

void MapStore::CheckWritable() {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);  // BEGIN IMMEDIATE; rolled back on scope exit
  db_->Exec("UPDATE sites SET data_version = data_version WHERE 0");
}

std::string MapStore::IntegrityCheck() {
  std::lock_guard lock(mutex_);
  Statement s = db_->Prepare("PRAGMA integrity_check");
  std::string report;
  while (s.Step()) {
    if (!report.empty()) report += "\n";
    report += s.ColumnText(0);
  }
  return report;
}

}  // namespace cleanmap::mapstore
