#include "server/cli.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>

#include "api/auth.h"
#include "api/heatmap_png.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "maps/time_slots.h"
#include "mapstore/map_store.h"
#include "missionlog/csv_table.h"
#include "missionlog/mission_files.h"
#include "perception/lidar/cloud_io.h"
#include "perception/lidar/detection_eval.h"
#include "perception/lidar/detection_json.h"
#include "perception/lidar/human_detector.h"
#include "perception/lidar/svm_training.h"
#include "perception/tracking/clear_mot.h"
#include "perception/tracking/people_tracker.h"
#include "pipeline/mission_tracking.h"
#include "server/backup_commands.h"
#include "server/command_line.h"
#include "server/demo_data.h"
#include "server/floor_commands.h"
#include "server/laser_commands.h"
#include "server/map_commands.h"
#include "server/planning_commands.h"
#include "server/replay.h"
#include "server/serve.h"
#include "server/server_config.h"
#include "server/simulate.h"

namespace cleanmap::server {
namespace {

using mapstore::MapStore;
using mapstore::MapStoreConfig;

constexpr const char* kUsage = R"(usage: cleanmap COMMAND [OPTIONS]

commands:
  site create --db DB --id SITE --timezone ZONE [--name NAME] [--slot-minutes N] [--cell-size M]
  site list   --db DB
  import      --db DB --site SITE --mission ID [--robot R] --tracks TRACKS.csv
              [--poses POSES.csv] [--dirt DIRT.csv] [--footprint-radius M]
  layer       --db DB --site SITE --layer LAYER (--slot SLOT | --mission ID) [--format csv|json]
  heatmap     --db DB --site SITE --layer LAYER (--slot SLOT | --mission ID) --out FILE.png
              [--scale N] [--min V] [--max V]
  demo        --db DB [--site SITE] [--obsmat FILE]
  detect-humans [--model M --range R] [--layout flobot71|online61] [--threshold P] [--config F]
              [--candidates] CLOUD.pcd|CLOUD.bin...   (JSON detections per file)
  train-svm   (--positives P[,P...] --negatives N[,N...] | --features FILE.libsvm)
              --out-model M --out-range R [--layout flobot71|online61] [--folds 5]
              (P, N: cluster clouds, .pcd/.bin files or folders of them, one cluster per file)
  eval-detector --clouds DIR|FILE[,...] (--labels DIR | --boxes BOXES.csv) [--model M --range R]
              [--layout L] [--threshold P] [--iou 0.5]
  track       --detections DET.csv --out TRACKS.csv [--config F] [--filter ukf|ekf|pf]
              [--association nn|nnjpda] [--noise M] [--seq-size N] [--seq-time S]
              (DET.csv: t,detector,x,y in the map frame; TRACKS.csv: track_id,t,x,y)
  eval-tracks --gt GT.csv --tracks TRACKS.csv [--threshold 0.5]   (CLEAR-MOT)
  detect-floor --color C.png --depth D.png --intrinsics fx,fy,cx,cy [--config F]
              [--ignore M.png] [--out-mask M.png]   (JSON: floor plane, objects, dirt blocks)
  eval-dirt   --images DIR --masks DIR [--intrinsics fx,fy,cx,cy] [--config F] [--points 20]
              (pixel TPR/FPR over thresholds, AUC, IoU; NAME.depth.png beside an image: full pipeline)
  train-legs  --positive LABELLED.csv[,...] --negative SCANS.csv[,...] --out FOREST.yml
              [--trees 60] [--holdout LABELLED.csv]   (leg_tracker-style scan CSV)
  detect-legs --scans SCANS.csv [--model FOREST.yml]   (JSON people per scan, laser frame)
  sim         --site supermarket|airport|warehouse --days N --out DIR [--seed S] [--start DATE]
              [--timezone Z] [--mission-hours 7,13] [--mission-minutes M] [--lidar-hz H]
              [--floor-hz H] [--scan-hz H] [--azimuth-step DEG] [--floor-width PX] [--spills N]
              [--objects N]
              (mission logs with ground truth; docs/mission_log.md)
  replay      --db DB [--config F] [--until TIME] [--frames N] DIR...
              (mission logs through the perception and tracking pipeline into the store)
  eval-presence --db DB --site SITE [--holdout-days 3]
              (per zone: error of the static, slot-histogram and FreMEn presence models on the
              last days, trained on the days before)
  report      --db DB --site SITE --date YYYY-MM-DD --out DIR
  backup      --db DB --out FILE      (a checked copy; safe while the server runs)
  restore     --backup FILE --db DB   (stop the server first)
              (every mission of that local day: MISSION.html + MISSION.json, and index.html)
  export-map  --db DB --site SITE --out DIR   (static map: map.yaml + map.pgm for map_server, site.bt)
  serve       --db DB [--port 8080] [--bind 127.0.0.1] [--config FILE] [--web DIR] [--threads N]
  token create --db DB --role robot|operator|viewer --name NAME   (prints the token once)
  token revoke --db DB --name NAME
  token list   --db DB
  help

layers: passes, person_seconds, observed_seconds, presence, dirt, dirt_observed, dirt_dirty,
        dirt_score (per mission only)
slots:  mon-00 ... sun-23 for hourly slots (mon-00:30 style for shorter ones), in site local time
times:  RFC 3339 (2026-12-07T10:15:00+01:00) or Unix seconds
)";

MapStoreConfig StoreConfig(const CommandLine& cl) {
  MapStoreConfig config;
  config.path = cl.Required("--db");
  config.human.footprint_radius_m =
      cl.Number("--footprint-radius", config.human.footprint_radius_m);
  if (!(config.human.footprint_radius_m > 0.0 && config.human.footprint_radius_m <= 200.0)) {
    throw InvalidInput("--footprint-radius must be in (0, 200] m");
  }
  return config;
}

int SiteCreate(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args,
                       {"--db", "--id", "--timezone", "--name", "--slot-minutes", "--cell-size"});
  maps::Site site;
  site.id = cl.Required("--id");
  site.timezone = cl.Required("--timezone");
  site.name = cl.Optional("--name").value_or(site.id);
  site.slot_minutes = cl.Integer("--slot-minutes", site.slot_minutes);
  site.cell_size = cl.Number("--cell-size", site.cell_size);
  MapStore store(StoreConfig(cl));
  store.CreateSite(site);
  out << "created site " << site.id << " (" << site.timezone << ", " << site.slot_minutes
      << "-minute slots, " << site.cell_size << " m cells)\n";
  return 0;
}

