// Human detections as JSON, shared by the `detect-humans` command and the HTTP perception route:
// centroid and 3D box in the sensor frame (metres), probability, point count and, on request,
// the feature vector.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "perception/lidar/human_detector.h"

namespace cleanmap::perception {

nlohmann::json CandidateToJson(const HumanCandidate& candidate, bool with_features);
nlohmann::json DetectionsToJson(const std::vector<HumanCandidate>& candidates,
                                bool include_non_people, bool with_features);

}  // namespace cleanmap::perception
