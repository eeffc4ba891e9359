#include "perception/lidar/detection_json.h"

namespace cleanmap::perception {

using nlohmann::json;

namespace {
json Vec(const Eigen::Vector3f& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
}  // namespace

json CandidateToJson(const HumanCandidate& c, bool with_features) {
  json j = {{"centroid", Vec(c.centroid)},
            {"box", {{"min", Vec(c.box.min)}, {"max", Vec(c.box.max)}}},
            {"probability", c.probability},
            {"person", c.is_person},
            {"points", c.points.size()}};
  if (with_features) j["features"] = c.features;
  return j;
}

json DetectionsToJson(const std::vector<HumanCandidate>& candidates, bool include_non_people,
                      bool with_features) {
  json list = json::array();
  for (const auto& c : candidates) {
    if (include_non_people || c.is_person) list.push_back(CandidateToJson(c, with_features));
  }
  return list;
}

}  // namespace cleanmap::perception
