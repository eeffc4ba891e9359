#include "server/raw_data_retention.h"

#include <exception>

namespace cleanmap::server {

RawDataRetention::RawDataRetention(mapstore::MapStore& store, double raw_days,
                                   std::chrono::seconds every, std::ostream& log)
    : store_(store), raw_days_(raw_days), every_(every), log_(log) {
  thread_ = std::thread([this] { Loop(); });
}

RawDataRetention::~RawDataRetention() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

RawDataRetention::Pass RawDataRetention::RunOnce() {
  Pass pass;
  if (raw_days_ > 0) {
    const double cutoff = store_.config().clock->Now() - raw_days_ * 86400.0;
    pass.missions = store_.DeleteRawData(cutoff);
  }
  if (pass.missions > 0) {
    log_ << "cleanmap retention: deleted the trajectories and detections of " << pass.missions
         << " mission(s) that ended over " << raw_days_ << " days ago" << std::endl;
  }
  pass.floor_images = store_.DeleteExpiredFloorImages();
  if (pass.floor_images > 0) {
    log_ << "cleanmap retention: deleted " << pass.floor_images
         << " floor image(s) kept longer than their site keeps them" << std::endl;
  }
  return pass;
}

void RawDataRetention::Loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    try {
      RunOnce();
    } catch (const std::exception& e) {  // a busy or lost database: try again next time
      log_ << "cleanmap retention: " << e.what() << std::endl;
    }
    lock.lock();
    wake_.wait_for(lock, every_, [this] { return stopping_; });
  }
}

}  // namespace cleanmap::server
