// The server's configuration: one JSON file mapped onto each component's Config struct, in this
// one place, with every value validated. Command-line options override the file.
//
//   {
//     "http":  {"bind": "127.0.0.1", "port": 8080, "threads": 16, "max_upload_bytes": 67108864,
//               "max_connections": 1024, "max_buffered_bytes": 268435456,
//               "max_header_bytes": 32768, "max_headers": 100, "read_timeout_s": 10,
//               "write_timeout_s": 10, "min_transfer_rate": 16384, "keep_alive_max": 100,
//               "keep_alive_timeout_s": 5, "web_root": "web"},
//     "api":   {"max_body_bytes": 4194304, "max_frame_bytes": 33554432,
//               "heatmap_cache_entries": 512, "max_layer_cells": 1000000},
//     "lidar": {"model": "data/models/flobot/pedestrian.model",
//               "range": "data/models/flobot/pedestrian.range", "threshold": 0.7,
//               "mount_x": 0, "mount_y": 0, "mount_z": 0.8,     // lidar in the robot frame, m
//               "mount_roll": 0, "mount_pitch": 0, "mount_yaw": 0,  // radians
//               "ground": "fitted_plane" (or "sensor_height": the mount's level floor, or
//               "pass_through": the reference, z within [z_min, z_max] in the sensor frame),
//               "ground_margin": 0.12, "join_rings": true (false: the reference),
//               "z_min": -0.8, "z_max": 2.0, "ring_widths": [2, 3, 3, 3, 3, 3, 3, 2, 3, 3, 3, 3, 3,
//               3], "tolerance_step": 0.1, "min_cluster_points": 5, "max_cluster_points": 30000,
//               "volume_filter": true, "volume_frame": "sensor_axes" (the reference; or
//               "cluster_axes", bearing-invariant), "min_width": 0.2, "max_width": 1.0,
//               "min_thickness": 0.05, "split_tolerance": 0.1 (too wide clusters split from
//               above; 0: never, as the reference), "max_split_width": 3.0, "min_standoff":
//               0.15 (wider ones: only pieces this far in front of the rest; 0: never split),
//               "min_height": 0.5, "max_height": 2.0},
//     "store": {"synchronous_full": true, "busy_timeout_ms": 5000},
//     "human_layers": {"footprint_radius_m": 10, "max_track_gap_s": 10, "max_pose_gap_s": 10},
//     "tracker": {"filter": "ukf", "gate_probability": 0.01, "std_limit": 1.0,  // std_limit in m
//                 "acceleration_noise": 1.5, "initial_velocity_std": 1.0,     // m/s^2, m/s
//                 "max_initiation_speed": 2.5, "detection_probability": 0.9,  // m/s, NNJPDA
//                 "clutter_density": 0.05, "particles": 300,                  // per m^2, pf only
//                 "reorder_window_s": 0.5, "max_live_missions": 1024, "min_track_points": 5,
//                 "stitching": true, "stitch_max_gap_s": 8, "stitch_radius_m": 0.5,
//                 "stitch_radius_per_s": 0.5,  // pieces of one walk joined (track_stitching.h)
//                 "detectors": [{"name": "lidar", "model": "cartesian", "noise_std": [0.1, 0.1],
//                                "association": "nnjpda", "seq_size": 3, "seq_time": 1.0},
//                               {"name": "legs", "model": "polar", "noise_std": [0.1, 0.05],
//                                "association": "nn", "seq_size": 4, "seq_time": 1.0}, ...]},
//     "online_learning": {"enabled": false, "positives_per_round": 20,
//                         "negatives_per_round": 20, "max_rounds": 3, "keep_models": 5,
//                         "samples_per_trajectory": 5, "holdout_every": 4, "segment_s": 10,
//                         "static_min_duration_s": 30, "keep_support_vectors": false,
//                         "threshold": 0.7, "human_min_path": 3.0, "human_min_speed": 0.3,
//                         "human_max_speed": 1.0, "static_max_path": 0.2,
//                         "static_max_speed": 0.2, "static_max_variance": 0.02,
//                         "path_step_s": 2.0},
//     "floor": {"fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5,      // pixels
//               "mount_x": 0.3, "mount_y": 0, "mount_z": 0.55,       // camera body in robot, m
//               "mount_roll": 0, "mount_pitch": 0.873, "mount_yaw": 0,  // rad
//               "noise_a": 0.0012, "noise_b": 0.0019, "noise_z0": 0.4,  // sigma(z) = a + b(z-z0)^2
//               "inlier_sigmas": 3, "max_range_m": 4, "ransac_iterations": 150, "curved": true,
//               "object_min_sigmas": 3, "object_min_height_m": 0.008, "object_min_pixels": 30,
//               "object_margin_px": 8,
//               "dirt_reference": false,      // true: the FLOBOT block-gradient detector
//               "dirt_novelty_threshold": 8, "dirt_floor_components": 8,
//               "dirt_memory_frames": 20, "dirt_glare_level": 245,
//               // the reference detector's:
//               "dirt_block_px": 16, "dirt_step_px": 8,
//               "dirt_min_floor_fraction": 0.97, "dirt_components": 3,
//               "dirt_training_blocks": 150, "dirt_em_iterations": 10, "dirt_threshold": 20,
//               "cell_dirty_fraction": 0.05, "min_cell_pixels": 120, "min_cell_dirt_samples": 24,
//               "projection_stride_px": 4},
//     "cleaning": {"wet_max_people": 0.2,                      // wet scrubbing only below this
//                  "hours": {"mon": ["06:00-09:00", "20:00-23:00"], "sun": []},  // local; default
//                                                            // all day; [] closed
//                  "excluded": ["12:00-13:00", "2026-12-24T00:00:00Z/2026-12-27T00:00:00Z"],
//                  "sites": {"airport": {"wet_max_people": 0.05, "hours": {...}}}},  // per site
//     "legs":  {"model": "data/models/legs/leg_forest.yml.gz", "leg_threshold": 0.7,
//               "single_leg_threshold": 0.75, "max_pair_distance_m": 0.6,
//               "jump_distance_m": 0.13, "min_points": 3, "max_width_m": 0.8,
//               "mount_x": 0, ..., "mount_yaw": 0},   // 2D laser in the robot frame (scan2d route)
//     "static_map": {"resolution_m": 0.1, "max_range_m": 12, "z_min_m": 0.15, "z_max_m": 1.5,
//                    "every_nth_frame": 10},  // lidar frames (live and replayed) into the OctoMap
//     "rgbd":  {"template": "data/models/rgbd/upper_body_template.yaml",  // the forward camera
//               "fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5,    // pixels, 640x480 frames
//               "mount_x": 0.35, "mount_y": 0, "mount_z": 0.55, "mount_roll": 0, ...,
//               "max_depth_m": 7, "upper_body_max_score": 0.25,
//               "min_head_height_m": 1.0, "max_head_height_m": 2.1, "find_legs": true,
//               "leg_voxel_m": 0.02, "leg_max_foot_height_m": 0.2,
//               "leg_min_pair_similarity": 0.8, "leg_max_pair_distance_m": 1.0,
//               "upper_body_centre_behind_m": 0.1, "leg_centre_behind_m": 0.03},
//     "retention": {"raw_days": 30}   // trajectories and detections deleted after (0: kept)
//   }
#pragma once

#include <string>

#include "api/api_context.h"
#include "api/http_server.h"
#include "mapstore/map_store.h"
#include "pipeline/pipeline_config.h"

namespace cleanmap::server {

struct ServerConfig {
  api::HttpServerConfig http;
  api::ApiConfig api;
  pipeline::PipelineConfig pipeline;  // the same for `serve` and `replay`
  mapstore::MapStoreConfig store;
};

// The built-in configuration: every component's defaults, with the shipped models and the tablet
// page found where cleanmap is installed (data_paths.h).
ServerConfig DefaultServerConfig();

// Applies a config file's values over `config`. Relative paths in the file are relative to the
// file's folder. Throws InvalidInput naming the key for an
// unknown key, a wrong type or a value out of range.
void ApplyConfigFile(const std::string& path, ServerConfig* config);
// Checks the ranges of everything (also values set from the command line).
void ValidateConfig(const ServerConfig& config);

}  // namespace cleanmap::server
