// Where the pipeline's mission data goes. The live server and replay differ only here:
// - StoreMissionWriter commits every call to the map store before it returns, so the server
//   acknowledges a frame only once it is durable;
// - BufferedMissionWriter keeps a mission in memory and commits all of it, with the static map it
//   extended, in one transaction when it ends: an interrupted replay leaves nothing half-done and
//   replaying a mission twice stores it once.
// Both store the same records, so one mission gives the same store either way.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mapstore/map_store.h"

namespace cleanmap::pipeline {

class MissionWriter {
 public:
  virtual ~MissionWriter() = default;

  virtual std::optional<maps::Mission> FindMission(const std::string& id) = 0;
  virtual void AddPoses(const std::string& mission, std::span<const maps::Pose> poses) = 0;
  virtual void AddTracks(const std::string& mission, std::span<const maps::Track> tracks) = 0;
  virtual void AddDirt(const std::string& mission,
                       std::span<const maps::DirtObservation> observations) = 0;
  virtual void AddDetections(const std::string& mission, const std::string& detector,
                             std::span<const maps::Detection> detections) = 0;
  // One sensor frame: the robot pose at its time and the people it showed.
  virtual void AddSensorFrame(const std::string& mission, const std::string& detector,
                              const maps::Pose& pose,
                              std::span<const maps::Detection> detections) = 0;
  // `image` (may be null): the frame's PNGs, kept if the mission's site keeps floor images.
  virtual void AddFloorFrame(const std::string& mission, const maps::Pose& pose,
                             std::span<const maps::DirtObservation> cells,
                             std::span<const maps::FloorObjectSighting> objects,
                             const maps::FloorImage* image) = 0;
  // What was written for the mission so far, by detector.
  virtual std::map<std::string, std::vector<maps::Detection>> ReadDetections(
      const std::string& mission) = 0;
  // Ends the mission with its trajectories and, if given, the site's static map, in one
  // transaction.
  virtual void EndMission(const std::string& mission, std::optional<double> end_t,
                          std::span<const maps::Track> tracks,
                          const maps::StaticMap* static_map) = 0;
};

class StoreMissionWriter : public MissionWriter {
 public:
  explicit StoreMissionWriter(mapstore::MapStore& store) : store_(store) {}

  std::optional<maps::Mission> FindMission(const std::string& id) override;
  void AddPoses(const std::string& mission, std::span<const maps::Pose> poses) override;
  void AddTracks(const std::string& mission, std::span<const maps::Track> tracks) override;
  void AddDirt(const std::string& mission,
               std::span<const maps::DirtObservation> observations) override;
  void AddDetections(const std::string& mission, const std::string& detector,
                     std::span<const maps::Detection> detections) override;
  void AddSensorFrame(const std::string& mission, const std::string& detector,
                      const maps::Pose& pose, std::span<const maps::Detection> detections) override;
  void AddFloorFrame(const std::string& mission, const maps::Pose& pose,
                     std::span<const maps::DirtObservation> cells,
                     std::span<const maps::FloorObjectSighting> objects,
                     const maps::FloorImage* image) override;
  std::map<std::string, std::vector<maps::Detection>> ReadDetections(
      const std::string& mission) override;
  void EndMission(const std::string& mission, std::optional<double> end_t,
                  std::span<const maps::Track> tracks, const maps::StaticMap* static_map) override;

 private:
  mapstore::MapStore& store_;
};

// Not thread-safe: replay writes from one thread.
class BufferedMissionWriter : public MissionWriter {
 public:
  explicit BufferedMissionWriter(mapstore::MapStore& store) : store_(store) {}

  // Starts buffering a mission (its site must exist in the store). Floor images it is given are
  // kept with it (the store drops them at the end unless the site keeps them; replay hands over
  // none for a site that does not).
  void Begin(const maps::Mission& mission);

  std::optional<maps::Mission> FindMission(const std::string& id) override;
  void AddPoses(const std::string& mission, std::span<const maps::Pose> poses) override;
  void AddTracks(const std::string& mission, std::span<const maps::Track> tracks) override;
  void AddDirt(const std::string& mission,
               std::span<const maps::DirtObservation> observations) override;
  void AddDetections(const std::string& mission, const std::string& detector,
                     std::span<const maps::Detection> detections) override;
  void AddSensorFrame(const std::string& mission, const std::string& detector,
                      const maps::Pose& pose, std::span<const maps::Detection> detections) override;
  void AddFloorFrame(const std::string& mission, const maps::Pose& pose,
                     std::span<const maps::DirtObservation> cells,
                     std::span<const maps::FloorObjectSighting> objects,
                     const maps::FloorImage* image) override;
  std::map<std::string, std::vector<maps::Detection>> ReadDetections(
      const std::string& mission) override;
  // Forgets a mission begun, storing nothing of it (a replay that could not finish).
  void Discard(const std::string& mission) { missions_.erase(mission); }
  // Imports the whole mission (MapStore::ImportMission) and forgets it.
  void EndMission(const std::string& mission, std::optional<double> end_t,
                  std::span<const maps::Track> tracks, const maps::StaticMap* static_map) override;

 private:
  maps::MissionData& Buffer(const std::string& mission);  // NotFound unless begun

  mapstore::MapStore& store_;
  std::map<std::string, maps::MissionData> missions_;
};

}  // namespace cleanmap::pipeline