int SiteList(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db"});
  MapStore store(StoreConfig(cl));
  out << "id,name,timezone,cell_size,slot_minutes\n";
  for (const auto& s : store.ListSites()) {
    out << s.id << "," << s.name << "," << s.timezone << "," << s.cell_size << "," << s.slot_minutes
        << "\n";
  }
  return 0;
}

int Import(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--site", "--mission", "--robot", "--tracks", "--poses",
                              "--dirt", "--footprint-radius"});
  maps::MissionData data;
  data.mission.site_id = cl.Required("--site");
  data.mission.id = cl.Required("--mission");
  data.mission.robot = cl.Optional("--robot").value_or("");
  // Parse everything first: a bad row anywhere stores nothing.
  data.tracks = missionlog::ReadTracksCsv(cl.Required("--tracks"));
  if (const auto poses = cl.Optional("--poses")) data.poses = missionlog::ReadPosesCsv(*poses);
  if (const auto dirt = cl.Optional("--dirt")) data.dirt = missionlog::ReadDirtCsv(*dirt);
  MapStore store(StoreConfig(cl));
  store.ImportMission(data);
  size_t points = 0;
  for (const auto& t : data.tracks) points += t.points.size();
  out << "imported mission " << data.mission.id << " into site " << data.mission.site_id << ": "
      << data.tracks.size() << " tracks, " << points << " track points, " << data.poses.size()
      << " poses, " << data.dirt.size() << " dirt observations\n";
  return 0;
}

