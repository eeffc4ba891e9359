#include "perception/floor/floor_json.h"

namespace cleanmap::perception {

nlohmann::json FloorResultToJson(const FloorFrameResult& r, const DirtDetectorConfig& dirt,
                                 bool in_map) {
  using nlohmann::json;
  const auto& f = r.floor;
  json floor = {{"frame", "camera"},
                {"normal", {f.normal.x(), f.normal.y(), f.normal.z()}},
                {"offset_m", f.offset},
                {"camera_height_m", f.Height(Eigen::Vector3d::Zero())},
                {"curvature", json::array()},
                {"inlier_fraction", f.inlier_fraction},
                {"floor_pixel_fraction", r.segmentation.floor_fraction}};
  for (int k = 0; k < 6; ++k) floor["curvature"].push_back(f.quadratic(k));
  json objects = json::array();
  for (size_t k = 0; k < r.segmentation.objects.size(); ++k) {
    const FloorObject& o = r.segmentation.objects[k];
    json j = {{"camera", {o.centroid.x(), o.centroid.y(), o.centroid.z()}},
              {"width_m", o.width_m},
              {"length_m", o.length_m},
              {"height_m", o.height_m},
              {"pixels", o.pixels},
              {"bbox_px", {o.u0, o.v0, o.u1, o.v1}}};
    if (in_map && k < r.objects.size()) j["map"] = {r.objects[k].x, r.objects[k].y};
    objects.push_back(j);
  }
  json dirty = json::array();
  int dirty_count = 0;
  for (const DirtBlock& b : r.dirt.blocks) {
    if (!b.dirty) continue;
    ++dirty_count;
    dirty.push_back({{"x", b.x}, {"y", b.y}, {"score", b.score}});
  }
  json out = {{"floor", floor},
              {"objects", objects},
              {"dirt",
               {{"decided", r.dirt.decided},
                {"block_px", dirt.block_px},
                {"step_px", dirt.step_px},
                {"threshold", dirt.threshold},
                {"blocks", r.dirt.blocks.size()},
                {"dirty_blocks", dirty_count},
                {"dirty", dirty}}}};
  if (in_map) {
    int dirty_cells = 0;
    for (const auto& c : r.cells) dirty_cells += c.dirty;
    out["cells_observed"] = r.cells.size();
    out["dirty_cells"] = dirty_cells;
  }
  return out;
}

}  // namespace cleanmap::perception
