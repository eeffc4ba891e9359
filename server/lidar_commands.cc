#include "server/lidar_commands.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "common/errors.h"
#include "perception/lidar/cloud_io.h"
#include "perception/lidar/detection_eval.h"
#include "perception/lidar/detection_json.h"
#include "perception/lidar/human_detector.h"
#include "perception/lidar/svm_training.h"
#include "pipeline/lidar_models.h"
#include "server/server_config.h"
#include "server/store_options.h"
#include "sim/detector_eval.h"

namespace cleanmap::server {
namespace {

// The server's config file (--config), or the defaults.
ServerConfig ConfigOf(const CommandLine& cl) {
  ServerConfig server = DefaultServerConfig();
  if (const auto file = cl.Optional("--config")) {
    ApplyConfigFile(*file, &server);
    ValidateConfig(server);
  }
  return server;
}

perception::HumanDetectorConfig DetectorConfig(const CommandLine& cl) {
  perception::HumanDetectorConfig config = ConfigOf(cl).pipeline.lidar;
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

int DetectHumans(const CommandLine& cl, std::ostream& out) {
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

int TrainSvmCommand(const CommandLine& cl, std::ostream& out) {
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

int EvalDetector(const CommandLine& cl, std::ostream& out) {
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

nlohmann::json DetectorEvalToJson(const sim::DetectorEval& e) {
  nlohmann::json bearing = nlohmann::json::array();
  for (size_t b = 0; b < 3; ++b) {
    const int v = e.visible_by_bearing[b];
    bearing.push_back({{"from_axis_deg", {15 * b, 15 * (b + 1)}},
                       {"visible", v},
                       {"candidate_recall", v > 0 ? double(e.candidate_by_bearing[b]) / v : 0.0}});
  }
  return {{"frames", e.frames},
          {"visible", e.visible},
          {"candidate_recall", e.candidate_recall()},
          {"observable", e.observable},
          {"observable_candidate_recall", e.observable_candidate_recall()},
          {"observable_without_candidate", e.observable - e.observable_with_candidate},
          {"observable_recall", e.observable_recall()},
          {"candidates", e.candidates},
          {"candidates_on_nobody", e.candidates_on_nobody},
          {"detected", e.detected},
          {"false_detections", e.false_detections},
          {"precision", e.precision()},
          {"recall", e.recall()},
          {"f1", e.f1()},
          {"by_bearing", bearing}};
}

// The detector eval-lidar scores: from model files, or a version stored in --db (by default the
// active one, e.g. learnt online during a replay). Sets *version (0: the files).
std::shared_ptr<const perception::HumanDetector> DetectorToScore(const CommandLine& cl,
                                                                 int64_t* version) {
  *version = 0;
  if (!cl.Optional("--db")) {
    if (cl.Optional("--model-version")) throw InvalidInput("--model-version needs --db");
    return std::make_shared<const perception::HumanDetector>(DetectorConfig(cl));
  }
  mapstore::MapStore store(StoreConfig(cl, StoreAccess::kRead));
  pipeline::LidarModels models(store, DetectorConfig(cl));
  *version =
      cl.Optional("--model-version") ? cl.Integer("--model-version", 0) : models.active_version();
  if (*version < 0) throw InvalidInput("--model-version must be 0 (shipped) or a stored version");
  return models.Version(*version);  // the detector owns its classifier: the store may close
}

// One row per observable person without a candidate, for finding out why.
void WriteMisses(const std::string& path, const std::vector<sim::MissedPerson>& misses) {
  std::ofstream csv(path);
  csv << "t,person,x,y,range_m,returns,nearest_person_m,nearest_candidate_m\n";
  for (const sim::MissedPerson& m : misses) {
    csv << std::setprecision(12) << m.t << "," << m.person << "," << std::setprecision(4) << m.x
        << "," << m.y << "," << m.range_m << "," << m.returns << "," << m.nearest_person_m << ","
        << m.nearest_candidate_m << "\n";
  }
  if (!csv) throw InvalidInput(path + ": cannot write");
}

int EvalLidar(const CommandLine& cl, std::ostream& out) {
  if (cl.positional().empty()) throw InvalidInput("name at least one mission log folder");
  int64_t version = 0;
  const auto scored = DetectorToScore(cl, &version);
  const perception::HumanDetector& detector = *scored;
  sim::DetectorEvalConfig config;
  config.range_m = cl.Number("--max-range", config.range_m);
  config.every = cl.Integer("--every", config.every);
  if (!(config.range_m > 0) || config.every < 1) {
    throw InvalidInput("--max-range must be > 0 and --every at least 1");
  }
  sim::DetectorEval total;
  nlohmann::json missions = nlohmann::json::array();
  const pipeline::PipelineConfig pipeline = ConfigOf(cl).pipeline;
  const bool subtract = pipeline.subtract_structure && !cl.Flag("--no-structure");
  for (const std::string& dir : cl.positional()) {
    const missionlog::MissionLog log = missionlog::ReadMissionLog(dir);
    // What the pipeline would know of the site had the robot cleaned it once before.
    const maps::StructureGrid structure =
        subtract
            ? sim::MappedStructure(log, pipeline.static_map, std::max(1, pipeline.static_map_every),
                                   pipeline.tracking.structure.min_extent_m,
                                   pipeline.tracking.structure.max_free_share)
            : maps::StructureGrid();
    const double margin = pipeline.structure_margin_m;
    const perception::IsStructure is_structure = [&structure, margin](double x, double y) {
      return structure.Near(x, y, margin);
    };
    const sim::DetectorEval e = sim::EvaluateLidarDetector(
        log, detector, config, structure.empty() ? perception::IsStructure() : is_structure);
    total.Add(e);
    nlohmann::json j = DetectorEvalToJson(e);
    j["mission"] = log.info.mission_id;
    missions.push_back(std::move(j));
  }
  if (const auto path = cl.Optional("--misses")) WriteMisses(*path, total.misses);
  nlohmann::json j = DetectorEvalToJson(total);
  j["missions"] = std::move(missions);
  j["range_m"] = config.range_m;
  j["structure_subtracted"] = subtract;
  j["model_version"] = version;
  out << j.dump() << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> LidarCommands() {
  const OptionSpec model = Option("--model", "libsvm model (default: the shipped FLOBOT model)");
  const OptionSpec range = Option("--range", "its svm-scale range file");
  const OptionSpec layout = Option("--layout", "feature layout: flobot71 (default) or online61");
  const OptionSpec threshold = Option("--threshold", "person probability threshold");
  const OptionSpec config = Option("--config", "a server config file: its lidar section");
  return {
      {"detect-humans",
       "Detect people in lidar clouds: one JSON line per file (sensor frame)",
       {model, range, layout, threshold, config,
        FlagOption("--candidates", "print every cluster with its features and probability")},
       "CLOUD.pcd|CLOUD.bin files",
       DetectHumans},
      {"train-svm",
       "Train the person classifier from cluster clouds or a libsvm feature file",
       {Option("--positives", "person clusters: files or folders, comma-separated"),
        Option("--negatives", "other clusters: files or folders, comma-separated"),
        Option("--features", "FILE.libsvm (instead of --positives/--negatives)"),
        RequiredOption("--out-model", "where to write the model"),
        RequiredOption("--out-range", "where to write the scaling range"), layout,
        Option("--folds", "cross-validation folds (default 5)")},
       "",
       TrainSvmCommand},
      {"eval-detector",
       "Score the detector against labelled boxes (precision, recall, F1)",
       {RequiredOption("--clouds", "cloud files or folders, comma-separated"),
        Option("--labels", "folder of L-CAS label .txt files"),
        Option("--boxes", "BOXES.csv (instead of --labels)"), model, range, layout, threshold,
        Option("--iou", "box overlap that counts as a match (default 0.5)"), config},
       "",
       EvalDetector},
      {"eval-lidar",
       "Score the lidar detector frame by frame on simulated mission logs against the people in "
       "sight: candidate recall (by bearing), precision, recall and F1",
       {model, range, layout, threshold, config,
        Option("--db", "score a classifier stored in this map store (e.g. learnt online)"),
        Option("--model-version", "with --db: which stored version (default: the active one)"),
        Option("--max-range", "lidar-to-person distance that counts, m (default 15)"),
        Option("--every", "every n-th lidar frame (default 5)"),
        Option("--misses", "MISSES.csv: the observable people without a candidate, per frame"),
        FlagOption("--no-structure",
                   "look for people among every return, not only those off the site's structure "
                   "(as the log's own frames map it)")},
       "mission log folders (with truth/)",
       EvalLidar},
  };
}

}  // namespace cleanmap::server
