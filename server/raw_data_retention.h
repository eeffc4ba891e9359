// Retention of what tells of people (docs/privacy.md): while the server runs, every mission's
// trajectories and detections are deleted raw_days after it ended (mapstore::MapStore::
// DeleteRawData), and the floor images a site keeps once they are older than it keeps them
// (maps::Site::floor_image_days), at start and then every `every`; the aggregated layers stay.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <thread>

#include "mapstore/map_store.h"

namespace cleanmap::server {

class RawDataRetention {
 public:
  // raw_days 0: trajectories and detections are kept (floor images still go when their site's
  // time is up). Messages (what was deleted, or why it could not be) go to `log`.
  RawDataRetention(mapstore::MapStore& store, double raw_days, std::chrono::seconds every,
                   std::ostream& log);
  ~RawDataRetention();
  RawDataRetention(const RawDataRetention&) = delete;
  RawDataRetention& operator=(const RawDataRetention&) = delete;

  struct Pass {
    int missions = 0;          // that lost their trajectories and detections
    int64_t floor_images = 0;  // deleted
  };
  // One pass now.
  Pass RunOnce();

 private:
  void Loop();

  mapstore::MapStore& store_;
  const double raw_days_;
  const std::chrono::seconds every_;
  std::ostream& log_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace cleanmap::server
