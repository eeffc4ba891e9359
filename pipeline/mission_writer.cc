#include "pipeline/mission_writer.h"

#include "common/errors.h"

namespace cleanmap::pipeline {

std::optional<maps::Mission> StoreMissionWriter::FindMission(const std::string& id) {
  return store_.FindMission(id);
}

void StoreMissionWriter::AddPoses(const std::string& mission, std::span<const maps::Pose> poses) {
  store_.AddPoses(mission, poses);
}

void StoreMissionWriter::AddTracks(const std::string& mission,
                                   std::span<const maps::Track> tracks) {
  store_.AddTracks(mission, tracks);
}

void StoreMissionWriter::AddDirt(const std::string& mission,
                                 std::span<const maps::DirtObservation> observations) {
  store_.AddDirtObservations(mission, observations);
}

void StoreMissionWriter::AddDetections(const std::string& mission, const std::string& detector,
                                       std::span<const maps::Detection> detections) {
  store_.AddDetections(mission, detector, detections);
}

void StoreMissionWriter::AddSensorFrame(const std::string& mission, const std::string& detector,
                                        const maps::Pose& pose,
                                        std::span<const maps::Detection> detections) {
  store_.AddSensorFrame(mission, detector, pose, detections);
}

void StoreMissionWriter::AddFloorFrame(const std::string& mission, const maps::Pose& pose,
                                       std::span<const maps::DirtObservation> cells,
                                       std::span<const maps::FloorObjectSighting> objects,
                                       const maps::FloorImage* image) {
  store_.AddFloorFrame(mission, pose, cells, objects, image);
}

std::map<std::string, std::vector<maps::Detection>> StoreMissionWriter::ReadDetections(
    const std::string& mission) {
  std::map<std::string, std::vector<maps::Detection>> detections;
  for (const std::string& name : store_.ListDetectors(mission)) {
    detections[name] = store_.ReadDetections(mission, name);
  }
  return detections;
}

void StoreMissionWriter::EndMission(const std::string& mission, std::optional<double> end_t,
                                    std::span<const maps::Track> tracks,
                                    const maps::StaticMap* static_map) {
  store_.EndMission(mission, end_t, tracks, static_map);
}

void BufferedMissionWriter::Begin(const maps::Mission& mission) {
  store_.GetSite(mission.site_id);  // NotFound now rather than when the mission ends
  maps::MissionData& data = missions_[mission.id];
  data = {};
  data.mission = mission;
}

maps::MissionData& BufferedMissionWriter::Buffer(const std::string& mission) {
  const auto it = missions_.find(mission);
  if (it == missions_.end()) throw NotFound("no mission '" + mission + "'", "mission-not-found");
  return it->second;
}

std::optional<maps::Mission> BufferedMissionWriter::FindMission(const std::string& id) {
  const auto it = missions_.find(id);
  if (it == missions_.end()) return std::nullopt;
  return it->second.mission;
}

void BufferedMissionWriter::AddPoses(const std::string& mission,
                                     std::span<const maps::Pose> poses) {
  auto& data = Buffer(mission).poses;
  data.insert(data.end(), poses.begin(), poses.end());
}

void BufferedMissionWriter::AddTracks(const std::string& mission,
                                      std::span<const maps::Track> tracks) {
  auto& data = Buffer(mission).tracks;
  data.insert(data.end(), tracks.begin(), tracks.end());
}

void BufferedMissionWriter::AddDirt(const std::string& mission,
                                    std::span<const maps::DirtObservation> observations) {
  auto& data = Buffer(mission).dirt;
  data.insert(data.end(), observations.begin(), observations.end());
}

void BufferedMissionWriter::AddDetections(const std::string& mission, const std::string& detector,
                                          std::span<const maps::Detection> detections) {
  auto& data = Buffer(mission).detections[detector];
  data.insert(data.end(), detections.begin(), detections.end());
}

void BufferedMissionWriter::AddSensorFrame(const std::string& mission, const std::string& detector,
                                           const maps::Pose& pose,
                                           std::span<const maps::Detection> detections) {
  AddPoses(mission, std::span<const maps::Pose>(&pose, 1));
  AddDetections(mission, detector, detections);
}

void BufferedMissionWriter::AddFloorFrame(const std::string& mission, const maps::Pose& pose,
                                          std::span<const maps::DirtObservation> cells,
                                          std::span<const maps::FloorObjectSighting> objects,
                                          const maps::FloorImage* image) {
  maps::MissionData& data = Buffer(mission);
  if (image) data.floor_images.push_back(*image);
  data.poses.push_back(pose);
  data.dirt.insert(data.dirt.end(), cells.begin(), cells.end());
  data.floor_objects.insert(data.floor_objects.end(), objects.begin(), objects.end());
}

std::map<std::string, std::vector<maps::Detection>> BufferedMissionWriter::ReadDetections(
    const std::string& mission) {
  return Buffer(mission).detections;
}

void BufferedMissionWriter::EndMission(const std::string& mission, std::optional<double> end_t,
                                       std::span<const maps::Track> tracks,
                                       const maps::StaticMap* static_map) {
  maps::MissionData& data = Buffer(mission);
  data.tracks.insert(data.tracks.end(), tracks.begin(), tracks.end());
  if (end_t) data.mission.end_t = end_t;
  store_.ImportMission(data, static_map);
  missions_.erase(mission);
}

}  // namespace cleanmap::pipeline
