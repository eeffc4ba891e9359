#include "api/api_context.h"

namespace cleanmap::api {

std::shared_ptr<const RenderedHeatmap> HeatmapCache::Find(const std::string& key) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  order_.splice(order_.begin(), order_, it->second.second);
  return it->second.first;
}

void HeatmapCache::Put(const std::string& key, std::shared_ptr<const RenderedHeatmap> value) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(key);
  if (it != entries_.end()) {
    it->second.first = std::move(value);
    order_.splice(order_.begin(), order_, it->second.second);
    return;
  }
  order_.push_front(key);
  entries_.emplace(key, std::make_pair(std::move(value), order_.begin()));
  while (entries_.size() > capacity_) {
    entries_.erase(order_.back());
    order_.pop_back();
  }
}

std::shared_ptr<const mapstore::SiteModel> SiteModelCache::Get(const std::string& site_id) {
  const int64_t version = store_.DataVersion(site_id);  // NotFound for an unknown site
  std::lock_guard lock(mutex_);
  const auto it = models_.find(site_id);
  if (it != models_.end() && it->second->data_version == version) return it->second;
  auto model = std::make_shared<const mapstore::SiteModel>(BuildSiteModel(store_, site_id));
  models_[site_id] = model;
  return model;
}

}  // namespace cleanmap::api
