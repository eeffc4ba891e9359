#include "recordings/bag_topics.h"

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/errors.h"

namespace cleanmap::recordings {
namespace {

using nlohmann::json;

std::map<std::string, std::vector<std::string> BagTopics::*> Members() {
  return {{"lidar", &BagTopics::lidar},
          {"laser", &BagTopics::laser},
          {"rgbd_depth", &BagTopics::rgbd_depth},
          {"rgbd_color", &BagTopics::rgbd_color},
          {"rgbd_info", &BagTopics::rgbd_info},
          {"floor_color", &BagTopics::floor_color},
          {"floor_depth", &BagTopics::floor_depth},
          {"floor_info", &BagTopics::floor_info},
          {"odometry", &BagTopics::odometry},
          {"tf", &BagTopics::tf},
          {"tf_static", &BagTopics::tf_static},
          {"mission", &BagTopics::mission},
          {"map_frames", &BagTopics::map_frames},
          {"base_frames", &BagTopics::base_frames}};
}

}  // namespace

BagTopics ReadBagTopics(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot read the topics file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InvalidInput(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw InvalidInput(path + ": a topics file is a JSON object");
  BagTopics topics;
  const auto members = Members();
  for (const auto& [key, value] : j.items()) {
    const auto member = members.find(key);
    if (member == members.end()) throw InvalidInput(path + ": unknown member \"" + key + "\"");
    std::vector<std::string> names;
    if (value.is_string()) names.push_back(value.get<std::string>());
    if (value.is_array()) {
      for (const json& name : value) {
        if (!name.is_string()) throw InvalidInput(path + ": " + key + " must list strings");
        names.push_back(name.get<std::string>());
      }
    }
    if (!value.is_string() && !value.is_array()) {
      throw InvalidInput(path + ": " + key + " must be a string or an array of strings");
    }
    topics.*(member->second) = std::move(names);
  }
  return topics;
}

std::string BagTopicsJson(const BagTopics& topics) {
  json j = json::object();
  for (const auto& [key, member] : Members()) j[key] = topics.*member;
  return j.dump();
}

}  // namespace cleanmap::recordings
