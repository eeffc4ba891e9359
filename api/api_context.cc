#include "api/api_context.h"

#include "api/api_types.h"
#include "common/errors.h"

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

SiteSnapshot SiteCache::Get(const std::string& site_id) {
  const uint64_t generation = store_.write_generation();  // before reading: errs towards re-reading
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    const auto it = entries_.find(site_id);
    if (it != entries_.end() && it->second.generation == generation &&
        now - it->second.checked < max_age_) {
      return it->second.snapshot;
    }
  }
  // Version first: if the site changes in between, the snapshot is older, never newer, than it
  // claims, and the next generation change re-reads it.
  SiteSnapshot snapshot;
  snapshot.data_version = store_.DataVersion(site_id);
  {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(site_id);
    if (it != entries_.end() && it->second.snapshot.data_version == snapshot.data_version) {
      it->second.generation = generation;  // unchanged: one query, not two
      it->second.checked = now;
      return it->second.snapshot;
    }
  }
  snapshot.site = store_.GetSite(site_id);
  std::lock_guard lock(mutex_);
  entries_[site_id] = {snapshot, generation, now};
  return snapshot;
}

std::shared_ptr<const planning::SiteModel> SiteModelCache::Current(const Slot& slot,
                                                                   int64_t version) const {
  return slot.model && slot.model->data_version >= version ? slot.model : nullptr;
}

std::shared_ptr<const planning::SiteModel> SiteModelCache::Get(const std::string& site_id,
                                                               int64_t version) {
  std::shared_ptr<Slot> slot;
  {
    std::lock_guard lock(mutex_);
    auto& entry = slots_[site_id];
    if (!entry) entry = std::make_shared<Slot>();
    slot = entry;
    if (auto model = Current(*slot, version)) return model;
  }
  std::lock_guard building(slot->building);
  {
    std::lock_guard lock(mutex_);
    if (auto model = Current(*slot, version)) return model;  // built while this one waited
  }
  auto model = std::make_shared<const planning::SiteModel>(build_(site_id));
  std::lock_guard lock(mutex_);
  slot->model = model;
  return model;
}

}  // namespace cleanmap::api
