#include "server/raw_data_retention.h"

#include <exception>

namespace cleanmap::server {

RawDataRetention::RawDataRetention(mapstore::MapStore& store, double raw_days,
                                   std::chrono::seconds every, std::ostream& log)
    : store_(store), raw_days_(raw_days), every_(every), log_(log) {
  if (raw_days_ > 0) thread_ = std::thread([this] { Loop(); });
}

RawDataRetention::~RawDataRetention() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

int RawDataRetention::RunOnce() {
  if (raw_days_ <= 0) return 0;
  const double cutoff = store_.config().clock->Now() - raw_days_ * 86400.0;
  const int missions = store_.DeleteRawData(cutoff);
  if (missions > 0) {
    log_ << "cleanmap retention: deleted the trajectories and detections of " << missions
         << " mission(s) that ended over " << raw_days_ << " days ago" << std::endl;
  }
  return missions;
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
