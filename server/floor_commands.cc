#include "server/floor_commands.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "missionlog/mission_log.h"
#include "perception/floor/dirt_eval.h"
#include "perception/floor/floor_json.h"
#include "perception/floor/image_io.h"
#include "planning/mission_report.h"
#include "server/command_line.h"
#include "server/server_config.h"
#include "server/store_options.h"
#include "sim/dirt_map_eval.h"

namespace cleanmap::server {
namespace {

// The floor section of --config (if given), then --intrinsics over it.
perception::FloorPipelineConfig FloorConfig(const CommandLine& cl) {
  ServerConfig server = DefaultServerConfig();
  if (const auto path = cl.Optional("--config")) ApplyConfigFile(*path, &server);
  if (const auto k = cl.Optional("--intrinsics"))
    server.pipeline.floor.intrinsics = ParseIntrinsics(*k);
  ValidateConfig(server);
  return server.pipeline.floor;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary);
  file << bytes;
  if (!file) throw InvalidInput(path + ": cannot write");
}

int DetectFloorCommand(const CommandLine& cl, std::ostream& out) {
  const std::string color = cl.Required("--color"), depth = cl.Required("--depth");
  if (!cl.Optional("--intrinsics") && !cl.Optional("--config")) {
    throw InvalidInput("--intrinsics fx,fy,cx,cy is required (or a --config with a floor section)");
  }
  const perception::FloorPipelineConfig config = FloorConfig(cl);
  perception::FloorFrame frame;
  frame.color = perception::DecodeColor(perception::ReadFileBytes(color), color);
  frame.depth = perception::DecodeDepth(perception::ReadFileBytes(depth), depth);
  if (const auto ignore = cl.Optional("--ignore")) {
    frame.ignore = perception::DecodeMask(perception::ReadFileBytes(*ignore), *ignore);
  }
  const auto result = perception::ProcessFloorFrame(frame, config);
  if (const auto mask = cl.Optional("--out-mask")) {
    WriteBytes(*mask, perception::EncodePng(result.dirt.mask));
  }
  out << perception::FloorResultToJson(result, config.dirt, /*in_map=*/false).dump() << "\n";
  return 0;
}

// Images NAME.png (colour) with an optional NAME.depth.png beside them and masks NAME.png in
// the masks folder. With depth, the whole pipeline runs and the floor it finds is evaluated;
// without, the whole image is taken as floor.
int EvalDirtCommand(const CommandLine& cl, std::ostream& out) {
  const std::filesystem::path images = cl.Required("--images"), masks = cl.Required("--masks");
  if (!std::filesystem::is_directory(images) || !std::filesystem::is_directory(masks)) {
    throw InvalidInput("--images and --masks must be folders");
  }
  const perception::FloorPipelineConfig config = FloorConfig(cl);
  std::vector<std::filesystem::path> colours;
  for (const auto& entry : std::filesystem::directory_iterator(images)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".png" && name.find(".depth.png") == std::string::npos) {
      colours.push_back(entry.path());
    }
  }
  std::sort(colours.begin(), colours.end());
  if (colours.empty()) throw InvalidInput(images.string() + ": no .png images");
  perception::DirtEvaluation eval;
  int with_depth = 0;
  // With --carry the images are frames of one floor in order, and the floor model goes from one
  // to the next as in a mission; without, each image is judged alone.
  const bool carry = cl.Flag("--carry");
  perception::FloorAppearanceModel memory(config.dirt.appearance);
  for (const auto& path : colours) {
    const std::string stem = path.stem().string();
    const auto mask_path = masks / (stem + ".png");
    if (!std::filesystem::exists(mask_path)) {
      throw InvalidInput(path.string() + ": no mask " + mask_path.string());
    }
    const auto truth =
        perception::DecodeMask(perception::ReadFileBytes(mask_path.string()), mask_path.string());
    const auto color =
        perception::DecodeColor(perception::ReadFileBytes(path.string()), path.string());
    if (truth.width != color.width || truth.height != color.height) {
      throw InvalidInput(mask_path.string() + ": the mask's size differs from its image's");
    }
    const auto depth_path = images / (stem + ".depth.png");
    if (std::filesystem::exists(depth_path)) {
      ++with_depth;
      perception::FloorFrame frame;
      frame.color = color;
      frame.depth = perception::DecodeDepth(perception::ReadFileBytes(depth_path.string()),
                                            depth_path.string());
      const auto r = perception::ProcessFloorFrame(frame, config, carry ? &memory : nullptr);
      eval.Add(r.dirt.pixel_score, truth, r.dirt.mask, r.segmentation.floor);
    } else {
      const perception::MaskImage everywhere(color.width, color.height, 255);
      const auto r =
          perception::DetectDirt(color, everywhere, config.dirt, carry ? &memory : nullptr);
      eval.Add(r.pixel_score, truth, r.mask, everywhere);
    }
  }
  nlohmann::json roc = nlohmann::json::array();
  for (const auto& p : eval.Roc(cl.Integer("--points", 20))) {
    roc.push_back({{"threshold", p.threshold}, {"tpr", p.tpr}, {"fpr", p.fpr}});
  }
  out << nlohmann::json{{"images", colours.size()},
                        {"with_depth", with_depth},
                        {"dirt_pixels", eval.positives()},
                        {"clean_pixels", eval.negatives()},
                        {"detector", config.dirt.reference ? "reference" : "appearance"},
                        {"carried", carry},
                        {"threshold", config.dirt.reference ? config.dirt.threshold
                                                            : config.dirt.novelty_threshold},
                        {"auc", eval.Auc()},
                        {"recall", eval.Recall()},
                        {"false_positive_rate", eval.FalsePositiveRate()},
                        {"iou", eval.Iou()},
                        {"roc", roc}}
             .dump()
      << "\n";
  return 0;
}

