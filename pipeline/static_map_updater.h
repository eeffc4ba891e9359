// Lidar frames into each site's static map: every n-th frame of a site is ray-cast into an
// in-memory OctoMap (continued from the stored one) on a worker thread, one scan at a time, so
// the frame that hands it over does not wait for the ray casting. The map is projected and
// stored with the end of a mission.
#pragma once

#include <Eigen/Core>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "maps/static_map.h"
#include "mapstore/map_store.h"

namespace cleanmap::pipeline {

class StaticMapUpdater {
 public:
  StaticMapUpdater(mapstore::MapStore& store, const maps::StaticMapConfig& config, int every)
      : store_(store), config_(config), every_(every) {}
  ~StaticMapUpdater();

  bool WantsFrame(const std::string& site_id);  // counts the site's frames
  // Points and sensor origin in the map frame. Waits for the site's previous scan.
  void AddScan(const std::string& site_id, std::vector<Eigen::Vector3f> points,
               const Eigen::Vector3d& origin);

  // The site's map if scans were added since it was last stored, with the scan count to hand to
  // Stored() once it is committed.
  struct Pending {
    maps::StaticMap map;
    size_t scans = 0;
  };
  std::optional<Pending> Changed(const std::string& site_id, double cell_size);
  void Stored(const std::string& site_id, size_t scans);
  // The site's fixed structure as mapped so far (the stored map's, if no scan came since the
  // server started; maps::OccupancyBuilder::Structure). Waits for the previous scan.
  maps::StructureGrid Structure(const std::string& site_id, double min_extent_m,
                                double max_free_share, bool uncounted = true);

 private:
  struct Site {
    std::unique_ptr<maps::OccupancyBuilder> builder;
    std::future<void> in_flight;  // the scan being ray-cast
    int64_t frames = 0;
    size_t stored_scans = 0;
  };
  Site& SiteLocked(const std::string& site_id);

  mapstore::MapStore& store_;
  maps::StaticMapConfig config_;
  int every_;
  std::mutex mutex_;
  std::map<std::string, Site> sites_;
};

}  // namespace cleanmap::pipeline
