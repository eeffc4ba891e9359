// A map store for one test: a file in the test's temporary folder, without the fsync per commit
// that a real server needs (a test's store does not outlive a crash).
#pragma once

#include <memory>

#include "common/clock.h"
#include "mapstore/map_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::testing {

inline std::unique_ptr<mapstore::MapStore> ScratchStore(
    const TempDir& dir, std::shared_ptr<const Clock> clock = DefaultClock()) {
  mapstore::MapStoreConfig config;
  config.path = dir.File("map.db");
  config.synchronous_full = false;
  config.clock = std::move(clock);
  return std::make_unique<mapstore::MapStore>(config);
}

}  // namespace cleanmap::testing
