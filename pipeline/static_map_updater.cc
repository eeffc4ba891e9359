#include "pipeline/static_map_updater.h"

namespace cleanmap::pipeline {

StaticMapUpdater::~StaticMapUpdater() {
  for (auto& [id, site] : sites_) {
    if (site.in_flight.valid()) site.in_flight.wait();
  }
}

StaticMapUpdater::Site& StaticMapUpdater::SiteLocked(const std::string& site_id) {
  Site& site = sites_[site_id];
  if (!site.builder) {
    site.builder = std::make_unique<maps::OccupancyBuilder>(config_);
    if (const auto stored = store_.GetStaticMap(site_id)) {
      site.builder->Load(stored->octree, stored->column_counts);
    }
  }
  return site;
}

bool StaticMapUpdater::WantsFrame(const std::string& site_id) {
  if (every_ <= 0) return false;
  std::lock_guard lock(mutex_);
  return sites_[site_id].frames++ % every_ == 0;
}

void StaticMapUpdater::AddScan(const std::string& site_id, std::vector<Eigen::Vector3f> points,
                               const Eigen::Vector3d& origin) {
  std::lock_guard lock(mutex_);
  Site& site = SiteLocked(site_id);
  if (site.in_flight.valid()) site.in_flight.get();
  maps::OccupancyBuilder* builder = site.builder.get();
  site.in_flight = std::async(std::launch::async, [builder, scan = std::move(points), origin] {
    builder->AddScan(scan, origin);
  });
}

std::optional<StaticMapUpdater::Pending> StaticMapUpdater::Changed(const std::string& site_id,
                                                                   double cell_size) {
  std::lock_guard lock(mutex_);
  const auto it = sites_.find(site_id);
  if (it == sites_.end() || !it->second.builder) return std::nullopt;
  Site& site = it->second;
  if (site.in_flight.valid()) site.in_flight.get();
  if (site.builder->scans() == site.stored_scans) return std::nullopt;
  return Pending{site.builder->Project(cell_size), site.builder->scans()};
}

maps::StructureGrid StaticMapUpdater::Structure(const std::string& site_id, double min_extent_m,
                                                double max_free_share, bool uncounted) {
  std::lock_guard lock(mutex_);
  Site& site = SiteLocked(site_id);
  if (site.in_flight.valid()) site.in_flight.get();
  return site.builder->Structure(min_extent_m, max_free_share, uncounted);
}

void StaticMapUpdater::Stored(const std::string& site_id, size_t scans) {
  std::lock_guard lock(mutex_);
  Site& site = sites_[site_id];
  site.stored_scans = std::max(site.stored_scans, scans);
}

}  // namespace cleanmap::pipeline