struct LayerRequest {
  maps::Site site;
  maps::LayerName layer;
  mapstore::LayerSelector selector;
  std::string slot_label;
};

LayerRequest ParseLayerRequest(const CommandLine& cl, MapStore& store) {
  LayerRequest r;
  r.site = store.GetSite(cl.Required("--site"));
  const std::string layer = cl.Required("--layer");
  const auto name = maps::ParseLayerName(layer);
  if (!name) throw InvalidInput("unknown layer '" + layer + "'");
  r.layer = *name;
  const auto slot = cl.Optional("--slot");
  const auto mission = cl.Optional("--mission");
  if (slot.has_value() == mission.has_value()) {
    throw InvalidInput("give exactly one of --slot or --mission");
  }
  if (slot) {
    const maps::SlotScheme scheme(r.site.timezone, r.site.slot_minutes);
    const auto index = scheme.ParseLabel(*slot);
    if (!index) {
      throw InvalidInput("unknown slot '" + *slot + "' (expected e.g. " + scheme.Label(0) + ")");
    }
    r.selector = mapstore::LayerSelector::Slot(*index);
    r.slot_label = *slot;
  } else {
    r.selector = mapstore::LayerSelector::Mission(*mission);
  }
  return r;
}

int Layer(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--site", "--layer", "--slot", "--mission", "--format"});
  const std::string format = cl.Optional("--format").value_or("csv");
  if (format != "csv" && format != "json") throw InvalidInput("--format must be csv or json");
  MapStore store(StoreConfig(cl));
  const LayerRequest r = ParseLayerRequest(cl, store);
  const maps::TiledLayer values = store.QueryLayer(r.site.id, r.layer, r.selector);
  const geometry::GridGeometry geometry(r.site.cell_size);
  // Rows in a stable order: by cell row (y), then column (x).
  std::map<std::pair<int32_t, int32_t>, double> cells;
  for (const auto& [t, tile] : values.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (std::isnan(tile[k])) continue;
      const geometry::CellIndex c = geometry::GridGeometry::CellAt(t, k);
      cells[{c.j, c.i}] = tile[k];
    }
  }
  if (format == "csv") {
    out << "x,y,value\n";
    out.precision(10);
    for (const auto& [ji, v] : cells) {
      const geometry::Position p = geometry.CellCentre({ji.second, ji.first});
      out << p.x << "," << p.y << "," << v << "\n";
    }
  } else {
    nlohmann::json j;
    j["site"] = r.site.id;
    j["layer"] = std::string(ToString(r.layer));
    if (r.selector.slot()) j["slot"] = r.slot_label;
    if (const auto* mission = r.selector.mission_id()) j["mission"] = *mission;
    j["cell_size"] = r.site.cell_size;
    j["frame"] = "map";
    j["cells"] = nlohmann::json::array();
    for (const auto& [ji, v] : cells) {
      const geometry::Position p = geometry.CellCentre({ji.second, ji.first});
      j["cells"].push_back({{"x", p.x}, {"y", p.y}, {"value", v}});
    }
    out << j.dump() << "\n";
  }
  return 0;
}

int Heatmap(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--site", "--layer", "--slot", "--mission", "--out",
                              "--scale", "--min", "--max"});
  const std::string path = cl.Required("--out");
  MapStore store(StoreConfig(cl));
  const LayerRequest r = ParseLayerRequest(cl, store);
  api::HeatmapOptions options;
  options.scale = cl.Integer("--scale", 1);
  if (cl.Optional("--min")) options.value_min = cl.Number("--min", 0);
  if (cl.Optional("--max")) options.value_max = cl.Number("--max", 0);
  const geometry::GridGeometry geometry(r.site.cell_size);
  const api::Heatmap map =
      api::RenderHeatmap(store.QueryLayer(r.site.id, r.layer, r.selector), geometry, options);
  std::ofstream file(path, std::ios::binary);
  file.write(map.png.data(), static_cast<std::streamsize>(map.png.size()));
  if (!file) throw InvalidInput(path + ": cannot write file");
  const geometry::Position origin = geometry.CellOrigin(map.min_cell);
  out << "wrote " << path << ": " << map.width_cells << "x" << map.height_cells << " cells, "
      << map.known_cells << " known, origin (" << origin.x << ", " << origin.y << ") m, values "
      << map.value_min << ".." << map.value_max << "\n";
  return 0;
}

