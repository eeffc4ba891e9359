#include "perception/rgbd/rgbd_json.h"

namespace cleanmap::perception {
namespace {

using nlohmann::json;

json Xyz(const Eigen::Vector3d& p) { return {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}; }

json FloorJson(const std::optional<CameraFloor>& floor) {
  if (!floor) return nullptr;
  return {{"frame", "camera_optical"},
          {"normal", {floor->normal.x(), floor->normal.y(), floor->normal.z()}},
          {"camera_height_m", floor->offset}};
}

json UpperBodiesJson(const UpperBodies& found) {
  json list = json::array();
  for (const UpperBody& b : found.detections) {
    list.push_back({{"box", {{"u", b.u}, {"v", b.v}, {"side", b.side}}},
                    {"score", b.score},
                    {"position", Xyz(b.position)},
                    {"height_m", b.height}});
  }
  return list;
}

json LegsJson(const RgbdLegs& found) {
  json pairs = json::array();
  for (const LegPair& p : found.pairs) {
    json legs = json::array();
    for (const int index : {p.first, p.second}) {
      const RgbdLeg& leg = found.legs[static_cast<size_t>(index)];
      legs.push_back({{"position", Xyz(leg.centre)},
                      {"height_m", leg.height},
                      {"width_m", leg.width},
                      {"points", leg.points}});
    }
    pairs.push_back({{"position", Xyz(p.position)}, {"similarity", p.similarity}, {"legs", legs}});
  }
  return pairs;
}

}  // namespace

json RgbdPeopleToJson(const RgbdPeople& people) {
  const bool legs_floor = people.legs.floor.has_value();
  return {{"frame", "camera_optical"},
          {"floor", FloorJson(people.upper_bodies.floor)},
          {"regions", people.upper_bodies.regions},
          {"upper_bodies", UpperBodiesJson(people.upper_bodies)},
          {"leg_candidates", static_cast<int>(people.legs.legs.size())},
          {"leg_pairs", legs_floor ? LegsJson(people.legs) : json::array()}};
}

}  // namespace cleanmap::perception
