#include "common/progress.h"

#include <algorithm>

namespace cleanmap {

Progress::Progress(std::ostream& out, bool bar, std::string name, size_t total, std::string unit)
    : out_(out),
      bar_(bar),
      name_(std::move(name)),
      unit_(std::move(unit)),
      total_(std::max<size_t>(1, total)) {}

void Progress::Update(size_t done_count) {
  const double done = static_cast<double>(done_count), total = static_cast<double>(total_);
  const auto now = SteadyClock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total - done) / rate : 0.0;
  if (bar_) {
    if (done_count != total_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const int filled = static_cast<int>(30.0 * std::min(1.0, done / total));
    out_ << "\r" << name_ << " [" << std::string(filled, '#') << std::string(30 - filled, '.')
         << "] " << done_count << "/" << total_ << " " << unit_ << " " << static_cast<int>(rate)
         << "/s ETA " << static_cast<int>(eta) << " s   " << (done_count == total_ ? "\n" : "")
         << std::flush;
    return;
  }
  const int decile = static_cast<int>(10.0 * done / total);
  if (decile == last_decile_ && done_count != total_) return;
  last_decile_ = decile;
  out_ << name_ << ": " << done_count << "/" << total_ << " " << unit_ << ", "
       << static_cast<int>(rate) << " " << unit_ << "/s, ETA " << static_cast<int>(eta) << " s\n";
}

}  // namespace cleanmap
