#include "perception/tracking/reorder_buffer.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace cleanmap::perception {

ReorderBuffer::ReorderBuffer(const ReorderConfig& config) : config_(config) {
  if (!(config.window_s >= 0) || !std::isfinite(config.window_s)) {
    throw InvalidInput("reorder window must be a finite number of seconds >= 0");
  }
  if (config.max_frames == 0) throw InvalidInput("reorder max_frames must be >= 1");
}

std::vector<DetectionFrame> ReorderBuffer::Release(double up_to) {
  std::vector<DetectionFrame> out;
  while (!frames_.empty() &&
         (frames_.begin()->first.first <= up_to || frames_.size() > config_.max_frames)) {
    auto node = frames_.extract(frames_.begin());
    released_ = std::max(released_, node.key().first);
    out.push_back(std::move(node.mapped()));
  }
  return out;
}

std::vector<DetectionFrame> ReorderBuffer::Push(DetectionFrame frame) {
  if (!std::isfinite(frame.t)) throw InvalidInput("frame time must be finite");
  if (!frame.tags.empty() && frame.tags.size() != frame.z.size()) {
    throw InvalidInput("one tag per detection, or none");
  }
  if (frame.t < released_) {
    // Too late to be put in order: newer frames are already with the tracker.
    ++late_;
    std::vector<DetectionFrame> out;
    out.push_back(std::move(frame));
    return out;
  }
  newest_ = std::max(newest_, frame.t);
  const auto key = std::make_pair(frame.t, frame.detector);
  auto it = frames_.find(key);
  if (it == frames_.end()) {
    frames_.emplace(key, std::move(frame));
  } else {
    DetectionFrame& waiting = it->second;
    // Tags must stay parallel to detections: a frame without tags gets -1 for the merged ones.
    if (!waiting.tags.empty() || !frame.tags.empty()) {
      waiting.tags.resize(waiting.z.size(), -1);
      frame.tags.resize(frame.z.size(), -1);
      waiting.tags.insert(waiting.tags.end(), frame.tags.begin(), frame.tags.end());
    }
    waiting.z.insert(waiting.z.end(), frame.z.begin(), frame.z.end());
  }
  return Release(newest_ - config_.window_s);
}

std::vector<DetectionFrame> ReorderBuffer::Flush() { return Release(1e300); }

}  // namespace cleanmap::perception
