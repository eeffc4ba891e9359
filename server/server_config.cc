#include "server/server_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/time_format.h"
#include "maps/local_time.h"
#include "server/data_paths.h"

namespace cleanmap::server {
namespace {

using nlohmann::json;
using Setter = std::function<void(const json&, const std::string& key)>;
using Keys = std::map<std::string, Setter>;
namespace fs = std::filesystem;

template <typename T>
Setter Integer(T* field) {
  return [field](const json& v, const std::string& key) {
    if (!v.is_number_integer()) throw InvalidInput("config " + key + " must be an integer");
    *field = v.get<T>();
  };
}
Setter Number(double* field) {
  return [field](const json& v, const std::string& key) {
    if (!v.is_number()) throw InvalidInput("config " + key + " must be a number");
    *field = v.get<double>();
  };
}
Setter Float(float* field) {
  return [field](const json& v, const std::string& key) {
    if (!v.is_number()) throw InvalidInput("config " + key + " must be a number");
    *field = v.get<float>();
  };
}
Setter Floats(std::vector<float>* field) {
  return [field](const json& v, const std::string& key) {
    if (!v.is_array() || v.empty())
      throw InvalidInput("config " + key + " must be a list of numbers");
    field->clear();
    for (const json& x : v) {
      if (!x.is_number() || !(x.get<float>() > 0.0f)) {
        throw InvalidInput("config " + key + " must hold positive numbers");
      }
      field->push_back(x.get<float>());
    }
  };
}
Setter Boolean(bool* field) {
  return [field](const json& v, const std::string& key) {
    if (!v.is_boolean()) throw InvalidInput("config " + key + " must be true or false");
    *field = v.get<bool>();
  };
}
Setter Text(std::string* field) {
  return [field](const json& v, const std::string& key) {
    if (!v.is_string()) throw InvalidInput("config " + key + " must be a string");
    *field = v.get<std::string>();
  };
}

// A file or folder: relative to `base` (the config file's folder) unless absolute.
Setter Path(std::string* field, const fs::path& base) {
  return [field, base](const json& v, const std::string& key) {
    if (!v.is_string()) throw InvalidInput("config " + key + " must be a string");
    const fs::path given = v.get<std::string>();
    *field = given.empty() || given.is_absolute() ? given.string() : (base / given).string();
  };
}

template <typename E>
Setter Choice(E* field, std::map<std::string, E> names) {
  return [field, names](const json& v, const std::string& key) {
    std::string all;
    for (const auto& [name, value] : names) all += (all.empty() ? "" : ", ") + name;
    if (!v.is_string() || !names.count(v.get<std::string>())) {
      throw InvalidInput("config " + key + " must be one of " + all);
    }
    *field = names.at(v.get<std::string>());
  };
}

// {"mon": ["06:00-09:00", ...], ...}: the days named replace the default (all day); a day given
// an empty list is closed.
Setter CleaningHours(planning::CleaningRules* rules) {
  return [rules](const json& v, const std::string& key) {
    static const char* kDays[] = {"mon", "tue", "wed", "thu", "fri", "sat", "sun"};
    if (!v.is_object()) throw InvalidInput("config " + key + " must be an object by weekday");
    for (const auto& [day, windows] : v.items()) {
      const auto* it = std::find(std::begin(kDays), std::end(kDays), day);
      if (it == std::end(kDays)) {
        throw InvalidInput("config " + key + "." + day + ": weekdays are mon..sun");
      }
      if (!windows.is_array()) {
        throw InvalidInput("config " + key + "." + day + " must be a list of \"HH:MM-HH:MM\"");
      }
      auto& list = rules->hours[static_cast<size_t>(it - std::begin(kDays))];
      list.clear();
      for (const json& w : windows) {
        const auto window =
            w.is_string() ? maps::ParseDailyWindow(w.get<std::string>()) : std::nullopt;
        if (!window) {
          throw InvalidInput("config " + key + "." + day + ": \"" + w.dump() +
                             "\" is not HH:MM-HH:MM with start before end");
        }
        list.push_back(*window);
      }
      std::sort(list.begin(), list.end());
    }
  };
}

// ["12:00-13:00" (every day, local), "2026-12-24T00:00:00Z/2026-12-27T00:00:00Z" (a period)]
Setter CleaningExclusions(planning::CleaningRules* rules) {
  return [rules](const json& v, const std::string& key) {
    if (!v.is_array()) throw InvalidInput("config " + key + " must be a list");
    rules->excluded_daily.clear();
    rules->excluded.clear();
    for (const json& item : v) {
      const std::string text = item.is_string() ? item.get<std::string>() : "";
      if (const auto daily = maps::ParseDailyWindow(text)) {
        rules->excluded_daily.push_back(*daily);
        continue;
      }
      const size_t slash = text.find('/');
      const auto a = slash == std::string::npos
                         ? std::nullopt
                         : ParseRfc3339(std::string_view(text).substr(0, slash));
      const auto b = slash == std::string::npos
                         ? std::nullopt
                         : ParseRfc3339(std::string_view(text).substr(slash + 1));
      if (!a || !b || !(*a < *b)) {
        throw InvalidInput("config " + key + ": \"" + item.dump() +
                           "\" is neither HH:MM-HH:MM nor START/END in RFC 3339");
      }
      rules->excluded.push_back({*a, *b});
    }
  };
}

// Applies an object's keys through `keys`, naming unknown keys.
void ApplyObject(const json& object, const std::string& where,
                 const std::map<std::string, Setter>& keys) {
  if (!object.is_object()) throw InvalidInput("config " + where + " must be an object");
  for (const auto& [key, value] : object.items()) {
    const auto k = keys.find(key);
    if (k == keys.end()) throw InvalidInput("config: unknown key " + where + "." + key);
    k->second(value, where + "." + key);
  }
}

// tracker.detectors: [{"name", "model": cartesian|polar, "noise_std": [a, b], "association":
// nn|nnjpda, "seq_size", "seq_time"}]
Setter Detectors(std::vector<perception::DetectorModel>* field) {
  return [field](const json& v, const std::string& key) {
    if (!v.is_array() || v.empty()) throw InvalidInput("config " + key + " must be a list");
    field->clear();
    for (size_t k = 0; k < v.size(); ++k) {
      perception::DetectorModel d;
      const std::string where = key + "[" + std::to_string(k) + "]";
      ApplyObject(
          v[k], where,
          {{"name", Text(&d.name)},
           {"model", Choice(&d.model,
                            std::map<std::string, perception::ObservationModel>{
                                {"cartesian", perception::ObservationModel::kCartesian},
                                {"polar", perception::ObservationModel::kPolar}})},
           {"noise_std",
            [&d](const json& n, const std::string& nkey) {
              if (!n.is_array() || n.size() != 2 || !n[0].is_number() || !n[1].is_number()) {
                throw InvalidInput("config " + nkey +
                                   " must be two numbers (m, m; or m, rad for polar)");
              }
              d.noise_std = {n[0].get<double>(), n[1].get<double>()};
            }},
           {"association", Choice(&d.association,
                                  std::map<std::string, perception::Association>{
                                      {"nn", perception::Association::kNearestNeighbour},
                                      {"nnjpda", perception::Association::kNnJpda}})},
           {"seq_size", Integer(&d.seq_size)},
           {"seq_time", Number(&d.seq_time)}});
      if (d.name.empty()) throw InvalidInput("config " + where + ".name is required");
      field->push_back(d);
    }
  };
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw InvalidInput("config " + what);
}

Keys HttpKeys(ServerConfig* c, const fs::path& base) {
  return {{"bind", Text(&c->http.bind)},
          {"port", Integer(&c->http.port)},
          {"threads", Integer(&c->http.threads)},
          {"max_upload_bytes", Integer(&c->http.max_upload_bytes)},
          {"read_timeout_s", Integer(&c->http.read_timeout_s)},
          {"write_timeout_s", Integer(&c->http.write_timeout_s)},
          {"keep_alive_max", Integer(&c->http.keep_alive_max)},
          {"keep_alive_timeout_s", Integer(&c->http.keep_alive_timeout_s)},
          {"max_connections", Integer(&c->http.max_connections)},
          {"max_buffered_bytes", Integer(&c->http.max_buffered_bytes)},
          {"max_header_bytes", Integer(&c->http.max_header_bytes)},
          {"max_headers", Integer(&c->http.max_headers)},
          {"min_transfer_rate", Integer(&c->http.min_transfer_rate)},
          {"web_root", Path(&c->http.web_root, base)},
          {"access_log", Boolean(&c->http.access_log)}};
}

Keys ApiKeys(ServerConfig* c) {
  return {{"max_body_bytes", Integer(&c->api.max_body_bytes)},
          {"max_frame_bytes", Integer(&c->api.max_frame_bytes)},
          {"heatmap_cache_entries", Integer(&c->api.heatmap_cache_entries)},
          {"max_layer_cells", Integer(&c->api.max_layer_cells)}};
}

Keys LidarKeys(ServerConfig* c, const fs::path& base) {
  return {{"model", Path(&c->pipeline.lidar.model_path, base)},
          {"range", Path(&c->pipeline.lidar.range_path, base)},
          {"threshold", Number(&c->pipeline.lidar.threshold)},
          {"mount_x", Number(&c->pipeline.lidar_mount.translation.x())},
          {"mount_y", Number(&c->pipeline.lidar_mount.translation.y())},
          {"mount_z", Number(&c->pipeline.lidar_mount.translation.z())},
          {"mount_roll", Number(&c->pipeline.lidar_mount.roll)},
          {"mount_pitch", Number(&c->pipeline.lidar_mount.pitch)},
          {"mount_yaw", Number(&c->pipeline.lidar_mount.yaw)},
          {"ground", Choice(&c->pipeline.lidar.ground.model,
                            {{"fitted_plane", perception::GroundModel::kFittedPlane},
                             {"sensor_height", perception::GroundModel::kSensorHeight},
                             {"pass_through", perception::GroundModel::kPassThrough}})},
          {"ground_margin", Float(&c->pipeline.lidar.ground.margin)},
          {"join_rings", Boolean(&c->pipeline.lidar.clustering.join_across_rings)},
          {"z_min", Float(&c->pipeline.lidar.clustering.z_min)},
          {"z_max", Float(&c->pipeline.lidar.clustering.z_max)},
          {"ring_widths", Floats(&c->pipeline.lidar.clustering.ring_widths)},
          {"tolerance_step", Float(&c->pipeline.lidar.clustering.tolerance_step)},
          {"min_cluster_points", Integer(&c->pipeline.lidar.clustering.min_cluster_points)},
          {"max_cluster_points", Integer(&c->pipeline.lidar.clustering.max_cluster_points)},
          {"volume_filter", Boolean(&c->pipeline.lidar.volume.enabled)},
          {"volume_frame", Choice(&c->pipeline.lidar.volume.frame,
                                  {{"sensor_axes", perception::VolumeFrame::kSensorAxes},
                                   {"cluster_axes", perception::VolumeFrame::kClusterAxes}})},
          {"min_width", Float(&c->pipeline.lidar.volume.min_width)},
          {"max_width", Float(&c->pipeline.lidar.volume.max_width)},
          {"split_tolerance", Float(&c->pipeline.lidar.volume.split_tolerance)},
          {"max_split_width", Float(&c->pipeline.lidar.volume.max_split_width)},
          {"min_standoff", Float(&c->pipeline.lidar.volume.min_standoff)},
          {"min_thickness", Float(&c->pipeline.lidar.volume.min_thickness)},
          {"upper_body_height", Float(&c->pipeline.lidar.volume.upper_body_height)},
          {"upper_body_radius", Float(&c->pipeline.lidar.volume.upper_body_radius)},
          {"upper_body_highest", Float(&c->pipeline.lidar.volume.upper_body_highest)},
          {"min_body_separation", Float(&c->pipeline.lidar.volume.min_body_separation)},
          {"min_height", Float(&c->pipeline.lidar.volume.min_height)},
          {"max_height", Float(&c->pipeline.lidar.volume.max_height)}};
}

Keys StoreKeys(ServerConfig* c) {
  return {{"synchronous_full", Boolean(&c->store.synchronous_full)},
          {"busy_timeout_ms", Integer(&c->store.busy_timeout_ms)}};
}

Keys HumanLayerKeys(ServerConfig* c) {
  return {{"footprint_radius_m", Number(&c->store.human.footprint_radius_m)},
          {"max_track_gap_s", Number(&c->store.human.max_track_gap_s)},
          {"max_pose_gap_s", Number(&c->store.human.max_pose_gap_s)}};
}

Keys TrackerKeys(ServerConfig* c) {
  auto& t = c->pipeline.tracking;
  return {{"filter", Choice(&t.tracker.filter,
                            std::map<std::string, perception::FilterKind>{
                                {"ukf", perception::FilterKind::kUkf},
                                {"ekf", perception::FilterKind::kEkf},
                                {"pf", perception::FilterKind::kParticle}})},
          {"gate_probability", Number(&t.tracker.gate_probability)},
          {"std_limit", Number(&t.tracker.std_limit)},
          {"acceleration_noise", Number(&t.tracker.motion.acceleration_noise)},
          {"initial_velocity_std", Number(&t.tracker.initial_velocity_std)},
          {"max_initiation_speed", Number(&t.tracker.max_initiation_speed)},
          {"detection_probability", Number(&t.tracker.detection_probability)},
          {"clutter_density", Number(&t.tracker.clutter_density)},
          {"particles", Integer(&t.tracker.particles)},
          {"reorder_window_s", Number(&t.reorder.window_s)},
          {"max_live_missions", Integer(&t.max_live_missions)},
          {"min_track_points", Integer(&t.min_track_points)},
          {"duplicates", Boolean(&t.duplicates.enabled)},
          {"duplicate_radius_m", Number(&t.duplicates.radius_m)},
          {"duplicate_share", Number(&t.duplicates.min_share)},
          {"stitching", Boolean(&t.stitching.enabled)},
          {"stitch_max_gap_s", Number(&t.stitching.max_gap_s)},
          {"stitch_radius_m", Number(&t.stitching.base_radius_m)},
          {"stitch_radius_per_s", Number(&t.stitching.radius_per_s)},
          {"reidentify", Boolean(&t.reidentification.enabled)},
          {"reid_max_gap_s", Number(&t.reidentification.max_gap_s)},
          {"reid_gate", Number(&t.reidentification.gate)},
          {"reid_min_looks", Integer(&t.reidentification.min_looks)},
          {"reid_ambiguity_ratio", Number(&t.reidentification.ambiguity_ratio)},
          {"structure_filter", Boolean(&t.structure.enabled)},
          {"structure_radius_m", Number(&t.structure.radius_m)},
          {"structure_min_extent_m", Number(&t.structure.min_extent_m)},
          {"structure_max_free_share", Number(&t.structure.max_free_share)},
          {"detectors", Detectors(&t.tracker.detectors)}};
}

Keys LearningKeys(ServerConfig* c) {
  auto& l = c->pipeline.learning;
  return {{"enabled", Boolean(&l.enabled)},
          {"positives_per_round", Integer(&l.positives_per_round)},
          {"negatives_per_round", Integer(&l.negatives_per_round)},
          {"max_rounds", Integer(&l.max_rounds)},
          {"keep_models", Integer(&l.keep_models)},
          {"samples_per_trajectory", Integer(&l.samples_per_trajectory)},
          {"holdout_every", Integer(&l.holdout_every)},
          {"segment_s", Number(&l.segment_s)},
          {"static_min_duration_s", Number(&l.static_min_duration_s)},
          {"keep_support_vectors", Boolean(&l.keep_support_vectors)},
          {"threshold", Number(&l.threshold)},
          {"human_min_path", Number(&l.labels.human_min_path)},
          {"human_min_speed", Number(&l.labels.human_min_speed)},
          {"human_max_speed", Number(&l.labels.human_max_speed)},
          {"static_max_path", Number(&l.labels.static_max_path)},
          {"static_max_speed", Number(&l.labels.static_max_speed)},
          {"static_max_variance", Number(&l.labels.static_max_variance)},
          {"path_step_s", Number(&l.labels.path_step_s)}};
}

Keys CleaningKeys(ServerConfig* c) {
  return {{"wet_max_people", Number(&c->api.cleaning.wet_max_people)},
          {"hours", CleaningHours(&c->api.cleaning)},
          {"excluded", CleaningExclusions(&c->api.cleaning)},
          // {"SITE": {"wet_max_people", "hours", "excluded"}, ...}: a site's own rules;
          // what a site leaves out is the built-in default, not the values above.
          {"sites", [api = &c->api](const json& v, const std::string& key) {
             if (!v.is_object())
               throw InvalidInput("config " + key + " must be an object by site id");
             for (const auto& [site, rules] : v.items()) {
               planning::CleaningRules r;
               const std::map<std::string, Setter> site_keys = {
                   {"wet_max_people", Number(&r.wet_max_people)},
                   {"hours", CleaningHours(&r)},
                   {"excluded", CleaningExclusions(&r)}};
               ApplyObject(rules, key + "." + site, site_keys);
               api->site_cleaning[site] = r;
             }
           }}};
}

Keys LegsKeys(ServerConfig* c, const fs::path& base) {
  auto& lg = c->pipeline.legs;
  auto& lm = c->pipeline.laser_mount;
  return {{"model", Path(&lg.model_path, base)},
          {"leg_threshold", Number(&lg.leg_threshold)},
          {"single_leg_threshold", Number(&lg.single_leg_threshold)},
          {"max_pair_distance_m", Number(&lg.max_pair_distance_m)},
          {"jump_distance_m", Number(&lg.segmentation.jump_distance_m)},
          {"min_points", Integer(&lg.segmentation.min_points)},
          {"max_width_m", Number(&lg.segmentation.max_width_m)},
          {"mount_x", Number(&lm.translation.x())},
          {"mount_y", Number(&lm.translation.y())},
          {"mount_z", Number(&lm.translation.z())},
          {"mount_roll", Number(&lm.roll)},
          {"mount_pitch", Number(&lm.pitch)},
          {"mount_yaw", Number(&lm.yaw)}};
}

Keys FloorKeys(ServerConfig* c) {
  auto& fl = c->pipeline.floor;
  return {{"fx", Number(&fl.intrinsics.fx)},
          {"fy", Number(&fl.intrinsics.fy)},
          {"cx", Number(&fl.intrinsics.cx)},
          {"cy", Number(&fl.intrinsics.cy)},
          {"mount_x", Number(&fl.extrinsics.translation.x())},
          {"mount_y", Number(&fl.extrinsics.translation.y())},
          {"mount_z", Number(&fl.extrinsics.translation.z())},
          {"mount_roll", Number(&fl.extrinsics.roll)},
          {"mount_pitch", Number(&fl.extrinsics.pitch)},
          {"mount_yaw", Number(&fl.extrinsics.yaw)},
          {"noise_a", Number(&fl.floor.noise.a)},
          {"noise_b", Number(&fl.floor.noise.b)},
          {"noise_z0", Number(&fl.floor.noise.z0)},
          {"inlier_sigmas", Number(&fl.floor.inlier_sigmas)},
          {"max_range_m", Number(&fl.floor.max_range_m)},
          {"ransac_iterations", Integer(&fl.floor.ransac_iterations)},
          {"curved", Boolean(&fl.floor.curved)},
          {"object_min_sigmas", Number(&fl.objects.min_sigmas)},
          {"object_min_height_m", Number(&fl.objects.min_height_m)},
          {"object_min_pixels", Integer(&fl.objects.min_pixels)},
          {"object_margin_px", Integer(&fl.objects.exclusion_margin_px)},
          {"dirt_reference", Boolean(&fl.dirt.reference)},
          {"dirt_novelty_threshold", Number(&fl.dirt.novelty_threshold)},
          {"dirt_floor_components", Integer(&fl.dirt.appearance.mixture.components)},
          {"dirt_memory_frames", Number(&fl.dirt.appearance.memory_frames)},
          {"dirt_glare_level", Integer(&fl.dirt.appearance.glare_level)},
          {"dirt_block_px", Integer(&fl.dirt.block_px)},
          {"dirt_step_px", Integer(&fl.dirt.step_px)},
          {"dirt_min_floor_fraction", Number(&fl.dirt.min_floor_fraction)},
          {"dirt_components", Integer(&fl.dirt.components)},
          {"dirt_training_blocks", Integer(&fl.dirt.training_blocks)},
          {"dirt_em_iterations", Integer(&fl.dirt.em_iterations)},
          {"dirt_threshold", Number(&fl.dirt.threshold)},
          {"cell_dirty_fraction", Number(&fl.cell_dirty_fraction)},
          {"min_cell_pixels", Integer(&fl.min_cell_pixels)},
          {"min_cell_dirt_samples", Integer(&fl.min_cell_dirt_samples)},
          {"projection_stride_px", Integer(&fl.projection_stride_px)}};
}

Keys RgbdKeys(ServerConfig* c, const fs::path& base) {
  auto& r = c->pipeline.rgbd;
  auto& k = c->pipeline.rgbd_intrinsics;
  auto& m = c->pipeline.rgbd_mount;
  return {{"template", Path(&c->pipeline.upper_body_template, base)},
          {"fx", Number(&k.fx)},
          {"fy", Number(&k.fy)},
          {"cx", Number(&k.cx)},
          {"cy", Number(&k.cy)},
          {"mount_x", Number(&m.translation.x())},
          {"mount_y", Number(&m.translation.y())},
          {"mount_z", Number(&m.translation.z())},
          {"mount_roll", Number(&m.roll)},
          {"mount_pitch", Number(&m.pitch)},
          {"mount_yaw", Number(&m.yaw)},
          {"max_depth_m", Number(&r.upper_body.max_depth)},
          {"upper_body_max_score", Number(&r.upper_body.max_score)},
          {"min_head_height_m", Number(&r.upper_body.min_top_height)},
          {"max_head_height_m", Number(&r.upper_body.max_top_height)},
          {"find_legs", Boolean(&r.find_legs)},
          {"leg_voxel_m", Number(&r.legs.voxel_size)},
          {"leg_max_foot_height_m", Number(&r.legs.max_foot_height)},
          {"leg_min_pair_similarity", Number(&r.legs.min_pair_similarity)},
          {"leg_max_pair_distance_m", Number(&r.legs.max_pair_distance)},
          {"upper_body_centre_behind_m", Number(&r.upper_body_centre_behind_m)},
          {"leg_centre_behind_m", Number(&r.legs_centre_behind_m)}};
}

Keys StaticMapKeys(ServerConfig* c) {
  return {{"resolution_m", Number(&c->pipeline.static_map.resolution_m)},
          {"max_range_m", Number(&c->pipeline.static_map.max_range_m)},
          {"z_min_m", Number(&c->pipeline.static_map.z_min_m)},
          {"z_max_m", Number(&c->pipeline.static_map.z_max_m)},
          {"every_nth_frame", Integer(&c->pipeline.static_map_every)},
          {"subtract_structure", Boolean(&c->pipeline.subtract_structure)},
          {"structure_margin_m", Number(&c->pipeline.structure_margin_m)}};
}

// Every section of the file and the keys it may hold. Relative paths in the file are taken
// relative to the file's folder (`base`), so a config works from any working directory.
std::map<std::string, Keys> ConfigKeys(ServerConfig* c, const fs::path& base) {
  return {{"http", HttpKeys(c, base)},
          {"api", ApiKeys(c)},
          {"lidar", LidarKeys(c, base)},
          {"store", StoreKeys(c)},
          {"human_layers", HumanLayerKeys(c)},
          {"tracker", TrackerKeys(c)},
          {"online_learning", LearningKeys(c)},
          {"cleaning", CleaningKeys(c)},
          {"legs", LegsKeys(c, base)},
          {"floor", FloorKeys(c)},
          {"static_map", StaticMapKeys(c)},
          {"rgbd", RgbdKeys(c, base)},
          {"retention", {{"raw_days", Number(&c->api.raw_retention_days)}}}};
}

}  // namespace

ServerConfig DefaultServerConfig() {
  ServerConfig c;
  c.pipeline.lidar.model_path = ShippedPath(c.pipeline.lidar.model_path);
  c.pipeline.lidar.range_path = ShippedPath(c.pipeline.lidar.range_path);
  c.pipeline.legs.model_path = ShippedPath(c.pipeline.legs.model_path);
  c.pipeline.upper_body_template = ShippedPath(c.pipeline.upper_body_template);
  c.http.web_root = ShippedPath("web");
  return c;
}

void ApplyConfigFile(const std::string& path, ServerConfig* c) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("cannot read config file '" + path + "'");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw InvalidInput("config file '" + path + "' is not valid JSON: " + e.what());
  }
  if (!root.is_object()) throw InvalidInput("config file '" + path + "' must hold an object");
  const auto keys = ConfigKeys(c, fs::absolute(path).parent_path());
  for (const auto& [section, values] : root.items()) {
    const auto s = keys.find(section);
    if (s == keys.end()) throw InvalidInput("config: unknown section '" + section + "'");
    ApplyObject(values, section, s->second);
  }
}

