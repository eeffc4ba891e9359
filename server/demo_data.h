// Seeds a database with a demonstration site so a fresh install shows something: one week of
// missions at a shopping street, whose people are the real UCY `zara01` pedestrian trajectories
// (data/demo/, see its NOTICE) replayed at different hours with a busyness that follows shop
// opening times, plus a robot sweeping the street and the dirt its floor camera reports.
#pragma once

#include <string>

#include "mapstore/map_store.h"

namespace cleanmap::server {

struct DemoConfig {
  std::string site_id = "demo";
  std::string obsmat_path;                // UCY zara01 obsmat.txt
  std::string week_start = "2026-11-30";  // a Monday (local date)
  unsigned seed = 1;
};

struct DemoSummary {
  int missions = 0;
  int64_t track_points = 0;
  int64_t dirt_observations = 0;
};

// Creates the site and its three zones if missing and imports the week (idempotent: re-running
// replaces the same missions). Throws on a bad obsmat file.
DemoSummary SeedDemo(mapstore::MapStore& store, const DemoConfig& config);

}  // namespace cleanmap::server
