// MapStore: the transaction boundary. Each public method validates what needs no database, takes
// the mutex, opens a Transaction if it writes, composes the repositories (repositories.h) and
// commits. Sites, layers, zones, tokens, static maps and models are here; missions and their
// raw data in map_store_missions.cc.
#include "mapstore/map_store.h"

#include <algorithm>
#include <tuple>

#include "common/errors.h"
#include "maps/time_slots.h"
#include "maps/zone_cells.h"
#include "mapstore/layer_queries.h"
#include "mapstore/postgres_db.h"
#include "mapstore/repositories.h"
#include "mapstore/schema.h"
#include "mapstore/sqlite_db.h"

namespace cleanmap::mapstore {

void ValidateId(const std::string& id, const char* what) {
  const bool ok = !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
  if (!ok || id.find_first_not_of('.') == std::string::npos) {  // "." and ".." are not ids
    throw InvalidInput(
        std::string(what) + " id '" + id.substr(0, 64) +
        "' must be 1..64 characters of letters, digits, '.', '_' or '-', not only dots");
  }
}

namespace {

// A store opened to write migrates its schema; one opened to read needs the current one.
template <typename Db>
std::unique_ptr<Database> Prepared(std::unique_ptr<Db> db, bool read_only, int (*version)(Db&)) {
  if (!read_only) {
    MigrateSchema(*db);
  } else if (const int found = version(*db); found != kSchemaVersion) {
    throw StorageError("database '" + db->name() + "' has schema version " + std::to_string(found) +
                       "; expected " + std::to_string(kSchemaVersion));
  }
  return db;
}

std::unique_ptr<Database> OpenSqlite(const MapStoreConfig& config) {
  SqliteOptions options;
  options.read_only = config.read_only;
  options.synchronous_full = config.synchronous_full;
  options.busy_timeout_ms = config.busy_timeout_ms;
  return Prepared(
      std::make_unique<SqliteDb>(config.path, options), config.read_only,
      +[](SqliteDb& db) { return db.UserVersion(); });
}

std::unique_ptr<Database> OpenPostgres(const MapStoreConfig& config) {
  PostgresOptions options;
  options.read_only = config.read_only;
  options.lock_timeout_ms = config.busy_timeout_ms;  // commits are always synchronous
  return Prepared(
      std::make_unique<PostgresDb>(config.path, options), config.read_only,
      +[](PostgresDb& db) { return SchemaVersion(db); });
}

}  // namespace

MapStore::MapStore(const MapStoreConfig& config) : config_(config) {
  db_ = IsPostgresUrl(config.path) ? OpenPostgres(config) : OpenSqlite(config);
  repos_ = std::make_unique<Repositories>(*db_, *config_.clock);
  repos_->human = config_.human;
  // A write transaction at open only for a file that needs one (stored before schema 12).
  if (!config.read_only && !repos_->zone_sums.PendingSites().empty()) {
    Transaction tx(*db_);
    repos_->FillPendingZoneSums();
    Commit(tx);
  }
}

MapStore::~MapStore() = default;

void MapStore::Commit(Transaction& tx) {
  tx.Commit();
  write_generation_.fetch_add(1, std::memory_order_release);
}

// ---------------------------------------------------------------------------------- sites

void MapStore::CreateSite(const maps::Site& site) {
  ValidateSite(site);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  repos_->sites.Insert(site);
  Commit(tx);
}

void MapStore::UpdateSite(const maps::Site& site) {
  ValidateSite(site);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Site before = repos_->sites.Get(site.id);
  repos_->sites.Update(site);
  // A site that keeps its floor images for less time, or not at all, loses the older ones now.
  if (site.floor_image_days < before.floor_image_days) {
    repos_->floor_images.DeleteExpired(config_.clock->Now());
  }
  // FreMEn learns the open hours only: its sums are made again from the rows (a write whose
  // cost grows with history, like PutZone's).
  if (before.opening_hours != site.opening_hours) {
    repos_->RebuildZoneMoments(repos_->sites.Get(site.id), repos_->zones.List(site.id));
  }
  repos_->sites.BumpDataVersion(site.id);
  Commit(tx);
}

std::optional<maps::Site> MapStore::FindSite(const std::string& id) {
  std::lock_guard lock(mutex_);
  return repos_->sites.Find(id);
}

maps::Site MapStore::GetSite(const std::string& id) {
  std::lock_guard lock(mutex_);
  return repos_->sites.Get(id);
}

std::vector<maps::Site> MapStore::ListSites() {
  std::lock_guard lock(mutex_);
  return repos_->sites.List();
}

int64_t MapStore::DataVersion(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  return repos_->sites.DataVersion(site_id);
}

// -------------------------------------------------------------------------------- layers

maps::TiledLayer MapStore::QueryLayer(const std::string& site_id, maps::LayerName layer,
                                      const LayerSelector& which) {
  std::lock_guard lock(mutex_);
  const maps::Site site = repos_->sites.Get(site_id);
  if (which.instant()) {
    throw InvalidInput(
        "the presence layer for an instant is predicted by planning::CellPresenceLayers, not "
        "stored");
  }
  const int* slot = which.slot();
  const std::string* mission_id = which.mission_id();
  if (slot) {
    const int slot_count = maps::kMinutesPerWeek / site.slot_minutes;
    if (*slot < 0 || *slot >= slot_count) {
      throw InvalidInput("slot " + std::to_string(*slot) + " is outside 0.." +
                         std::to_string(slot_count - 1));
    }
  } else {
    const auto m = repos_->missions.Find(*mission_id);
    if (!m || m->site_id != site_id) {
      throw NotFound("no mission '" + *mission_id + "' at site '" + site_id + "'",
                     "mission-not-found");
    }
  }
  LayerRepository& layers = repos_->layers;
  return DeriveLayer(layer, mission_id != nullptr, [&](maps::StoredLayer l) {
    return slot ? layers.ReadSlotLayer(site_id, l, *slot) : layers.ReadMissionLayer(*mission_id, l);
  });
}

maps::TiledLayer MapStore::ReadSlotLayer(const std::string& site_id, maps::StoredLayer layer,
                                         int slot) {
  std::lock_guard lock(mutex_);
  return repos_->layers.ReadSlotLayer(site_id, layer, slot);
}

maps::TiledLayer MapStore::ReadMissionLayer(const std::string& mission_id,
                                            maps::StoredLayer layer) {
  std::lock_guard lock(mutex_);
  return repos_->layers.ReadMissionLayer(mission_id, layer);
}

std::map<int, maps::TiledLayer> MapStore::ReadSlotLayers(const std::string& site_id,
                                                         maps::StoredLayer layer,
                                                         geometry::TileIndex min,
                                                         geometry::TileIndex max) {
  std::lock_guard lock(mutex_);
  return repos_->layers.ReadSlotLayers(site_id, layer, min, max);
}

std::map<std::pair<std::string, int>, maps::TiledLayer> MapStore::ReadMissionSlotLayers(
    const std::string& site_id, maps::StoredLayer layer, geometry::TileIndex min,
    geometry::TileIndex max) {
  std::lock_guard lock(mutex_);
  return repos_->layers.ReadMissionSlotLayers(site_id, layer, min, max);
}

std::map<std::string, std::vector<MissionZoneSums>> MapStore::ReadZoneSums(
    const std::string& site_id) {
  std::lock_guard lock(mutex_);
  const maps::Site site = repos_->sites.Get(site_id);
  if (!repos_->zone_sums.IsPending(site_id)) return repos_->zone_sums.Read(site_id);
  // Only a read-only store sees a site not filled yet (a writable one fills all at open):
  // computed here, as the rows would be.
  std::map<std::string, std::vector<MissionZoneSums>> out;
  const std::vector<maps::Zone> zone_list = repos_->zones.List(site_id);
  for (const maps::Mission& m : repos_->missions.List(site_id)) {
    for (maps::ZoneMissionSums& z : repos_->StoredZoneSums(m, zone_list, site)) {
      out[z.zone].push_back({m.id, z.slot, z.sums, z.t});
    }
  }
  for (auto& [zone, rows] : out) {
    std::sort(rows.begin(), rows.end(), [](const MissionZoneSums& a, const MissionZoneSums& b) {
      return std::tie(a.mission_id, a.slot) < std::tie(b.mission_id, b.slot);
    });
  }
  return out;
}

std::map<std::string, maps::PresenceMoments> MapStore::ReadZoneMoments(const std::string& site_id) {
  {
    std::lock_guard lock(mutex_);
    repos_->sites.Get(site_id);
    if (!repos_->zone_sums.IsPending(site_id)) return repos_->zone_sums.ReadMoments(site_id);
  }
  // A read-only store's site not filled yet: from the rows as ReadZoneSums computes them.
  const auto rows = ReadZoneSums(site_id);
  std::lock_guard lock(mutex_);
  return repos_->MomentsFromRows(repos_->sites.Get(site_id), repos_->zones.List(site_id), rows);
}

std::map<std::string, std::map<int, maps::ZoneSlotSums>> MapStore::ReadZoneSlotSums(
    const std::string& site_id) {
  std::lock_guard lock(mutex_);
  const maps::Site site = repos_->sites.Get(site_id);
  if (!repos_->zone_sums.IsPending(site_id)) return repos_->zone_sums.ReadSlotSums(site_id);
  // A read-only store's site not filled yet: computed as the rows would be.
  auto sums =
      repos_->ZoneSlotSumsOf(site, repos_->zones.List(site_id), Repositories::AllSlots(site), true);
  for (auto& [zone, by_slot] : sums) {
    std::erase_if(by_slot, [](const auto& entry) { return entry.second.Empty(); });
  }
  return sums;
}

// --------------------------------------------------------------------------------- zones

void MapStore::PutZone(const std::string& site_id, const maps::Zone& zone) {
  ValidateZone(zone);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const maps::Site site = repos_->sites.Get(site_id);
  // Checked here, where the site's cells are known: a zone planning could not cover would
  // break every plan and report of its site.
  const double cells = maps::BoundingBoxCells(zone.polygon, geometry::GridGeometry(site.cell_size));
  if (cells > static_cast<double>(maps::kMaxZoneCells)) {
    throw InvalidInput("zone '" + zone.name + "' spans " +
                       std::to_string(static_cast<int64_t>(cells)) + " cells of " +
                       std::to_string(site.cell_size) + " m; at most " +
                       std::to_string(maps::kMaxZoneCells) + " are allowed");
  }
  repos_->zones.Put(site_id, zone);
  repos_->RecomputeZoneSums(site_id, zone);  // the one write whose cost grows with history
  repos_->sites.BumpDataVersion(site_id);
  Commit(tx);
}

std::vector<maps::Zone> MapStore::ListZones(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  repos_->sites.Get(site_id);
  return repos_->zones.List(site_id);
}

bool MapStore::DeleteZone(const std::string& site_id, const std::string& name) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  repos_->sites.Get(site_id);
  const bool deleted = repos_->zones.Delete(site_id, name);
  repos_->zone_sums.DeleteZone(site_id, name);
  repos_->zone_sums.DeleteMoments(site_id, name);
  repos_->zone_sums.DeleteSlotSums(site_id, name);
  if (deleted) repos_->sites.BumpDataVersion(site_id);
  Commit(tx);
  return deleted;
}

