// A forward-camera frame's people as JSON, the same for `cleanmap detect-rgbd` and the HTTP
// routes: positions in the camera's optical frame (x right, y down, z forward, metres), boxes in
// depth-image pixels. Nothing of the colour image is in it.
#pragma once

#include <nlohmann/json.hpp>

#include "perception/rgbd/rgbd_people.h"

namespace cleanmap::perception {

nlohmann::json RgbdPeopleToJson(const RgbdPeople& people);

}  // namespace cleanmap::perception
