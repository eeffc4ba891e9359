// The floor_images table: the floor-camera frames a site opts in to keeping
// (maps::Site::floor_image_days), PNGs as the robot sent them, one per mission and frame time.
// mapstore-internal; like every repository, it only runs SQL (site_repository.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mapstore/types.h"

namespace cleanmap::mapstore {

class Database;

// InvalidInput unless the pose is valid and both PNGs are non-empty and within
// kMaxFloorImageBytes together.
void ValidateFloorImage(const maps::FloorImage& image);

class FloorImageRepository {
 public:
  explicit FloorImageRepository(Database& db) : db_(db) {}

  // A frame sent twice (same mission and time) is kept once.
  void Insert(const std::string& mission_id, const maps::FloorImage& image);
  // The site's images in the order they were kept (by id); of one mission if given. At most
  // `limit`, of ids above `after` (a listing's next page).
  std::vector<FloorImageInfo> List(const std::string& site_id,
                                   const std::optional<std::string>& mission_id, int64_t after,
                                   int limit);
  // One PNG of an image of the site; nullopt if the site has no such image.
  std::optional<std::string> ReadPng(const std::string& site_id, int64_t id, FloorImagePart part);
  bool Delete(const std::string& site_id, int64_t id);
  void DeleteMission(const std::string& mission_id);
  // Every image taken before `now` less its site's floor_image_days (all of a site that keeps
  // none); how many were deleted.
  int64_t DeleteExpired(double now);

 private:
  Database& db_;
};

}  // namespace cleanmap::mapstore