// -------------------------------------------------------------------------------- tokens

void MapStore::CreateToken(const TokenRecord& token) {
  ValidateToken(token);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  repos_->tokens.Insert(token);
  Commit(tx);
}

bool MapStore::RevokeToken(const std::string& name) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const bool revoked = repos_->tokens.Revoke(name);
  Commit(tx);
  return revoked;
}

std::vector<TokenRecord> MapStore::ListTokens() {
  std::lock_guard lock(mutex_);
  return repos_->tokens.List();
}

// --------------------------------------------------------------------------- static maps

void MapStore::Repositories::ReplaceStaticMap(const std::string& site_id,
                                              const maps::StaticMap& map) {
  sites.Get(site_id);
  static_maps.Put(site_id, map);
  sites.BumpDataVersion(site_id);
}

void MapStore::PutStaticMap(const std::string& site_id, const maps::StaticMap& map) {
  ValidateStaticMap(map);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  repos_->ReplaceStaticMap(site_id, map);
  Commit(tx);
}

std::optional<maps::StaticMap> MapStore::GetStaticMap(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  return repos_->static_maps.Find(site_id);
}

// -------------------------------------------------------------------------------- models

int64_t MapStore::AddModel(const ModelRecord& record) {
  ValidateModel(record);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const int64_t version = repos_->models.Add(record);
  Commit(tx);
  return version;
}