namespace {

void ValidateRgbd(const pipeline::PipelineConfig& p) {
  const auto& r = p.rgbd;
  const auto& k = p.rgbd_intrinsics;
  Require(k.fx > 0 && k.fy > 0 && k.cx >= 0 && k.cy >= 0, "rgbd needs fx, fy > 0 and cx, cy >= 0");
  Require(r.upper_body.max_depth > r.upper_body.min_depth && r.upper_body.max_depth <= 20,
          "rgbd.max_depth_m must be within (0.1, 20] m");
  Require(r.upper_body.max_score > 0 && r.upper_body.max_score <= 2,
          "rgbd.upper_body_max_score must be within (0, 2]");
  Require(r.upper_body.min_top_height > 0 &&
              r.upper_body.min_top_height < r.upper_body.max_top_height &&
              r.upper_body.max_top_height <= 3,
          "rgbd needs 0 < min_head_height_m < max_head_height_m <= 3");
  Require(r.legs.voxel_size >= 0.005 && r.legs.voxel_size <= 0.2 && r.legs.max_foot_height >= 0 &&
              r.legs.max_pair_distance > 0 && r.legs.min_pair_similarity >= 0 &&
              r.legs.min_pair_similarity <= 1,
          "rgbd needs leg_voxel_m in [0.005, 0.2], leg_max_foot_height_m >= 0, "
          "leg_max_pair_distance_m > 0 and leg_min_pair_similarity in [0, 1]");
  Require(std::abs(r.upper_body_centre_behind_m) <= 0.5 && std::abs(r.legs_centre_behind_m) <= 0.5,
          "rgbd.upper_body_centre_behind_m and leg_centre_behind_m must be within [-0.5, 0.5] m");
}

void ValidateLidar(const perception::HumanDetectorConfig& l) {
  Require(l.threshold >= 0.0 && l.threshold <= 1.0, "lidar.threshold must be within [0, 1]");
  Require(l.clustering.z_min < l.clustering.z_max, "lidar.z_min must be below lidar.z_max");
  Require(l.clustering.tolerance_step > 0.0f, "lidar.tolerance_step must be > 0");
  Require(l.volume.split_tolerance >= 0.0f && l.volume.split_tolerance <= 1.0f,
          "lidar.split_tolerance must be within [0, 1] m (0: never split)");
  Require(l.volume.min_standoff >= 0.0f && l.volume.min_standoff <= 1.0f,
          "lidar.min_standoff must be within [0, 1] m (0: never split clusters wider than "
          "lidar.max_split_width)");
  Require(l.ground.margin >= 0.0f && l.ground.margin <= 0.5f,
          "lidar.ground_margin must be within [0, 0.5] m");
  Require(l.clustering.min_cluster_points >= 1 &&
              l.clustering.min_cluster_points <= l.clustering.max_cluster_points,
          "lidar.min_cluster_points must be 1..lidar.max_cluster_points");
  Require(l.volume.min_width <= l.volume.max_width && l.volume.min_height <= l.volume.max_height,
          "lidar volume filter minimums must not exceed its maximums");
  Require(l.volume.min_thickness >= 0 && l.volume.min_thickness <= l.volume.max_width,
          "lidar.min_thickness must be within 0..lidar.max_width");
  Require(l.volume.upper_body_height >= 0.0f && l.volume.upper_body_height <= 3.0f,
          "lidar.upper_body_height must be within [0, 3] m (0: never cut around upper bodies)");
  Require(l.volume.upper_body_radius > 0.0f && l.volume.upper_body_radius <= 1.0f,
          "lidar.upper_body_radius must be within (0, 1] m");
  Require(l.volume.upper_body_highest == 0.0f ||
              (l.volume.upper_body_highest >= l.volume.upper_body_height &&
               l.volume.upper_body_highest <= 3.0f),
          "lidar.upper_body_highest must be 0 (never look higher) or within "
          "lidar.upper_body_height..3 m");
  Require(l.volume.min_body_separation >= 0.0f && l.volume.min_body_separation <= 2.0f,
          "lidar.min_body_separation must be within [0, 2] m (0: never cut two bodies apart)");
}

}  // namespace

