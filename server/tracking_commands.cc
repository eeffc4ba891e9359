#include "server/tracking_commands.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "missionlog/csv_table.h"
#include "missionlog/mission_files.h"
#include "missionlog/mission_log.h"
#include "perception/tracking/clear_mot.h"
#include "perception/tracking/identity_score.h"
#include "perception/tracking/people_tracker.h"
#include "pipeline/mission_tracking.h"
#include "planning/mission_report.h"
#include "server/server_config.h"
#include "server/store_options.h"
#include "sim/people_eval.h"

namespace cleanmap::server {
namespace {

using DetectionsByDetector = std::map<std::string, std::vector<maps::Detection>>;

// t,detector,x,y rows; range/bearing detectors also need the pose of the sensor that measured
// them (sensor_x, sensor_y, sensor_yaw).
DetectionsByDetector ReadDetections(const missionlog::CsvTable& csv) {
  const size_t ct = csv.Column("t"), cd = csv.Column("detector"), cx = csv.Column("x"),
               cy = csv.Column("y");
  std::optional<std::array<size_t, 3>> sensor_columns;
  if (csv.FindColumn("sensor_x")) {
    sensor_columns = {csv.Column("sensor_x"), csv.Column("sensor_y"), csv.Column("sensor_yaw")};
  }
  DetectionsByDetector by_detector;
  for (size_t r = 0; r < csv.row_count(); ++r) {
    const std::string& detector = csv.Field(r, cd);
    if (detector.empty()) csv.Fail(r, cd, "empty detector name");
    maps::Detection d{csv.Instant(r, ct), csv.Number(r, cx), csv.Number(r, cy), 0.0, 1.0};
    if (sensor_columns && !csv.Field(r, (*sensor_columns)[0]).empty()) {
      d.sensor_x = csv.Number(r, (*sensor_columns)[0]);
      d.sensor_y = csv.Number(r, (*sensor_columns)[1]);
      d.sensor_yaw = csv.Number(r, (*sensor_columns)[2]);
    }
    by_detector[detector].push_back(d);
  }
  if (by_detector.empty()) throw InvalidInput(csv.source() + ": no detections");
  return by_detector;
}

const char* FilterName(perception::FilterKind filter) {
  switch (filter) {
    case perception::FilterKind::kEkf:
      return "ekf";
    case perception::FilterKind::kParticle:
      return "pf";
    case perception::FilterKind::kUkf:
      break;
  }
  return "ukf";
}

const char* AssociationName(perception::Association association) {
  return association == perception::Association::kNnJpda ? "nnjpda" : "nn";
}

// The detectors found in the file, all with the options given on the command line.
perception::TrackerConfig TrackerConfigFromOptions(const CommandLine& cl,
                                                   const DetectionsByDetector& by_detector) {
  perception::TrackerConfig config;
  const std::string filter = cl.Optional("--filter").value_or("ukf");
  if (filter == "ekf") {
    config.filter = perception::FilterKind::kEkf;
  } else if (filter == "pf") {
    config.filter = perception::FilterKind::kParticle;
  } else if (filter != "ukf") {
    throw InvalidInput("--filter must be ukf, ekf or pf");
  }
  const std::string association = cl.Optional("--association").value_or("nn");
  if (association != "nn" && association != "nnjpda") {
    throw InvalidInput("--association must be nn or nnjpda");
  }
  const double noise = cl.Number("--noise", 0.1);
  if (!(noise > 0)) throw InvalidInput("--noise must be > 0");
  config.detectors.clear();
  for (const auto& [name, detections] : by_detector) {
    perception::DetectorModel d{name};
    d.noise_std = {noise, noise};
    d.seq_size = cl.Integer("--seq-size", d.seq_size);
    d.seq_time = cl.Number("--seq-time", d.seq_time);
    d.association = association == "nnjpda" ? perception::Association::kNnJpda
                                            : perception::Association::kNearestNeighbour;
    config.detectors.push_back(d);
  }
  return config;
}

// The server's `tracker` section of --config, or the command line's options.
perception::TrackerConfig TrackerConfigFor(const CommandLine& cl,
                                           const DetectionsByDetector& by_detector) {
  const auto path = cl.Optional("--config");
  if (!path) return TrackerConfigFromOptions(cl, by_detector);
  for (const char* option : {"--filter", "--association", "--noise", "--seq-size", "--seq-time"}) {
    if (cl.Optional(option)) {
      throw InvalidInput(std::string(option) +
                         " and --config cannot be combined: the config "
                         "file's tracker section sets it");
    }
  }
  ServerConfig server = DefaultServerConfig();
  ApplyConfigFile(*path, &server);
  ValidateConfig(server);
  return server.pipeline.tracking.tracker;
}

// Every detector's frames, in time order.
std::vector<perception::DetectionFrame> FramesInTimeOrder(const perception::TrackerConfig& config,
                                                          const DetectionsByDetector& by_detector,
                                                          const std::string& source) {
  std::vector<perception::DetectionFrame> frames;
  for (const auto& [name, detections] : by_detector) {
    const auto model = std::find_if(config.detectors.begin(), config.detectors.end(),
                                    [&](const auto& d) { return d.name == name; });
    if (model == config.detectors.end()) {
      throw InvalidInput(source + ": detector '" + name + "' is not in the configuration");
    }
    for (const auto& d : detections) {
      if (model->model == perception::ObservationModel::kPolar && !d.has_sensor()) {
        throw InvalidInput(source + ": detector '" + name +
                           "' measures range and bearing: give sensor_x, sensor_y, sensor_yaw");
      }
    }
    for (auto& f : pipeline::FramesOf(*model, detections)) frames.push_back(std::move(f));
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  return frames;
}

int WriteTracks(const std::vector<perception::FinishedTrack>& tracks, const std::string& path) {
  std::ofstream file(path);
  file.precision(12);
  file << "track_id,t,x,y\n";
  for (const auto& track : tracks) {
    for (const auto& p : track.points) {
      file << track.id << "," << p.t << "," << p.x << "," << p.y << "\n";
    }
  }
  if (!file) throw InvalidInput(path + ": cannot write");
  return static_cast<int>(tracks.size());
}

int TrackCommand(const CommandLine& cl, std::ostream& out) {
  const missionlog::CsvTable csv = missionlog::CsvTable::ReadFile(cl.Required("--detections"));
  const DetectionsByDetector by_detector = ReadDetections(csv);
  const perception::TrackerConfig config = TrackerConfigFor(cl, by_detector);
  const auto frames = FramesInTimeOrder(config, by_detector, csv.source());
  perception::PeopleTracker tracker(config);
  for (const auto& f : frames) tracker.Process(f.detector, f.t, f.z, f.sensor_pose);
  const int tracks = WriteTracks(tracker.TakeFinished(true), cl.Required("--out"));
  nlohmann::json detectors = nlohmann::json::array();
  for (const auto& d : config.detectors) {
    detectors.push_back({{"name", d.name}, {"association", AssociationName(d.association)}});
  }
  out << nlohmann::json{{"frames", frames.size()},
                        {"tracks", tracks},
                        {"detectors", detectors},
                        {"filter", FilterName(config.filter)}}
             .dump()
      << "\n";
  return 0;
}

perception::MotFrames MotFramesOf(const std::vector<maps::Track>& tracks) {
  perception::MotFrames frames;
  std::map<std::string, int> ids;
  for (const auto& track : tracks) {
    const int id = ids.emplace(track.id, static_cast<int>(ids.size())).first->second;
    for (const auto& p : track.points) frames[p.t].push_back({id, p.x, p.y});
  }
  return frames;
}

int EvalTracks(const CommandLine& cl, std::ostream& out) {
  const double threshold = cl.Number("--threshold", 0.5);
  if (!(threshold > 0)) throw InvalidInput("--threshold must be > 0");
  const auto truth = MotFramesOf(missionlog::ReadTracksCsv(cl.Required("--gt")));
  const auto tracks = MotFramesOf(missionlog::ReadTracksCsv(cl.Required("--tracks")));
  const auto s = perception::ScoreClearMot(truth, tracks, threshold);
  const auto id = perception::ScoreIdentities(truth, tracks, threshold);
  out << nlohmann::json{{"frames", s.frames},
                        {"ground_truth", s.ground_truth},
                        {"mota", s.mota()},
                        {"motp_m", s.motp()},
                        {"misses", s.misses},
                        {"false_positives", s.false_positives},
                        {"identity_switches", s.identity_switches},
                        {"idf1", id.idf1()},
                        {"idp", id.idp()},
                        {"idr", id.idr()},
                        {"threshold_m", threshold}}
             .dump()
      << "\n";
  return 0;
}

nlohmann::json PeopleEvalToJson(const sim::PeopleEval& e) {
  return {{"replayed_person_seconds", e.replayed_person_seconds},
          {"visible_person_seconds", e.visible_person_seconds},
          {"person_seconds_ratio", e.ratio()},
          {"block_cosine", e.cosine()},
          {"block_precision", e.precision()},
          {"people_in_sight", e.people_in_sight},
          {"tracks", e.tracks},
          {"tracks_out_of_sight", e.tracks_out_of_sight},
          {"tracks_per_person", e.tracks_per_person()},
          {"encounters", e.encounters},
          {"tracks_per_encounter", e.tracks_per_encounter()},
          {"behind_people_share", e.behind_people_share()},
          {"mota", e.mot.mota()},
          {"motp_m", e.mot.motp()},
          {"misses", e.mot.misses},
          {"false_positives", e.mot.false_positives},
          {"identity_switches", e.mot.identity_switches},
          {"idf1", e.identity.idf1()},
          {"idp", e.identity.idp()},
          {"idr", e.identity.idr()}};
}

int EvalPeople(const CommandLine& cl, std::ostream& out) {
  sim::PeopleEvalConfig config;
  config.sight_range_m = cl.Number("--range", config.sight_range_m);
  config.block_m = cl.Number("--block", config.block_m);
  config.match_m = cl.Number("--threshold", config.match_m);
  if (!(config.sight_range_m > 0) || !(config.block_m > 0) || !(config.match_m > 0)) {
    throw InvalidInput("--range, --block and --threshold must be > 0");
  }
  if (cl.positional().empty()) throw InvalidInput("name at least one mission log folder");
  mapstore::MapStore store(StoreConfig(cl, StoreAccess::kRead));
  sim::PeopleEval total;
  int people_met = 0;  // as the mission reports say
  nlohmann::json missions = nlohmann::json::array();
  for (const std::string& dir : cl.positional()) {
    const missionlog::MissionLog log = missionlog::ReadMissionLog(dir);
    const std::string& id = log.info.mission_id;
    if (!store.FindMission(id)) throw NotFound("mission '" + id + "' is not in the store");
    const auto e =
        sim::EvaluatePeople(log, store.ReadMissionTracks(id),
                            store.ReadMissionLayer(id, maps::StoredLayer::kPersonSeconds),
                            store.config().human, config);
    total.Add(e);
    const int met = planning::BuildMissionReport(store, id).people_met;
    people_met += met;
    nlohmann::json j = PeopleEvalToJson(e);
    j["mission"] = id;
    j["report_people_met"] = met;
    missions.push_back(std::move(j));
  }
  nlohmann::json j = PeopleEvalToJson(total);
  // What a manager reads as "people met", against the distinct people truly in sight.
  j["report_people_met"] = people_met;
  j["missions"] = std::move(missions);
  j["sight_range_m"] = config.sight_range_m;
  out << j.dump() << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> TrackingCommands() {
  return {
      {"track",
       "Track people through a detection file (t,detector,x,y in the map frame; range and bearing "
       "detectors also sensor_x,sensor_y,sensor_yaw) into TRACKS.csv (track_id,t,x,y)",
       {RequiredOption("--detections", "DET.csv"), RequiredOption("--out", "TRACKS.csv"),
        Option("--config", "a server config file: its tracker section"),
        Option("--filter", "ukf (default), ekf or pf"),
        Option("--association", "nn (default) or nnjpda"),
        Option("--noise", "measurement noise, m (default 0.1)"),
        Option("--seq-size", "detections before a track is confirmed"),
        Option("--seq-time", "within this many seconds")},
       "",
       TrackCommand},
      {"eval-people",
       "Score replayed simulated missions against their truth: person-seconds on blocks (ratio, "
       "cosine, precision), tracks per person in sight, people met in the mission report, "
       "CLEAR-MOT and IDF1",
       {RequiredOption("--db", "the map store the missions were replayed into"),
        Option("--range", "lidar-to-person distance that counts as visible, m (default 10)"),
        Option("--block", "block side for person-seconds, m (default 1)"),
        Option("--threshold", "track-to-person match distance, m (default 0.5)")},
       "mission log folders (with truth/) of missions in the store",
       EvalPeople},
      {"eval-tracks",
       "Score tracks against ground truth with CLEAR-MOT (MOTA, MOTP, identity switches) and IDF1",
       {RequiredOption("--gt", "GT.csv: track_id,t,x,y"),
        RequiredOption("--tracks", "TRACKS.csv: track_id,t,x,y"),
        Option("--threshold", "match distance, m (default 0.5)")},
       "",
       EvalTracks},
  };
}

}  // namespace cleanmap::server
