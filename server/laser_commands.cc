#include "server/laser_commands.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "common/errors.h"
#include "perception/laser/leg_detector.h"
#include "perception/laser/leg_training.h"
#include "server/command_line.h"

namespace cleanmap::server {
namespace {

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  if (items.empty()) throw InvalidInput("an empty file list");
  return items;
}

int TrainLegsCommand(const CommandLine& cl, std::ostream& out) {
  perception::LegForestConfig forest;
  forest.trees = cl.Integer("--trees", forest.trees);
  if (forest.trees < 1 || forest.trees > 1000) throw InvalidInput("--trees must be 1..1000");
  const perception::SegmentationConfig segmentation;
  // --holdout F: one labelled file kept out of training and scored, with the last quarter of
  // the negative scans.
  const auto holdout = cl.Optional("--holdout");
  perception::LegTrainingSet train, test;
  for (const std::string& path : SplitList(cl.Required("--positive"))) {
    train.Append(perception::LegSamplesFromPositiveScans(perception::ReadScanCsvFile(path, true),
                                                         segmentation));
  }
  for (const std::string& path : SplitList(cl.Required("--negative"))) {
    auto scans = perception::ReadScanCsvFile(path, false);
    const auto split =
        holdout ? scans.begin() + static_cast<std::ptrdiff_t>(scans.size() * 3 / 4) : scans.end();
    train.Append(perception::LegSamplesFromNegativeScans({scans.begin(), split}, segmentation));
    test.Append(perception::LegSamplesFromNegativeScans({split, scans.end()}, segmentation));
  }
  if (holdout) {
    test.Append(perception::LegSamplesFromPositiveScans(perception::ReadScanCsvFile(*holdout, true),
                                                        segmentation));
  }
  const auto classifier = perception::LegClassifier::Train(train.samples, train.labels, forest);
  classifier.Save(cl.Required("--out"));
  int legs = 0;
  for (int l : train.labels) legs += l;
  nlohmann::json result = {
      {"samples", train.samples.size()}, {"legs", legs}, {"trees", forest.trees}};
  if (holdout) {
    const auto score = perception::EvaluateLegClassifier(
        classifier, test, perception::LegDetectorConfig{}.leg_threshold);
    result["holdout"] = {
        {"precision", score.precision()}, {"recall", score.recall()}, {"f1", score.f1()}};
  }
  out << result.dump() << "\n";
  return 0;
}

int DetectLegsCommand(const CommandLine& cl, std::ostream& out) {
  perception::LegDetectorConfig config;
  config.model_path = cl.Optional("--model").value_or(config.model_path);
  const perception::LegDetector detector(config);
  for (const auto& s : perception::ReadScanCsvFile(cl.Required("--scans"), false)) {
    nlohmann::json people = nlohmann::json::array();
    for (const auto& p : detector.DetectPeople(s.scan)) {
      people.push_back({{"x", p.position.x()},
                        {"y", p.position.y()},
                        {"legs", p.legs},
                        {"probability", p.probability}});
    }
    out << nlohmann::json{{"t", s.scan.t}, {"people", people}}.dump() << "\n";
  }
  return 0;
}

}  // namespace

std::vector<CommandSpec> LaserCommands() {
  return {
      {"train-legs",
       "Train the leg classifier (random forest) from leg_tracker-style scan CSV files",
       {RequiredOption("--positive", "labelled scans with legs, comma-separated"),
        RequiredOption("--negative", "scans without people, comma-separated"),
        RequiredOption("--out", "FOREST.yml"), Option("--trees", "forest size (default 60)"),
        Option("--holdout", "a labelled file kept out of training and scored")},
       "",
       TrainLegsCommand},
      {"detect-legs",
       "Detect people in 2D laser scans: one JSON line per scan (laser frame)",
       {RequiredOption("--scans", "SCANS.csv"),
        Option("--model", "FOREST.yml (default: the shipped forest)")},
       "",
       DetectLegsCommand},
  };
}

}  // namespace cleanmap::server
