// What the route handlers share: the store, the token check, metrics and the two caches that
// make repeated reads cheap (rendered heatmaps and per-site planning models), both keyed on the
// site's data version so they can never serve stale answers.
#pragma once

#include <chrono>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "api/auth.h"
#include "api/metrics.h"
#include "mapstore/map_store.h"
#include "pipeline/frame_ingest.h"
#include "pipeline/mission_writer.h"
#include "planning/cell_presence_layers.h"
#include "planning/planner.h"

namespace cleanmap::api {

struct ApiConfig {
  size_t max_body_bytes = 4 << 20;      // JSON bodies
  size_t max_frame_bytes = 32 << 20;    // sensor frames (clouds) on the perception routes
  size_t heatmap_cache_entries = 512;   // rendered PNGs kept in memory
  int64_t max_layer_cells = 1'000'000;  // largest grid a layer request may return
  int64_t max_heatmap_pixels = 4096 * 4096;
  planning::CleaningRules cleaning;  // wet or dry, for sites without their own rules
  std::map<std::string, planning::CleaningRules> site_cleaning;  // by site id
  // Missions' trajectories and detections are deleted this many days after they ended (0: kept);
  // the server does it (server/raw_data_retention.h), GET /privacy says so.
  double raw_retention_days = 30;

  const planning::CleaningRules& RulesFor(const std::string& site) const {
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
  maps::Site site;
  int64_t data_version = 0;
};

// Each site and its data version without a database round trip per request: re-read only after
// this process committed something, or after max_age (for writes by other processes, e.g. a
// `cleanmap import` next to the server). Hot read paths take no store lock. A store that other
// servers share (PostgreSQL) has max_age 0: its data version is read on every request, so a
// write through one server is seen by the next request to any other.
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

// Planning models by site. A model is built once per data version, by the first request that
// needs it; requests for the same site wait for that build, requests for other sites do not (a
// site with large zones must not stall everyone's planning).
class SiteModelCache {
 public:
  using Builder = std::function<planning::SiteModel(const std::string& site_id)>;
  explicit SiteModelCache(mapstore::MapStore& store)
      : build_(
            [&store](const std::string& site) { return planning::BuildSiteModel(store, site); }) {}
  explicit SiteModelCache(Builder build) : build_(std::move(build)) {}
  // The model for the given data version of the site, building it if the cached one is older.
  std::shared_ptr<const planning::SiteModel> Get(const std::string& site_id, int64_t version);

 private:
  struct Slot {
    std::mutex building;
    std::shared_ptr<const planning::SiteModel> model;  // guarded by SiteModelCache::mutex_
  };
  std::shared_ptr<const planning::SiteModel> Current(const Slot& slot, int64_t version) const;

  Builder build_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Slot>> slots_;
};

class ApiContext {
 public:
  // Throws InvalidInput for an invalid pipeline config.
  ApiContext(mapstore::MapStore& map_store, const ApiConfig& api_config,
             const pipeline::PipelineConfig& pipeline_config = {})
      : store(map_store),
        config(api_config),
        auth(map_store),
        heatmaps(api_config.heatmap_cache_entries),
        sites(map_store, mapstore::IsPostgresUrl(map_store.config().path)
                             ? std::chrono::milliseconds(0)
                             : std::chrono::milliseconds(1000)),
        models(map_store),
        writer(map_store),
        ingest(map_store, writer, pipeline_config),
        presence(map_store),
        clock(map_store.config().clock) {}

  mapstore::MapStore& store;
  ApiConfig config;
  TokenAuthenticator auth;
  Metrics metrics;
  HeatmapCache heatmaps;
  SiteCache sites;
  SiteModelCache models;
  pipeline::StoreMissionWriter writer;    // every frame committed before it is acknowledged
  pipeline::FrameIngest ingest;           // the one pipeline, shared with replay
  planning::CellPresenceLayers presence;  // layer queries, with presence predicted for instants
  std::shared_ptr<const Clock> clock;     // the store's: one "now" for the whole process
};

}  // namespace cleanmap::api
