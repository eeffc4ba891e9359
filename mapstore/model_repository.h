// The models table: trained classifiers, versioned per kind from 1, at most one version of a
// kind active. mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/clock.h"
#include "mapstore/types.h"

namespace cleanmap::mapstore {

class Database;

// Throws InvalidInput unless the kind has 1..64 characters and the model 1 byte to 64 MiB (the
// range file at most 64 MiB).
void ValidateModel(const ModelRecord& record);

class ModelRepository {
 public:
  ModelRepository(Database& db, const Clock& clock) : db_(db), clock_(clock) {}

  int64_t Add(const ModelRecord& record);                   // the new version, inactive
  void Activate(const std::string& kind, int64_t version);  // NotFound; deactivates the others
  void Deactivate(const std::string& kind);
  std::optional<ModelRecord> Find(const std::string& kind, int64_t version);
  std::optional<ModelRecord> Active(const std::string& kind);
  std::vector<ModelRecord> List(const std::string& kind);  // metadata only, newest first
  // Deletes all but the newest `keep` versions and the active one; returns how many went.
  int Prune(const std::string& kind, int keep);

 private:
  Database& db_;
  const Clock& clock_;  // stamps created_at unless the record has one
};

}  // namespace cleanmap::mapstore
