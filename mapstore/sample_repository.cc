#include "mapstore/sample_repository.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/errors.h"
#include "mapstore/database.h"
#include "mapstore/limits.h"
#include "mapstore/record_blob.h"
#include "mapstore/store_util.h"

namespace cleanmap::mapstore {
namespace {

// Records per row of a chunk table (record_blob.h).
constexpr size_t kChunkRecords = 4096;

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

// Poses are keyed by t alone.
bool SamePoseKey(const maps::Pose&, const maps::Pose&) { return true; }
bool SameDirtKey(const maps::DirtObservation& a, const maps::DirtObservation& b) {
  return a.x == b.x && a.y == b.y;  // one observation per (t, position)
}

std::vector<maps::TrackPoint> UnpackTrack(std::string_view blob) {
  std::vector<maps::TrackPoint> points;
  UnpackRecords(blob, &points);
  return points;
}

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

}  // namespace

// ----------------------------------------------------------------------------- validation

void ValidateTracks(std::span<const maps::Track> tracks) {
  for (const maps::Track& track : tracks) {
    if (track.id.empty() || track.id.size() > 128) {
      throw InvalidInput("track id must be 1..128 characters");
    }
    if (track.id.find('\0') != std::string::npos) {  // PostgreSQL's text would end there
      throw InvalidInput("track id must not contain a NUL character");
    }
    if (track.id.find('\0') != std::string::npos) {  // PostgreSQL's text would end there
      throw InvalidInput("track id must not contain a NUL character");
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
    if (problem.empty() && !(o.samples >= 1 && o.samples <= kMaxDirtSamples)) {
      problem = "samples outside 1.." + std::to_string(kMaxDirtSamples);
    }
    if (!problem.empty()) {
      throw InvalidInput("dirt observation " + std::to_string(k) + " has " + problem);
    }
  }
}

void ValidateDetections(const std::string& detector, std::span<const maps::Detection> detections) {
  if (detector.empty() || detector.size() > 64) {
    throw InvalidInput("detector name must be 1..64 characters");
  }
  if (detector.find('\0') != std::string::npos) {
    throw InvalidInput("detector name must not contain a NUL character");
  }
  if (detector.find('\0') != std::string::npos) {
    throw InvalidInput("detector name must not contain a NUL character");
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
    // Unknown (NaN) or plausible: a height up to 3 m, reflectivity on the 0-255 scale.
    auto unknown_or = [](double v, double hi) { return std::isnan(v) || (v >= 0.0 && v <= hi); };
    if (!unknown_or(d.height, 3.0) || !unknown_or(d.legs_reflectivity, 255.0) ||
        !unknown_or(d.torso_reflectivity, 255.0)) {
      throw InvalidInput("detection " + std::to_string(k) +
                         " has an appearance out of range (height 0-3 m, reflectivity 0-255)");
    }
  }
}

void ValidateFloorObjects(std::span<const maps::FloorObjectSighting> objects) {
  for (size_t k = 0; k < objects.size(); ++k) {
    const maps::FloorObjectSighting& o = objects[k];
    if (!SampleProblem(o.t, o.x, o.y).empty() || !(o.width >= 0 && o.width < 100) ||
        !(o.length >= 0 && o.length < 100) || !(o.height >= 0 && o.height < 100)) {
      throw InvalidInput("floor object " + std::to_string(k) +
                         " needs a valid time and position and a size within [0, 100) m");
    }
  }
}

// -------------------------------------------------------------------------------- chunks

template <typename T>
void SampleRepository::InsertChunks(const char* table, const std::string& mission_id,
                                    std::span<const T> records, bool record_width) {
  std::vector<T> sorted(records.begin(), records.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const T& a, const T& b) { return a.t < b.t; });
  Statement s = db_.Prepare(std::string("INSERT INTO ") + table +
                            (record_width ? "(mission_id, first_t, last_t, count, digest, data, "
                                            "record_fields) VALUES(?, ?, ?, ?, ?, ?, ?)"
                                          : "(mission_id, first_t, last_t, count, digest, data) "
                                            "VALUES(?, ?, ?, ?, ?, ?)") +
                            " ON CONFLICT DO NOTHING");
  for (size_t begin = 0; begin < sorted.size(); begin += kChunkRecords) {
    const size_t n = std::min(kChunkRecords, sorted.size() - begin);
    const std::span<const T> chunk(sorted.data() + begin, n);
    const std::string blob = PackRecords(chunk);
    s.Bind(1, mission_id).Bind(2, chunk.front().t).Bind(3, chunk.back().t);
    s.Bind(4, static_cast<int64_t>(n)).Bind(5, ChunkDigest(blob)).BindBlob(6, blob);
    if (record_width) s.Bind(7, static_cast<int64_t>(RecordFields<T>::kCount));
    s.Run();
    s.Reset();
  }
}

template <typename T>
std::vector<T> SampleRepository::ReadChunks(const char* table, const std::string& mission_id) {
  std::vector<T> records;
  Statement s = db_.Prepare(std::string("SELECT data FROM ") + table +
                            " WHERE mission_id = ? ORDER BY first_t, last_t, count, digest");
  s.Bind(1, mission_id);
  while (s.Step()) UnpackRecords(s.ColumnBlob(0), &records);
  return records;
}

// -------------------------------------------------------------------------------- writes

void SampleRepository::InsertPoses(const std::string& mission_id,
                                   std::span<const maps::Pose> poses) {
  InsertChunks("pose_chunks", mission_id, poses);
}

namespace {

// Two points of one track at the same time and different places: two writers disagree, and
// keeping either silently would lose the other's. An identical point is a retry, and is fine.
void RequireNoConflictingPoints(const std::string& track_id, std::vector<maps::TrackPoint> points) {
  std::stable_sort(points.begin(), points.end(),
                   [](const maps::TrackPoint& a, const maps::TrackPoint& b) { return a.t < b.t; });
  for (size_t k = 1; k < points.size(); ++k) {
    const maps::TrackPoint& a = points[k - 1];
    const maps::TrackPoint& b = points[k];
    if (a.t == b.t && (a.x != b.x || a.y != b.y)) {
      throw Conflict("track '" + track_id + "' already has a point at t = " + std::to_string(a.t) +
                         " in another place",
                     "track-point-exists");
    }
  }
}

}  // namespace

void SampleRepository::MergeTracks(const std::string& mission_id,
                                   std::span<const maps::Track> tracks) {
  // Points of one track may arrive in several calls (or twice): merged by t. A point sent again
  // is dropped; one at a stored time but elsewhere is a Conflict (nothing of the call is kept).
  std::map<std::string, std::vector<maps::TrackPoint>> incoming;
  for (const maps::Track& track : tracks) {
    auto& points = incoming[track.id];
    points.insert(points.end(), track.points.begin(), track.points.end());
  }
  for (auto& [track_id, points] : incoming) {
    std::vector<maps::TrackPoint> merged;
    {
      Statement s = db_.Prepare("SELECT points FROM tracks WHERE mission_id = ? AND track_id = ?");
      s.Bind(1, mission_id).Bind(2, track_id);
      if (s.Step()) merged = UnpackTrack(s.ColumnBlob(0));
    }
    merged.insert(merged.end(), points.begin(), points.end());
    RequireNoConflictingPoints(track_id, merged);
    merged = NormaliseTrack(std::move(merged));
    if (merged.empty()) continue;
    db_.Prepare(
           "INSERT INTO tracks(mission_id, track_id, point_count, t_begin, t_end, points) "
           "VALUES(?, ?, ?, ?, ?, ?) ON CONFLICT(mission_id, track_id) DO UPDATE SET "
           "point_count = excluded.point_count, t_begin = excluded.t_begin, "
           "t_end = excluded.t_end, points = excluded.points")
        .Bind(1, mission_id)
        .Bind(2, track_id)
        .Bind(3, static_cast<int64_t>(merged.size()))
        .Bind(4, merged.front().t)
        .Bind(5, merged.back().t)
        .BindBlob(6, PackRecords<maps::TrackPoint>(merged))
        .Run();
  }
}

void SampleRepository::InsertDirt(const std::string& mission_id,
                                  std::span<const maps::DirtObservation> observations) {
  InsertChunks("dirt_chunks", mission_id, observations, /*record_width=*/true);
}

// Like InsertChunks, with the detector and the record width (schema version 3 stored fewer
// fields per detection) in each row.
void SampleRepository::InsertDetections(const std::string& mission_id, const std::string& detector,
                                        std::span<const maps::Detection> detections) {
  std::vector<maps::Detection> sorted(detections.begin(), detections.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const maps::Detection& a, const maps::Detection& b) { return a.t < b.t; });
  Statement s = db_.Prepare(
      "INSERT INTO detection_chunks(mission_id, detector, first_t, last_t, count, digest, data, "
      "record_fields) VALUES(?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT DO NOTHING");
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

void SampleRepository::InsertFloorObjects(const std::string& mission_id,
                                          std::span<const maps::FloorObjectSighting> objects) {
  InsertChunks("floor_object_chunks", mission_id, objects);
}

void SampleRepository::DeleteMissionData(const std::string& mission_id) {
  for (const char* sql :
       {"DELETE FROM pose_chunks WHERE mission_id = ?", "DELETE FROM tracks WHERE mission_id = ?",
        "DELETE FROM dirt_chunks WHERE mission_id = ?",
        "DELETE FROM detection_chunks WHERE mission_id = ?",
        "DELETE FROM floor_object_chunks WHERE mission_id = ?"}) {
    db_.Prepare(sql).Bind(1, mission_id).Run();
  }
}

void SampleRepository::DeleteTracksAndDetections(const std::string& mission_id) {
  for (const char* sql : {"DELETE FROM tracks WHERE mission_id = ?",
                          "DELETE FROM detection_chunks WHERE mission_id = ?"}) {
    db_.Prepare(sql).Bind(1, mission_id).Run();
  }
}

// --------------------------------------------------------------------------------- reads

std::vector<maps::Pose> SampleRepository::ReadPoses(const std::string& mission_id) {
  std::vector<maps::Pose> poses = ReadChunks<maps::Pose>("pose_chunks", mission_id);
  SortUnique(&poses, SamePoseKey);
  return poses;
}

namespace {

// One older layout of a chunk `fields` wide, if it is that one: its records, as today's.
template <typename T, typename Old>
bool UnpackOlderLayout(std::string_view blob, int64_t fields, std::vector<T>* out) {
  if (fields != static_cast<int64_t>(RecordFields<Old>::kCount)) return false;
  std::vector<Old> old;
  UnpackRecords(blob, &old);
  for (const Old& o : old) out->push_back(o.record);
  return true;
}

// A chunk of a table whose records gained fields over schema versions: today's layout, or one of
// the `Old` ones its record_fields names; any other width is a damaged file.
template <typename T, typename... Old>
void UnpackAnyLayout(std::string_view blob, int64_t fields, const char* what, std::vector<T>* out) {
  if (fields == static_cast<int64_t>(RecordFields<T>::kCount)) {
    UnpackRecords(blob, out);
  } else if (!(UnpackOlderLayout<T, Old>(blob, fields, out) || ...)) {
    throw StorageError(std::string(what) + " chunk with " + std::to_string(fields) +
                       " fields per record");
  }
}

}  // namespace

std::vector<maps::DirtObservation> SampleRepository::ReadDirt(const std::string& mission_id) {
  std::vector<maps::DirtObservation> dirt;
  Statement s = db_.Prepare(
      "SELECT data, record_fields FROM dirt_chunks WHERE mission_id = ? "
      "ORDER BY first_t, last_t, count, digest");
  s.Bind(1, mission_id);
  while (s.Step()) {
    UnpackAnyLayout<maps::DirtObservation, DirtObservationV6>(s.ColumnBlob(0), s.ColumnInt(1),
                                                              "dirt", &dirt);
  }
  SortUnique(&dirt, SameDirtKey);
  return dirt;
}

std::vector<maps::Detection> SampleRepository::ReadDetections(const std::string& mission_id,
                                                              const std::string& detector) {
  std::vector<maps::Detection> detections;
  Statement s = db_.Prepare(
      "SELECT data, record_fields FROM detection_chunks WHERE mission_id = ? AND detector = ? "
      "ORDER BY first_t, last_t, count, digest");
  s.Bind(1, mission_id).Bind(2, detector);
  while (s.Step()) {
    UnpackAnyLayout<maps::Detection, DetectionV4, DetectionV3>(s.ColumnBlob(0), s.ColumnInt(1),
                                                               "detection", &detections);
  }
  SortUnique(&detections, [](const maps::Detection& a, const maps::Detection& b) {
    return a.x == b.x && a.y == b.y;
  });
  return detections;
}

std::vector<maps::FloorObjectSighting> SampleRepository::ReadFloorObjects(
    const std::string& mission_id) {
  return ReadChunks<maps::FloorObjectSighting>("floor_object_chunks", mission_id);
}

std::vector<maps::Track> SampleRepository::ReadTracks(const std::string& mission_id) {
  std::vector<maps::Track> tracks;
  Statement s =
      db_.Prepare("SELECT track_id, points FROM tracks WHERE mission_id = ? ORDER BY track_id");
  s.Bind(1, mission_id);
  while (s.Step()) tracks.push_back({s.ColumnText(0), UnpackTrack(s.ColumnBlob(1))});
  return tracks;
}

std::vector<std::vector<maps::TrackPoint>> SampleRepository::ReadTrackPoints(
    const std::string& mission_id) {
  std::vector<std::vector<maps::TrackPoint>> tracks;
  Statement s = db_.Prepare("SELECT points FROM tracks WHERE mission_id = ? ORDER BY track_id");
  s.Bind(1, mission_id);
  while (s.Step()) tracks.push_back(UnpackTrack(s.ColumnBlob(0)));
  return tracks;
}

std::vector<std::string> SampleRepository::ListDetectors(const std::string& mission_id) {
  std::vector<std::string> names;
  Statement s = db_.Prepare(
      "SELECT DISTINCT detector FROM detection_chunks WHERE mission_id = ? ORDER BY detector");
  s.Bind(1, mission_id);
  while (s.Step()) names.push_back(s.ColumnText(0));
  return names;
}

std::optional<std::pair<double, double>> SampleRepository::TimeSpan(const std::string& mission_id) {
  Statement s = db_.Prepare(
      "SELECT min(lo), max(hi) FROM ("
      "SELECT min(first_t) AS lo, max(last_t) AS hi FROM pose_chunks WHERE mission_id = ?1 "
      "UNION ALL SELECT min(t_begin), max(t_end) FROM tracks WHERE mission_id = ?1 "
      "UNION ALL SELECT min(first_t), max(last_t) FROM dirt_chunks WHERE mission_id = ?1 "
      "UNION ALL SELECT min(first_t), max(last_t) FROM detection_chunks WHERE mission_id = ?1) AS "
      "spans");
  s.Bind(1, mission_id);
  if (!s.Step() || s.IsNull(0)) return std::nullopt;
  return std::pair{s.ColumnDouble(0), s.ColumnDouble(1)};
}

}  // namespace cleanmap::mapstore
