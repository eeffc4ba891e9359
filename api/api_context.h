// What the route handlers share: the store, the token check, metrics and the two caches that
// make repeated reads cheap (rendered heatmaps and per-site planning models), both keyed on the
// site's data version so they can never serve stale answers.
#pragma once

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

namespace cleanmap::api {

struct ApiConfig {
  size_t max_body_bytes = 4 << 20;      // JSON bodies
  size_t heatmap_cache_entries = 512;   // rendered PNGs kept in memory
  int64_t max_layer_cells = 1'000'000;  // largest grid a layer request may return
  int64_t max_heatmap_pixels = 4096 * 4096;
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

class SiteModelCache {
 public:
  explicit SiteModelCache(mapstore::MapStore& store) : store_(store) {}
  // The model for the site's current data version, building it if needed.
  std::shared_ptr<const mapstore::SiteModel> Get(const std::string& site_id);

 private:
  mapstore::MapStore& store_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const mapstore::SiteModel>> models_;
};

class ApiContext {
 public:
  ApiContext(mapstore::MapStore& map_store, const ApiConfig& api_config)
      : store(map_store),
        config(api_config),
        auth(map_store),
        heatmaps(api_config.heatmap_cache_entries),
        models(map_store) {}

  mapstore::MapStore& store;
  ApiConfig config;
  TokenAuthenticator auth;
  Metrics metrics;
  HeatmapCache heatmaps;
  SiteModelCache models;
};

}  // namespace cleanmap::api