nlohmann::json DirtMapEvalToJson(const sim::DirtMapEval& e) {
  nlohmann::json missed = nlohmann::json::array();
  for (const auto& s : e.missed) {
    missed.push_back({{"x", s.x},
                      {"y", s.y},
                      {"radius", s.radius},
                      {"t_appear", s.t_appear},
                      {"t_cleaned", s.t_cleaned}});
  }
  return {{"cells_observed", e.cells_observed},
          {"dirty_cells", e.dirty_cells},
          {"false_dirty_cells", e.false_dirty_cells},
          {"false_dirty_fraction", e.false_dirty_fraction()},
          {"spills", e.spills},
          {"spills_seen", e.spills_seen},
          {"spills_found", e.spills_found},
          {"spill_recall", e.spill_recall()},
          {"dirt_spots", e.dirt_spots},
          {"spots_on_spills", e.spots_on_spills},
          {"spots_per_spill", e.spots_per_spill()},
          {"missed_spills", missed}};
}

int EvalDirtMapCommand(const CommandLine& cl, std::ostream& out) {
  if (cl.positional().empty()) throw InvalidInput("name at least one mission log folder");
  mapstore::MapStore store(StoreConfig(cl, StoreAccess::kRead));
  sim::DirtMapEvalConfig config;
  config.margin_m = cl.Number("--margin", config.margin_m);
  if (!(config.margin_m >= 0)) throw InvalidInput("--margin must be >= 0");
  sim::DirtMapEval total;
  nlohmann::json missions = nlohmann::json::array();
  for (const std::string& dir : cl.positional()) {
    const missionlog::MissionLog log = missionlog::ReadMissionLog(dir);
    const std::string& id = log.info.mission_id;
    const auto mission = store.FindMission(id);
    if (!mission) throw NotFound("mission '" + id + "' is not in the store");
    const geometry::GridGeometry geometry(store.GetSite(mission->site_id).cell_size);
    std::vector<Eigen::Vector2d> spots;
    for (const auto& spot : planning::BuildMissionReport(store, id).dirt_spots) {
      spots.emplace_back(spot.x, spot.y);
    }
    const auto e = sim::EvaluateDirtMap(
        log, store.ReadMissionLayer(id, maps::StoredLayer::kDirtState), geometry, spots, config);
    total.Add(e);
    nlohmann::json j = DirtMapEvalToJson(e);
    j["mission"] = id;
    missions.push_back(std::move(j));
  }
  nlohmann::json j = DirtMapEvalToJson(total);
  j["missions"] = std::move(missions);
  out << j.dump() << "\n";
  return 0;
}

}  // namespace

perception::CameraIntrinsics ParseIntrinsics(const std::string& text) {
  std::vector<double> v;
  std::string rest = text;
  while (!rest.empty()) {
    const size_t comma = rest.find(',');
    const std::string item = rest.substr(0, comma);
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InvalidInput("--intrinsics must be fx,fy,cx,cy in pixels, got '" + text + "'");
    }
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
  }
  if (v.size() != 4) throw InvalidInput("--intrinsics must be four numbers: fx,fy,cx,cy");
  return {v[0], v[1], v[2], v[3]};
}

std::vector<CommandSpec> FloorCommands() {
  const OptionSpec intrinsics = Option("--intrinsics", "fx,fy,cx,cy in pixels");
  const OptionSpec config = Option("--config", "a server config file: its floor section");
  return {
      {"detect-floor",
       "Floor plane, objects and dirt in one RGB-D frame (JSON, camera frame)",
       {RequiredOption("--color", "C.png or .jpg: 8-bit colour"),
        RequiredOption("--depth", "D.png: 16-bit depth, millimetres"), intrinsics, config,
        Option("--ignore", "M.png: pixels to leave out (non-zero)"),
        Option("--out-mask", "write the dirt mask here (PNG)")},
       "",
       DetectFloorCommand},
      {"eval-dirt",
       "Score the dirt detector on labelled images (pixel ROC, AUC, IoU); NAME.depth.png beside an "
       "image runs the full pipeline",
       {RequiredOption("--images", "folder of NAME.png"),
        RequiredOption("--masks", "folder of NAME.png truth masks"), intrinsics, config,
        Option("--points", "ROC points (default 20)"),
        FlagOption("--carry",
                   "the images are frames of one floor in order: carry the floor model")},
       "",
       EvalDirtCommand},
      {"eval-dirt-map",
       "Score replayed simulated missions' dirt layers against their spills: false-dirty cells, "
       "spills seen and found, the report's dirt spots",
       {RequiredOption("--db", "the map store the missions were replayed into"),
        Option("--margin",
               "a dirty cell this far beyond a spill's rim is that spill's, m "
               "(default 0.2)")},
       "mission log folders (with truth/) of missions in the store",
       EvalDirtMapCommand},
  };
}

}  // namespace cleanmap::server
