// The server's configuration: one JSON file mapped onto each component's Config struct, in this
// one place, with every value validated. Command-line options override the file.
//
//   {
//     "http":  {"bind": "127.0.0.1", "port": 8080, "threads": 128, "max_upload_bytes": 67108864,
//               "read_timeout_s": 5, "write_timeout_s": 5, "keep_alive_max": 100,
//               "keep_alive_timeout_s": 5, "web_root": "web"},
//     "api":   {"max_body_bytes": 4194304, "max_frame_bytes": 33554432,
//               "heatmap_cache_entries": 512, "max_layer_cells": 1000000},
//     "lidar": {"model": "data/models/flobot/pedestrian.model",
//               "range": "data/models/flobot/pedestrian.range", "threshold": 0.7,
//               "mount_x": 0, "mount_y": 0, "mount_z": 0,       // lidar in the robot frame, m
//               "mount_roll": 0, "mount_pitch": 0, "mount_yaw": 0,  // radians
//               "z_min": -0.8, "z_max": 2.0, "ring_widths": [2, 3, 3, 3, 3, 3, 3, 2, 3, 3, 3, 3, 3,
//               3], "tolerance_step": 0.1, "min_cluster_points": 5, "max_cluster_points": 30000,
//               "volume_filter": true, "min_width": 0.2, "max_width": 1.0,
//               "min_height": 0.5, "max_height": 2.0},
//     "store": {"synchronous_full": true, "busy_timeout_ms": 5000},
//     "human_layers": {"footprint_radius_m": 10, "max_track_gap_s": 10, "max_pose_gap_s": 10}
//   }
#pragma once

#include <string>

#include "api/api_context.h"
#include "api/http_server.h"
#include "mapstore/map_store.h"

namespace cleanmap::server {

struct ServerConfig {
  api::HttpServerConfig http;
  api::ApiConfig api;
  mapstore::MapStoreConfig store;
};

// Applies a config file's values over `config`. Throws InvalidInput naming the key for an
// unknown key, a wrong type or a value out of range.
void ApplyConfigFile(const std::string& path, ServerConfig* config);
// Checks the ranges of everything (also values set from the command line).
void ValidateConfig(const ServerConfig& config);

}  // namespace cleanmap::server