void ValidateConfig(const ServerConfig& c) {
  Require(!c.http.bind.empty(), "http.bind must name an address");
  Require(c.http.port >= 0 && c.http.port <= 65535, "http.port must be 0..65535");
  Require(c.http.threads >= 1 && c.http.threads <= 256, "http.threads must be 1..256");
  Require(c.http.max_upload_bytes >= 1024 && c.http.max_upload_bytes <= (size_t{1} << 30),
          "http.max_upload_bytes must be 1 KiB..1 GiB");
  Require(c.http.read_timeout_s >= 1 && c.http.read_timeout_s <= 300,
          "http.read_timeout_s must be 1..300");
  Require(c.http.write_timeout_s >= 1 && c.http.write_timeout_s <= 300,
          "http.write_timeout_s must be 1..300");
  Require(c.http.keep_alive_max >= 1, "http.keep_alive_max must be at least 1");
  Require(c.http.keep_alive_timeout_s >= 1 && c.http.keep_alive_timeout_s <= 300,
          "http.keep_alive_timeout_s must be 1..300");
  Require(c.http.max_connections >= 1 && c.http.max_connections <= 100000,
          "http.max_connections must be 1..100000");
  Require(c.http.max_buffered_bytes >= c.http.max_upload_bytes &&
              c.http.max_buffered_bytes <= (size_t{16} << 30),
          "http.max_buffered_bytes must be http.max_upload_bytes..16 GiB");
  Require(c.http.max_header_bytes >= 1024 && c.http.max_header_bytes <= (1 << 20),
          "http.max_header_bytes must be 1 KiB..1 MiB");
  Require(c.http.max_headers >= 8 && c.http.max_headers <= 1000,
          "http.max_headers must be 8..1000");
  Require(c.http.min_transfer_rate >= 1, "http.min_transfer_rate must be at least 1 byte/s");
  Require(c.api.max_body_bytes >= 1024 && c.api.max_body_bytes <= c.http.max_upload_bytes,
          "api.max_body_bytes must be 1 KiB..http.max_upload_bytes");
  Require(c.api.max_frame_bytes >= 1024 && c.api.max_frame_bytes <= c.http.max_upload_bytes,
          "api.max_frame_bytes must be 1 KiB..http.max_upload_bytes");
  ValidateLidar(c.pipeline.lidar);
  Require(c.api.heatmap_cache_entries >= 1, "api.heatmap_cache_entries must be at least 1");
  Require(c.api.max_layer_cells >= 1, "api.max_layer_cells must be at least 1");
  Require(c.store.busy_timeout_ms >= 0, "store.busy_timeout_ms must be >= 0");
  Require(c.store.human.footprint_radius_m > 0 && c.store.human.footprint_radius_m <= 200,
          "human_layers.footprint_radius_m must be in (0, 200]");
  Require(c.store.human.max_track_gap_s > 0, "human_layers.max_track_gap_s must be > 0");
  Require(c.store.human.max_pose_gap_s > 0, "human_layers.max_pose_gap_s must be > 0");
  try {
    pipeline::ValidateMissionTrackingConfig(c.pipeline.tracking);
    pipeline::ValidateOnlineLearningConfig(c.pipeline.learning);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("config tracker/online_learning: ") + e.what());
  }
  Require(c.pipeline.static_map.resolution_m > 0.01 && c.pipeline.static_map.max_range_m > 0 &&
              c.pipeline.static_map.z_min_m < c.pipeline.static_map.z_max_m &&
              c.pipeline.static_map_every >= 0 && c.pipeline.structure_margin_m >= 0 &&
              c.pipeline.structure_margin_m <= 0.5,
          "static_map needs resolution_m > 0.01, max_range_m > 0, z_min_m < z_max_m, "
          "every_nth_frame >= 0 and structure_margin_m in [0, 0.5]");
  Require(c.api.cleaning.wet_max_people >= 0, "cleaning.wet_max_people must be >= 0");
  for (const auto& [site, rules] : c.api.site_cleaning) {
    Require(rules.wet_max_people >= 0, "cleaning.sites." + site + ".wet_max_people must be >= 0");
  }
  const auto& lg = c.pipeline.legs;
  Require(lg.leg_threshold >= 0 && lg.leg_threshold <= 1 && lg.single_leg_threshold >= 0 &&
              lg.single_leg_threshold <= 1,
          "legs thresholds must be within [0, 1]");
  Require(lg.max_pair_distance_m > 0 && lg.segmentation.jump_distance_m > 0 &&
              lg.segmentation.min_points >= 3 && lg.segmentation.max_width_m > 0,
          "legs needs max_pair_distance_m > 0, jump_distance_m > 0, min_points >= 3 and "
          "max_width_m > 0");
  ValidateRgbd(c.pipeline);
  Require(c.api.raw_retention_days >= 0 && c.api.raw_retention_days <= 36500,
          "retention.raw_days must be 0 (keep) or up to 36500 days");
  try {
    perception::ValidateFloorPipelineConfig(c.pipeline.floor);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("config floor: ") + e.what());
  }
}

}  // namespace cleanmap::server
