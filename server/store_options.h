// How a command opens the map store its --db names. Commands that only read never create a file:
// a mistyped path is "no such database", not a new empty store.
#pragma once

#include "mapstore/map_store.h"
#include "server/command_line.h"

namespace cleanmap::server {

enum class StoreAccess {
  kRead,    // the file must exist; opened read-only (safe beside a running server)
  kUpdate,  // the file must exist; opened for writing
  kCreate,  // created with the current schema when missing
};

// --db and, where the command offers it, --footprint-radius. NotFound for a missing file unless
// `access` is kCreate.
mapstore::MapStoreConfig StoreConfig(const CommandLine& cl, StoreAccess access);

}  // namespace cleanmap::server