void MapStore::ActivateModel(const std::string& kind, int64_t version) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  repos_->models.Activate(kind, version);
  Commit(tx);
}

void MapStore::DeactivateModels(const std::string& kind) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  repos_->models.Deactivate(kind);
  Commit(tx);
}

std::optional<ModelRecord> MapStore::FindModel(const std::string& kind, int64_t version) {
  std::lock_guard lock(mutex_);
  return repos_->models.Find(kind, version);
}

std::optional<ModelRecord> MapStore::ActiveModel(const std::string& kind) {
  std::lock_guard lock(mutex_);
  return repos_->models.Active(kind);
}

std::vector<ModelRecord> MapStore::ListModels(const std::string& kind) {
  std::lock_guard lock(mutex_);
  return repos_->models.List(kind);
}

int MapStore::PruneModels(const std::string& kind, int keep) {
  if (keep < 1) throw InvalidInput("keep at least one model");
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  const int deleted = repos_->models.Prune(kind, keep);
  Commit(tx);
  return deleted;
}

// ------------------------------------------------------------------------------ database

// These two concern the file and connection, not any repository's rows, so their SQL is here.
void MapStore::CheckWritable() {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);  // BEGIN IMMEDIATE; rolled back on scope exit
  db_->Exec("UPDATE sites SET data_version = data_version WHERE 1 = 0");
}

std::string MapStore::IntegrityCheck() {
  std::lock_guard lock(mutex_);
  // PostgreSQL checks its pages itself (and amcheck is the administrator's): here the question
  // is only whether the store answers.
  Statement s =
      db_->Prepare(IsPostgresUrl(config_.path) ? "SELECT 'ok'" : "PRAGMA integrity_check");
  std::string report;
  while (s.Step()) {
    if (!report.empty()) report += "\n";
    report += s.ColumnText(0);
  }
  return report;
}

}  // namespace cleanmap::mapstore
