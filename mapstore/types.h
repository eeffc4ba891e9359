// Records only the map store keeps: trained models, API tokens and the floor images a site keeps.
// The mission records are in maps/mission_data.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "maps/mission_data.h"

namespace cleanmap::mapstore {

// A trained classifier as stored: opaque model and range files plus JSON metadata. `kind` names
// what it classifies (e.g. "lidar-person"); versions count up per kind from 1.
struct ModelRecord {
  std::string kind;
  int64_t version = 0;
  double created_at = 0.0;
  std::string model;     // the model file's bytes
  std::string range;     // the scaling file's bytes
  std::string metadata;  // JSON object
  bool active = false;
};

// An API token as stored: never the token itself, only its SHA-256.
struct TokenRecord {
  std::string name;
  std::string role;  // robot | operator | viewer
  std::string hash;  // 32 raw bytes
  double created_at = 0.0;
  bool revoked = false;
  // Scopes. robot: the one robot a robot token acts for, owning the missions it starts (empty:
  // any robot, e.g. a fleet gateway). sites: the sites the token may touch (empty: all).
  std::string robot;
  std::vector<std::string> sites;
};

// A kept floor-camera image (maps::FloorImage) as listed: which frame, not its pixels.
struct FloorImageInfo {
  int64_t id = 0;  // unique in the store
  std::string mission_id;
  maps::Pose pose;
  int64_t color_bytes = 0;
  int64_t depth_bytes = 0;
};

enum class FloorImagePart { kColor, kDepth };

}  // namespace cleanmap::mapstore
