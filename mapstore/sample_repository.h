// A mission's raw data: robot poses, dirt observations, people detections and floor objects in
// chunk tables (record_blob.h), and tracks as one row each whose points are merged by time.
// Samples are keyed (poses by t, dirt by t and position, detections by t and position, track
// points by track and t); duplicates are dropped on read, the first stored winning.
// The validators say which samples the store accepts (limits.h). mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "maps/mission_data.h"

namespace cleanmap::mapstore {

class Database;

// Each throws InvalidInput naming the first sample out of bounds.
void ValidatePoses(std::span<const maps::Pose> poses);
void ValidateTracks(std::span<const maps::Track> tracks);
void ValidateDirt(std::span<const maps::DirtObservation> observations);
void ValidateDetections(const std::string& detector, std::span<const maps::Detection> detections);
void ValidateFloorObjects(std::span<const maps::FloorObjectSighting> objects);

class SampleRepository {
 public:
  explicit SampleRepository(Database& db) : db_(db) {}

  void InsertPoses(const std::string& mission_id, std::span<const maps::Pose> poses);
  // Merges each track's points into its stored ones (by t, the first stored wins).
  void MergeTracks(const std::string& mission_id, std::span<const maps::Track> tracks);
  void InsertDirt(const std::string& mission_id,
                  std::span<const maps::DirtObservation> observations);
  void InsertDetections(const std::string& mission_id, const std::string& detector,
                        std::span<const maps::Detection> detections);
  void InsertFloorObjects(const std::string& mission_id,
                          std::span<const maps::FloorObjectSighting> objects);
  // Everything above stored for the mission (not its row, nor its layers).
  void DeleteMissionData(const std::string& mission_id);
  // What tells of people (retention): its trajectories and detections.
  void DeleteTracksAndDetections(const std::string& mission_id);

  // By time, without duplicates.
  std::vector<maps::Pose> ReadPoses(const std::string& mission_id);
  std::vector<maps::DirtObservation> ReadDirt(const std::string& mission_id);
  std::vector<maps::Detection> ReadDetections(const std::string& mission_id,
                                              const std::string& detector);
  // As stored, chunk by chunk (floor objects are not keyed).
  std::vector<maps::FloorObjectSighting> ReadFloorObjects(const std::string& mission_id);
  // By track id; ReadTrackPoints gives the points only.
  std::vector<maps::Track> ReadTracks(const std::string& mission_id);
  std::vector<std::vector<maps::TrackPoint>> ReadTrackPoints(const std::string& mission_id);
  std::vector<std::string> ListDetectors(const std::string& mission_id);  // by name
  // The earliest and latest time of the mission's poses, tracks, dirt and detections; nullopt
  // when it has none.
  std::optional<std::pair<double, double>> TimeSpan(const std::string& mission_id);

 private:
  template <typename T>
  // record_width: the table has a record_fields column (its records gained fields over time).
  void InsertChunks(const char* table, const std::string& mission_id, std::span<const T> records,
                    bool record_width = false);
  template <typename T>
  std::vector<T> ReadChunks(const char* table, const std::string& mission_id);

  Database& db_;
};

}  // namespace cleanmap::mapstore
