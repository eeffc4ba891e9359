#include "server/floor_commands.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "perception/floor/dirt_eval.h"
#include "perception/floor/floor_json.h"
#include "perception/floor/image_io.h"
#include "server/command_line.h"
#include "server/server_config.h"

namespace cleanmap::server {
namespace {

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
      const auto r = perception::ProcessFloorFrame(frame, config);
      eval.Add(r.dirt.pixel_score, truth, r.dirt.mask, r.segmentation.floor);
    } else {
      const perception::MaskImage everywhere(color.width, color.height, 255);
      const auto r = perception::DetectDirt(color, everywhere, config.dirt);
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
                        {"threshold", config.dirt.threshold},
                        {"auc", eval.Auc()},
                        {"iou", eval.Iou()},
                        {"roc", roc}}
             .dump()
      << "\n";
  return 0;
}

}  // namespace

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
        Option("--points", "ROC points (default 20)")},
       "",
       EvalDirtCommand},
  };
}

}  // namespace cleanmap::server
