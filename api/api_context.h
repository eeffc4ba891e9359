// What the route handlers share: the store, the token check, metrics and the two caches that
// make repeated reads cheap (rendered heatmaps and per-site planning models), both keyed on the
// site's data version so they can never serve stale answers.
#pragma once

#include <chrono>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "api/auth.h"
#include "api/metrics.h"
#include "mapstore/map_store.h"
#include "mapstore/planner.h"
#include "perception/common/frames.h"
#include "perception/floor/floor_pipeline.h"
#include "perception/laser/leg_detector.h"
#include "perception/lidar/human_detector.h"
#include "pipeline/lidar_models.h"
#include "pipeline/mission_tracking.h"
#include "pipeline/online_learning.h"

namespace cleanmap::api {

struct ApiConfig {
  size_t max_body_bytes = 4 << 20;          // JSON bodies
  size_t max_frame_bytes = 32 << 20;        // sensor frames (clouds) on the perception routes
  perception::HumanDetectorConfig lidar;    // model, threshold and clustering of the lidar route
  perception::Extrinsics lidar_extrinsics;  // lidar pose in the robot frame (frames.h)
  size_t heatmap_cache_entries = 512;       // rendered PNGs kept in memory
  int64_t max_layer_cells = 1'000'000;      // largest grid a layer request may return
  int64_t max_heatmap_pixels = 4096 * 4096;
  pipeline::MissionTrackingConfig tracking;  // detectors and tracker of the trajectory pipeline
  pipeline::OnlineLearningConfig learning;   // off unless configured
  perception::FloorPipelineConfig floor;     // the floor camera and its pipeline
  perception::LegDetectorConfig legs;        // the 2D laser's leg detector
  perception::Extrinsics laser_extrinsics;   // 2D laser pose in the robot frame
  mapstore::StaticMapConfig static_map;      // the sites' OctoMaps from live lidar frames
  int static_map_every = 10;                 // every n-th lidar frame of a site (0: none)
  mapstore::CleaningRules cleaning;          // wet or dry, for sites without their own rules
  std::map<std::string, mapstore::CleaningRules> site_cleaning;  // by site id

  const mapstore::CleaningRules& RulesFor(const std::string& site) const {
    const auto it = site_cleaning.find(site);
    return it == site_cleaning.end() ? cleaning : it->second;
  }
};

struct RenderedHeatmap {
  std::string etag;
  std::string png;
  std::string metadata_json;
  std::vector<std::pair<std::string, std::string>> headers;
};

class HeatmapCache {
 public:
  explicit HeatmapCache(size_t capacity) : capacity_(capacity) {}
  std::shared_ptr<const RenderedHeatmap> Find(const std::string& key);
  void Put(const std::string& key, std::shared_ptr<const RenderedHeatmap> value);

 private:
  size_t capacity_;
  std::mutex mutex_;
  std::list<std::string> order_;  // most recent first
  std::unordered_map<std::string, std::pair<std::shared_ptr<const RenderedHeatmap>,
                                            std::list<std::string>::iterator>>
      entries_;
};

struct SiteSnapshot {
  mapstore::Site site;
  int64_t data_version = 0;
};

// Each site and its data version without a database round trip per request: re-read only after
// this process committed something, or after max_age (for writes by other processes, e.g. a
// `cleanmap import` next to the server). Hot read paths take no store lock.
class SiteCache {
 public:
  explicit SiteCache(mapstore::MapStore& store,
                     std::chrono::milliseconds max_age = std::chrono::milliseconds(1000))
      : store_(store), max_age_(max_age) {}
  SiteSnapshot Get(const std::string& site_id);  // NotFound for an unknown site

 private:
  struct Entry {
    SiteSnapshot snapshot;
    uint64_t generation = 0;
    std::chrono::steady_clock::time_point checked;
  };
  mapstore::MapStore& store_;
  std::chrono::milliseconds max_age_;
  std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
};

class SiteModelCache {
 public:
  explicit SiteModelCache(mapstore::MapStore& store) : store_(store) {}
  // The model for the given data version of the site, building it if the cached one is older.
  std::shared_ptr<const mapstore::SiteModel> Get(const std::string& site_id, int64_t version);

 private:
  mapstore::MapStore& store_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const mapstore::SiteModel>> models_;
};

// Live lidar frames into each site's static map: every n-th frame of a site is ray-cast into an
// in-memory OctoMap (continued from the stored one), which is stored when a mission ends.
class StaticMapUpdater {
 public:
  StaticMapUpdater(mapstore::MapStore& store, const mapstore::StaticMapConfig& config, int every)
      : store_(store), config_(config), every_(every) {}
  void AddScan(const std::string& site_id, const std::vector<Eigen::Vector3f>& points,
               const Eigen::Vector3d& origin);
  bool WantsFrame(const std::string& site_id);  // counts the site's frames
  void Store(const std::string& site_id);       // the site's map into the store, if it changed

 private:
  struct Site {
    std::unique_ptr<mapstore::OccupancyBuilder> builder;
    int64_t frames = 0;
    size_t stored_scans = 0;
  };
  Site& SiteLocked(const std::string& site_id);
  mapstore::MapStore& store_;
  mapstore::StaticMapConfig config_;
  int every_;
  std::mutex mutex_;
  std::map<std::string, Site> sites_;
};

class ApiContext {
 public:
  ApiContext(mapstore::MapStore& map_store, const ApiConfig& api_config)
      : store(map_store),
        config(api_config),
        auth(map_store),
        heatmaps(api_config.heatmap_cache_entries),
        sites(map_store),
        models(map_store),
        lidar(map_store, api_config.lidar, api_config.learning.keep_models),
        tracking(map_store, api_config.tracking),
        learner(api_config.learning, perception::FeatureCount(api_config.lidar.layout), lidar),
        static_maps(map_store, api_config.static_map, api_config.static_map_every) {}

  // The active lidar detector; 503 problem when its model cannot be loaded.
  std::shared_ptr<const perception::HumanDetector> LidarDetector();
  // The 2D laser's leg detector, loaded on first use; ApiError 503 if its model cannot be read.
  std::shared_ptr<const perception::LegDetector> LegDetector();

  mapstore::MapStore& store;
  ApiConfig config;
  TokenAuthenticator auth;
  Metrics metrics;
  HeatmapCache heatmaps;
  SiteCache sites;
  SiteModelCache models;
  pipeline::LidarModels lidar;
  pipeline::MissionTracking tracking;
  pipeline::OnlineLearner learner;  // trains models into `lidar`
  StaticMapUpdater static_maps;

 private:
  std::mutex leg_detector_mutex_;
  std::shared_ptr<const perception::LegDetector> leg_detector_;
};

}  // namespace cleanmap::api