int Demo(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--site", "--obsmat"});
  DemoConfig config;
  config.site_id = cl.Optional("--site").value_or(config.site_id);
  config.obsmat_path = cl.Optional("--obsmat").value_or("data/demo/zara01_obsmat.txt");
  MapStore store(StoreConfig(cl));
  const DemoSummary s = SeedDemo(store, config);
  out << "seeded site " << config.site_id << ": " << s.missions << " missions, " << s.track_points
      << " track points, " << s.dirt_observations << " dirt observations\n";
  return 0;
}

perception::HumanDetectorConfig DetectorConfig(const CommandLine& cl) {
  perception::HumanDetectorConfig config;
  if (const auto file = cl.Optional("--config")) {  // the server's config file, lidar section
    ServerConfig server = DefaultServerConfig();
    ApplyConfigFile(*file, &server);
    ValidateConfig(server);
    config = server.pipeline.lidar;
  }
  config.model_path = cl.Optional("--model").value_or(config.model_path);
  config.range_path = cl.Optional("--range").value_or(config.range_path);
  const std::string layout = cl.Optional("--layout").value_or("flobot71");
  if (layout == "online61") {
    config.layout = perception::FeatureLayout::kOnline61;
  } else if (layout != "flobot71") {
    throw InvalidInput("--layout must be flobot71 or online61");
  }
  config.threshold = cl.Number("--threshold", config.threshold);
  return config;
}

int DetectHumans(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--model", "--range", "--layout", "--threshold", "--config"},
                       {"--candidates"});
  if (cl.positional().empty()) throw InvalidInput("give one or more cloud files (.pcd or .bin)");
  const perception::HumanDetector detector(DetectorConfig(cl));
  const bool candidates = cl.Flag("--candidates");
  for (const std::string& path : cl.positional()) {
    perception::CloudReadStats stats;
    const perception::LidarCloud cloud = perception::ReadCloudFile(path, &stats);
    const auto found = detector.Candidates(cloud);
    nlohmann::json j = {{"file", path},
                        {"frame", "sensor"},
                        {"points", cloud.size()},
                        {"dropped_points", stats.dropped_non_finite + stats.dropped_zero},
                        {"threshold", detector.config().threshold},
                        {"layout", perception::ToString(detector.config().layout)}};
    j[candidates ? "candidates" : "detections"] =
        perception::DetectionsToJson(found, candidates, candidates);
    out << j.dump() << "\n";
  }
  return 0;
}

