// Generated floor RGB-D frames for tests: the simulator's floor renderer.
#pragma once

#include "sim/floor_render.h"

namespace cleanmap::testing {
using namespace cleanmap::sim;  // FloorSceneConfig, RenderFloorScene, StandardFloorScene, ...
}  // namespace cleanmap::testing
