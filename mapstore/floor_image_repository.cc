#include "mapstore/floor_image_repository.h"

#include "common/errors.h"
#include "mapstore/database.h"
#include "mapstore/limits.h"
#include "mapstore/sample_repository.h"

namespace cleanmap::mapstore {
namespace {

// The site's image `id`, as a condition on floor_images with the site at ?1 and the id at ?2.
constexpr const char* kOfSite =
    " WHERE id = ?2 AND mission_id IN (SELECT id FROM missions WHERE site_id = ?1)";

}  // namespace

void ValidateFloorImage(const maps::FloorImage& image) {
  ValidatePoses(std::span<const maps::Pose>(&image.pose, 1));
  if (image.color_png.empty() || image.depth_png.empty()) {
    throw InvalidInput("a kept floor image needs both its colour and its depth PNG");
  }
  if (image.color_png.size() + image.depth_png.size() > kMaxFloorImageBytes) {
    throw InvalidInput("a floor image's PNGs may take up to " +
                       std::to_string(kMaxFloorImageBytes >> 20) + " MiB together");
  }
}

void FloorImageRepository::Insert(const std::string& mission_id, const maps::FloorImage& image) {
  db_.Prepare(
         "INSERT INTO floor_images(mission_id, t, x, y, yaw, color_png, depth_png) "
         "VALUES(?, ?, ?, ?, ?, ?, ?) ON CONFLICT(mission_id, t) DO NOTHING")
      .Bind(1, mission_id)
      .Bind(2, image.pose.t)
      .Bind(3, image.pose.x)
      .Bind(4, image.pose.y)
      .Bind(5, image.pose.yaw)
      .BindBlob(6, image.color_png)
      .BindBlob(7, image.depth_png)
      .Run();
}

std::vector<FloorImageInfo> FloorImageRepository::List(const std::string& site_id,
                                                       const std::optional<std::string>& mission_id,
                                                       int64_t after, int limit) {
  Statement s = db_.Prepare(
      "SELECT f.id, f.mission_id, f.t, f.x, f.y, f.yaw, length(f.color_png), length(f.depth_png) "
      "FROM floor_images f JOIN missions m ON m.id = f.mission_id "
      "WHERE m.site_id = ?1 AND (CAST(?2 AS TEXT) IS NULL OR f.mission_id = ?2) AND f.id > ?3 "
      "ORDER BY f.id LIMIT ?4");
  s.Bind(1, site_id);
  if (mission_id) {
    s.Bind(2, *mission_id);
  } else {
    s.BindNull(2);
  }
  s.Bind(3, after).Bind(4, limit);
  std::vector<FloorImageInfo> out;
  while (s.Step()) {
    FloorImageInfo info;
    info.id = s.ColumnInt(0);
    info.mission_id = s.ColumnText(1);
    info.pose = {s.ColumnDouble(2), s.ColumnDouble(3), s.ColumnDouble(4), s.ColumnDouble(5)};
    info.color_bytes = s.ColumnInt(6);
    info.depth_bytes = s.ColumnInt(7);
    out.push_back(std::move(info));
  }
  return out;
}

std::optional<std::string> FloorImageRepository::ReadPng(const std::string& site_id, int64_t id,
                                                         FloorImagePart part) {
  const char* column = part == FloorImagePart::kColor ? "color_png" : "depth_png";
  Statement s = db_.Prepare(std::string("SELECT ") + column + " FROM floor_images" + kOfSite);
  s.Bind(1, site_id).Bind(2, id);
  if (!s.Step()) return std::nullopt;
  return std::string(s.ColumnBlob(0));
}

bool FloorImageRepository::Delete(const std::string& site_id, int64_t id) {
  db_.Prepare(std::string("DELETE FROM floor_images") + kOfSite).Bind(1, site_id).Bind(2, id).Run();
  return db_.Changes() > 0;
}

void FloorImageRepository::DeleteMission(const std::string& mission_id) {
  db_.Prepare("DELETE FROM floor_images WHERE mission_id = ?").Bind(1, mission_id).Run();
}

int64_t FloorImageRepository::DeleteExpired(double now) {
  db_.Prepare(
         "DELETE FROM floor_images WHERE mission_id IN (SELECT m.id FROM missions m JOIN sites s "
         "ON s.id = m.site_id WHERE floor_images.t < ?1 - s.floor_image_days * 86400.0)")
      .Bind(1, now)
      .Run();
  return db_.Changes();
}

}  // namespace cleanmap::mapstore