// Cloud files named by a comma-separated list of files and folders (folders: their .pcd and
// .bin files, sorted).
std::vector<std::string> CloudFiles(const std::string& list) {
  std::vector<std::string> files;
  std::stringstream entries(list);
  std::string entry;
  while (std::getline(entries, entry, ',')) {
    if (std::filesystem::is_directory(entry)) {
      std::vector<std::string> found;
      for (const auto& f : std::filesystem::directory_iterator(entry)) {
        const std::string ext = f.path().extension().string();
        if (ext == ".pcd" || ext == ".bin") found.push_back(f.path().string());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (!entry.empty()) {
      files.push_back(entry);
    }
  }
  if (files.empty()) throw InvalidInput("no cloud files in '" + list + "'");
  return files;
}

int TrainSvmCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--positives", "--negatives", "--features", "--out-model",
                              "--out-range", "--layout", "--folds"});
  const perception::HumanDetectorConfig layout_only = DetectorConfig(cl);
  const int count = perception::FeatureCount(layout_only.layout);
  perception::LabelledFeatures data;
  if (const auto file = cl.Optional("--features")) {
    data = perception::ReadLibsvmFile(*file, count);
  } else {
    for (const auto& [option, label] : {std::pair{"--positives", 1}, {"--negatives", -1}}) {
      for (const std::string& path : CloudFiles(cl.Required(option))) {
        const perception::LidarCloud cloud = perception::ReadCloudFile(path);
        if (cloud.empty()) throw InvalidInput(path + ": the cluster has no points");
        perception::ClusterIndices all(cloud.size());
        std::iota(all.begin(), all.end(), 0);
        data.features.push_back(perception::ComputeClusterFeatures(cloud, all, layout_only.layout));
        data.labels.push_back(label);
      }
    }
  }
  perception::SvmTrainingConfig config;
  config.folds = cl.Integer("--folds", config.folds);
  if (config.folds < 2) throw InvalidInput("--folds must be at least 2");
  const auto result =
      perception::TrainSvm(data, config, cl.Required("--out-model"), cl.Required("--out-range"));
  out << nlohmann::json{{"samples", result.samples},
                        {"positives", result.positives},
                        {"c", result.c},
                        {"gamma", result.gamma},
                        {"cross_validation_accuracy", result.cross_validation_accuracy},
                        {"layout", perception::ToString(layout_only.layout)}}
             .dump()
      << "\n";
  return 0;
}

int EvalDetector(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--clouds", "--labels", "--boxes", "--model", "--range", "--layout",
                              "--threshold", "--iou", "--config"});
  const perception::HumanDetector detector(DetectorConfig(cl));
  const double iou = cl.Number("--iou", 0.5);
  const auto labels = cl.Optional("--labels");
  const auto boxes = cl.Optional("--boxes");
  if (labels.has_value() == boxes.has_value()) {
    throw InvalidInput("give exactly one of --labels DIR (L-CAS .txt files) or --boxes CSV");
  }
  std::map<std::string, std::vector<perception::Box3>> csv;
  if (boxes) csv = perception::ReadBoxCsv(*boxes);
  perception::DetectionScore total;
  int frames = 0;
  for (const std::string& path : CloudFiles(cl.Required("--clouds"))) {
    const std::string stem = std::filesystem::path(path).stem().string();
    std::vector<perception::Box3> truth;
    if (labels) {
      truth =
          perception::ReadLcasLabels((std::filesystem::path(*labels) / (stem + ".txt")).string());
    } else if (const auto it = csv.find(stem); it != csv.end()) {
      truth = it->second;
    }
    std::vector<perception::ScoredCandidate> scored;
    for (const auto& c : detector.Candidates(perception::ReadCloudFile(path))) {
      scored.push_back({c.box, c.is_person});
    }
    total.Add(perception::ScoreFrame(truth, scored, iou));
    ++frames;
  }
  out << nlohmann::json{{"frames", frames},
                        {"true_positives", total.true_positives},
                        {"false_positives", total.false_positives},
                        {"true_negatives", total.true_negatives},
                        {"false_negatives", total.false_negatives},
                        {"accuracy", total.accuracy()},
                        {"precision", total.precision()},
                        {"recall", total.recall()},
                        {"f1", total.f1()},
                        {"iou", iou}}
             .dump()
      << "\n";
  return 0;
}

int TrackCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--detections", "--out", "--config", "--filter", "--association",
                              "--noise", "--seq-size", "--seq-time"});
  const missionlog::CsvTable csv = missionlog::CsvTable::ReadFile(cl.Required("--detections"));
  const size_t ct = csv.Column("t"), cd = csv.Column("detector"), cx = csv.Column("x"),
               cy = csv.Column("y");
  // Range/bearing detectors also need the pose of the sensor that measured them.
  std::optional<std::array<size_t, 3>> sensor_columns;
  if (csv.FindColumn("sensor_x")) {
    sensor_columns = {csv.Column("sensor_x"), csv.Column("sensor_y"), csv.Column("sensor_yaw")};
  }
  std::map<std::string, std::vector<maps::Detection>> by_detector;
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
  // The tracker: the server's `tracker` section of a config file, or the detectors found in the
  // file, all with the options given here.
  perception::TrackerConfig config;
  std::string filter = "ukf", association = "nn";
  if (const auto path = cl.Optional("--config")) {
    ServerConfig server = DefaultServerConfig();
    ApplyConfigFile(*path, &server);
    ValidateConfig(server);
    config = server.pipeline.tracking.tracker;
  } else {
    filter = cl.Optional("--filter").value_or("ukf");
    if (filter == "ekf") {
      config.filter = perception::FilterKind::kEkf;
    } else if (filter == "pf") {
      config.filter = perception::FilterKind::kParticle;
    } else if (filter != "ukf") {
      throw InvalidInput("--filter must be ukf, ekf or pf");
    }
    association = cl.Optional("--association").value_or("nn");
    if (association != "nn" && association != "nnjpda") {
      throw InvalidInput("--association must be nn or nnjpda");
    }
    config.detectors.clear();
    const double noise = cl.Number("--noise", 0.1);
    if (!(noise > 0)) throw InvalidInput("--noise must be > 0");
    for (const auto& [name, detections] : by_detector) {
      perception::DetectorModel d{name};
      d.noise_std = {noise, noise};
      d.seq_size = cl.Integer("--seq-size", d.seq_size);
      d.seq_time = cl.Number("--seq-time", d.seq_time);
      d.association = association == "nnjpda" ? perception::Association::kNnJpda
                                              : perception::Association::kNearestNeighbour;
      config.detectors.push_back(d);
    }
  }
  std::vector<perception::DetectionFrame> frames;
  for (const auto& [name, detections] : by_detector) {
    const auto model = std::find_if(config.detectors.begin(), config.detectors.end(),
                                    [&](const auto& d) { return d.name == name; });
    if (model == config.detectors.end()) {
      throw InvalidInput(csv.source() + ": detector '" + name + "' is not in the configuration");
    }
    for (const auto& d : detections) {
      if (model->model == perception::ObservationModel::kPolar && !d.has_sensor()) {
        throw InvalidInput(csv.source() + ": detector '" + name +
                           "' measures range and bearing: give sensor_x, sensor_y, sensor_yaw");
      }
    }
    for (auto& f : pipeline::FramesOf(*model, detections)) frames.push_back(std::move(f));
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  perception::PeopleTracker tracker(config);
  for (const auto& f : frames) tracker.Process(f.detector, f.t, f.z, f.sensor_pose);
  std::ofstream file(cl.Required("--out"));
  file.precision(12);
  file << "track_id,t,x,y\n";
  int tracks = 0;
  for (const auto& track : tracker.TakeFinished(true)) {
    ++tracks;
    for (const auto& p : track.points) {
      file << track.id << "," << p.t << "," << p.x << "," << p.y << "\n";
    }
  }
  if (!file) throw InvalidInput(cl.Required("--out") + ": cannot write");
  out << nlohmann::json{{"frames", frames.size()},
                        {"tracks", tracks},
                        {"detectors", config.detectors.size()},
                        {"filter", filter},
                        {"association", association}}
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

int EvalTracks(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--gt", "--tracks", "--threshold"});
  const double threshold = cl.Number("--threshold", 0.5);
  if (!(threshold > 0)) throw InvalidInput("--threshold must be > 0");
  const auto s = perception::ScoreClearMot(
      MotFramesOf(missionlog::ReadTracksCsv(cl.Required("--gt"))),
      MotFramesOf(missionlog::ReadTracksCsv(cl.Required("--tracks"))), threshold);
  out << nlohmann::json{{"frames", s.frames},
                        {"ground_truth", s.ground_truth},
                        {"mota", s.mota()},
                        {"motp_m", s.motp()},
                        {"misses", s.misses},
                        {"false_positives", s.false_positives},
                        {"identity_switches", s.identity_switches},
                        {"threshold_m", threshold}}
             .dump()
      << "\n";
  return 0;
}

int ServeCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(
      args, {"--db", "--port", "--bind", "--config", "--web", "--threads", "--footprint-radius"});
  ServerConfig config = DefaultServerConfig();
  if (const auto file = cl.Optional("--config")) ApplyConfigFile(*file, &config);
  const MapStoreConfig store = StoreConfig(cl);
  config.store.path = store.path;
  if (cl.Optional("--footprint-radius")) config.store.human = store.human;
  config.http.port = cl.Integer("--port", config.http.port);
  config.http.bind = cl.Optional("--bind").value_or(config.http.bind);
  config.http.threads = cl.Integer("--threads", config.http.threads);
  config.http.web_root = cl.Optional("--web").value_or(config.http.web_root);
  ValidateConfig(config);
  return Serve(config, out);
}

int TokenCreate(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--role", "--name"});
  const std::string role_text = cl.Required("--role");
  const auto role = api::ParseRole(role_text);
  if (!role)
    throw InvalidInput("--role must be robot, operator or viewer, not '" + role_text + "'");
  MapStore store(StoreConfig(cl));
  out << api::IssueToken(store, cl.Required("--name"), *role) << "\n";
  return 0;
}

int TokenRevoke(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--name"});
  MapStore store(StoreConfig(cl));
  const std::string name = cl.Required("--name");
  if (!store.RevokeToken(name)) throw NotFound("no active token named '" + name + "'");
  out << "revoked token " << name << "\n";
  return 0;
}

int TokenList(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db"});
  MapStore store(StoreConfig(cl));
  out << "name,role,created,revoked\n";
  for (const auto& t : store.ListTokens()) {
    out << t.name << "," << t.role << "," << FormatRfc3339(t.created_at) << ","
        << (t.revoked ? "yes" : "no") << "\n";
  }
  return 0;
}

}  // namespace

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << kUsage;
    return args.empty() ? 2 : 0;
  }
  using Command = std::function<int(const std::vector<std::string>&, std::ostream&)>;
  const std::map<std::string, Command> commands = {
      {"site create", SiteCreate},
      {"site list", SiteList},
      {"import", Import},
      {"layer", Layer},
      {"heatmap", Heatmap},
      {"demo", Demo},
      {"serve", ServeCommand},
      {"token create", TokenCreate},
      {"token revoke", TokenRevoke},
      {"token list", TokenList},
      {"detect-humans", DetectHumans},
      {"train-svm", TrainSvmCommand},
      {"eval-detector", EvalDetector},
      {"track", TrackCommand},
      {"eval-tracks", EvalTracks},
      {"detect-floor", DetectFloorCommand},
      {"eval-dirt", EvalDirtCommand},
      {"train-legs", TrainLegsCommand},
      {"detect-legs", DetectLegsCommand},
      {"sim", SimCommand},
      {"replay", ReplayCommand},
      {"export-map", ExportMapCommand},
      {"eval-presence", EvalPresenceCommand},
      {"report", ReportCommand},
      {"backup", BackupCommand},
      {"restore", RestoreCommand},
  };
  std::string name = args[0];
  size_t consumed = 1;
  if (args.size() > 1 && commands.count(name + " " + args[1])) {
    name += " " + args[1];
    consumed = 2;
  }
  const auto it = commands.find(name);
  if (it == commands.end()) {
    err << "cleanmap: unknown command '" << name << "'\n\n" << kUsage;
    return 2;
  }
  try {
    return it->second({args.begin() + static_cast<long>(consumed), args.end()}, out);
  } catch (const InvalidInput& e) {
    err << "cleanmap " << name << ": " << e.what() << "\n";
    return 2;
  } catch (const NotFound& e) {
    err << "cleanmap " << name << ": " << e.what() << "\n";
    return 3;
  } catch (const Conflict& e) {
    err << "cleanmap " << name << ": " << e.what() << "\n";
    return 4;
  } catch (const StorageError& e) {
    err << "cleanmap " << name << ": database error: " << e.what() << "\n";
    return 5;
  }
}

}  // namespace cleanmap::server
