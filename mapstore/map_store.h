// The map store: sites, missions and their raw data, and the tiled per-slot layers that
// accumulate what missions saw, persisted in one SQLite file (the embedded default) or in a
// PostgreSQL database that several servers share (database.h: the same SQL on both).
//
// Durability: every write method returns only after its transaction is committed (WAL mode,
// synchronous=FULL by default), so an acknowledged write survives kill -9 and power loss.
// Counting once: raw mission data is keyed (poses by t, track points by track id and t, dirt by
// t and position), and each mission's contribution to the slot layers is stored beside the
// aggregate; finishing or re-importing a mission replaces its old contribution by the new one in
// the same transaction, so nothing is counted twice.
// Threads: one writer; all methods are serialised by an internal mutex. Processes: writers take
// turns (SQLite's write lock, a PostgreSQL advisory lock), so writes are transactional across
// the servers that share a database; each site's DataVersion is how they see each other's.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/clock.h"
#include "maps/human_layers.h"
#include "maps/layers.h"
#include "maps/mission_contribution.h"
#include "maps/static_map.h"
#include "maps/tiled_layer.h"
#include "maps/zone_presence.h"
#include "mapstore/types.h"

namespace cleanmap::mapstore {

class Database;
class Transaction;

struct MapStoreConfig {
  // A SQLite file (created if missing), or a PostgreSQL URL (postgresql://user@host/db; the
  // schema is created in an empty database) that several servers may share.
  std::string path;
  bool read_only = false;        // open for queries only
  bool synchronous_full = true;  // fsync each commit (false: survives crashes, not power loss)
  int busy_timeout_ms = 5000;    // wait this long for another process's write lock
  maps::HumanLayerConfig human;  // footprint and gap rules for the human layers
  std::shared_ptr<const Clock> clock = DefaultClock();  // stamps created_at / updated_at
};

// Which data a layer query reads: one slot of the site's week, one mission, or (presence only) a
// prediction for an instant by a per-cell model (planning/cell_presence_layers.h answers those).
// Exactly one, by construction.
struct SlotOfWeek {
  int slot = 0;
};
struct OfMission {
  std::string mission_id;
};
struct AtInstant {
  double t = 0;  // UTC seconds
  maps::CellPresenceModel model = maps::CellPresenceModel::kBest;
};

class LayerSelector {
 public:
  using Which = std::variant<SlotOfWeek, OfMission, AtInstant>;

  LayerSelector() = default;  // slot 0
  // In place: GCC 12 warns of an uninitialised string when a whole variant is moved in.
  LayerSelector(SlotOfWeek s) : which_(std::in_place_type<SlotOfWeek>, s) {}           // NOLINT
  LayerSelector(OfMission m) : which_(std::in_place_type<OfMission>, std::move(m)) {}  // NOLINT
  LayerSelector(AtInstant a) : which_(std::in_place_type<AtInstant>, a) {}             // NOLINT
  static LayerSelector Slot(int slot) { return {SlotOfWeek{slot}}; }
  static LayerSelector Mission(std::string id) { return {OfMission{std::move(id)}}; }
  static LayerSelector At(double t,
                          maps::CellPresenceModel model = maps::CellPresenceModel::kBest) {
    return {AtInstant{t, model}};
  }

  // The one that is set, or nullptr for the others.
  const int* slot() const {
    const auto* s = std::get_if<SlotOfWeek>(&which_);
    return s ? &s->slot : nullptr;
  }
  const std::string* mission_id() const {
    const auto* m = std::get_if<OfMission>(&which_);
    return m ? &m->mission_id : nullptr;
  }
  const AtInstant* instant() const { return std::get_if<AtInstant>(&which_); }
  const Which& which() const { return which_; }

 private:
  Which which_;
};

// One mission's share of one zone in one slot (maps/zone_presence.h), as kept at its end, and
// when: the middle of the mission's time in the slot.
struct MissionZoneSums {
  std::string mission_id;
  int slot = 0;
  maps::ZonePresenceSums sums;
  double t = 0.0;
};

struct MissionSummary {
  maps::Mission mission;
  int64_t pose_count = 0;
  int64_t track_count = 0;
  int64_t track_point_count = 0;
  int64_t dirt_observation_count = 0;
  int64_t detection_count = 0;
  int64_t floor_object_count = 0;
  // When its trajectories and detections were deleted (MapStore::DeleteRawData), if they were.
  std::optional<double> raw_deleted_at;
};

class MapStore {
 public:
  explicit MapStore(const MapStoreConfig& config);
  ~MapStore();
  MapStore(const MapStore&) = delete;
  MapStore& operator=(const MapStore&) = delete;

  const MapStoreConfig& config() const { return config_; }

  // Sites. CreateSite validates the id, time zone, cell size and slot length (InvalidInput) and
  // throws Conflict if the id exists.
  void CreateSite(const maps::Site& site);
  // Changes a site's name and opening hours (the rest is fixed: Conflict) and bumps its data
  // version, since the presence models follow the opening hours. NotFound for an unknown site.
  void UpdateSite(const maps::Site& site);
  std::optional<maps::Site> FindSite(const std::string& id);
  maps::Site GetSite(const std::string& id);  // NotFound
  std::vector<maps::Site> ListSites();

  // Missions. CreateMission is idempotent for the same id and site; Conflict for another site.
  void CreateMission(const maps::Mission& mission);
  std::optional<maps::Mission> FindMission(const std::string& id);
  MissionSummary GetMissionSummary(const std::string& id);  // NotFound
  std::vector<maps::Mission> ListMissions(const std::string& site_id);

  // Appends raw data to a mission (duplicates by key are ignored; a track's new points are merged
  // into its stored points). Each call is one transaction. Layers update when the mission ends.
  void AddPoses(const std::string& mission_id, std::span<const maps::Pose> poses);
  void AddTracks(const std::string& mission_id, std::span<const maps::Track> tracks);
  void AddDirtObservations(const std::string& mission_id,
                           std::span<const maps::DirtObservation> observations);
  // People detections of one detector (e.g. "lidar"), in the map frame. Duplicates of a
  // (t, x, y) are dropped on read. Accepted while the mission is open, like the other samples.
  void AddDetections(const std::string& mission_id, const std::string& detector,
                     std::span<const maps::Detection> detections);
  std::vector<maps::Detection> ReadDetections(const std::string& mission_id,
                                              const std::string& detector);
  // The detectors with stored detections for the mission, by name.
  std::vector<std::string> ListDetectors(const std::string& mission_id);
  // One floor-camera frame: the robot pose, one dirt observation per map cell it saw and the
  // objects on the floor, in one transaction; with its images (pose `pose`) if given and the
  // mission's site keeps floor images (maps::Site::floor_image_days), else they are dropped.
  void AddFloorFrame(const std::string& mission_id, const maps::Pose& pose,
                     std::span<const maps::DirtObservation> cells,
                     std::span<const maps::FloorObjectSighting> objects,
                     const maps::FloorImage* image = nullptr);
  std::vector<maps::FloorObjectSighting> ReadFloorObjects(const std::string& mission_id);
  // The mission's robot poses (by time) and stored trajectories (by track id).
  std::vector<maps::Pose> ReadMissionPoses(const std::string& mission_id);
  std::vector<maps::Track> ReadMissionTracks(const std::string& mission_id);
  // One sensor frame: the robot pose at its time and the people it showed, in one transaction.
  void AddSensorFrame(const std::string& mission_id, const std::string& detector,
                      const maps::Pose& pose, std::span<const maps::Detection> detections);

  // Marks the mission ended (end_t defaults to its last sample) and recomputes its contribution.
  // `tracks` (e.g. what the tracker made of the mission's detections) are merged in first, and a
  // static map given with it replaces the site's before the layers are computed, all in the same
  // transaction.
  void EndMission(const std::string& mission_id, std::optional<double> end_t = std::nullopt,
                  std::span<const maps::Track> tracks = {},
                  const maps::StaticMap* static_map = nullptr);

  // Retention: deletes the trajectories and detections of every mission that ended before
  // `ended_before` (UTC seconds) and marks it (maps::Mission::raw_deleted_at, the store's clock),
  // in one transaction; poses, dirt, floor objects and every layer stay. Such a mission is not
  // computed again from what is left: ending it again is a Conflict (re-importing it replaces it
  // whole), missions that overlap it count it as seen by no one (nor are they made again with
  // it), and zone sums read its stored presence. Returns how many missions lost their raw data.
  int DeleteRawData(double ended_before);

  // The floor images a site kept (maps::Site::floor_image_days), in the order they were kept; of
  // one mission if given; at most `limit`, of ids above `after`.
  std::vector<FloorImageInfo> ListFloorImages(const std::string& site_id,
                                              const std::optional<std::string>& mission_id = {},
                                              int64_t after = 0, int limit = 1000);
  // One PNG as the robot sent it; nullopt if the site has no image `id`.
  std::optional<std::string> ReadFloorImage(const std::string& site_id, int64_t id,
                                            FloorImagePart part);
  bool DeleteFloorImage(const std::string& site_id, int64_t id);
  // Retention: deletes every floor image taken longer ago than its site keeps them (the store's
  // clock), in one transaction; how many.
  int64_t DeleteExpiredFloorImages();

  // Replaces everything stored for data.mission.id by `data` and recomputes its contribution,
  // all in one transaction: importing the same mission twice stores it once. A static map given
  // with it replaces the site's in the same transaction, before the layers are computed, so the
  // mission's own scans decide what it could see.
  void ImportMission(const maps::MissionData& data, const maps::StaticMap* static_map = nullptr);

  // Layer queries. The result's NaN cells are unknown (never observed); see layers.h.
  maps::TiledLayer QueryLayer(const std::string& site_id, maps::LayerName layer,
                              const LayerSelector& which);
  // The aggregate of one stored layer for one slot (fill 0).
  maps::TiledLayer ReadSlotLayer(const std::string& site_id, maps::StoredLayer layer, int slot);
  // A mission's contribution to a stored layer, summed over the slots it touched.
  maps::TiledLayer ReadMissionLayer(const std::string& mission_id, maps::StoredLayer layer);

  // Per zone of the site, by name: each mission's share of it per slot (by mission id, then
  // slot), where the mission observed any of it. Kept with the mission's layers and recomputed
  // when the zone changes, so reading it costs a few rows per mission, never their tiles.
  std::map<std::string, std::vector<MissionZoneSums>> ReadZoneSums(const std::string& site_id);
  // Per zone of the site, by name: the sums of its presence samples the planner fits its models
  // from (maps/presence_moments.h), kept up to date with the rows above in the same transactions.
  // Zones no mission observed have none.
  std::map<std::string, maps::PresenceMoments> ReadZoneMoments(const std::string& site_id);
  // Per zone of the site, by name, then slot: its share of the slot's aggregates, and under
  // maps::kWholeWeekSlot of the dirt pooled over the week; kept with the aggregates. Slots where
  // the zone was never observed are left out.
  std::map<std::string, std::map<int, maps::ZoneSlotSums>> ReadZoneSlotSums(
      const std::string& site_id);

  // Every slot's aggregate of one stored layer, restricted to tiles in [min, max] (inclusive).
  // The per-mission contributions to one slot layer over the tile box, by (mission id, slot):
  // what the temporal models learn from (each mission's slot is one sample at one time).
  std::map<std::pair<std::string, int>, maps::TiledLayer> ReadMissionSlotLayers(
      const std::string& site_id, maps::StoredLayer layer, geometry::TileIndex min,
      geometry::TileIndex max);
  std::map<int, maps::TiledLayer> ReadSlotLayers(const std::string& site_id,
                                                 maps::StoredLayer layer, geometry::TileIndex min,
                                                 geometry::TileIndex max);

  // Bumped in the same transaction as every change to the site's layers or zones: a cache
  // keyed on it is never stale.
  int64_t DataVersion(const std::string& site_id);
  // Counts this process's commits. A reader that remembers it can skip re-reading DataVersion
  // while it is unchanged; writes by other processes are seen only through DataVersion.
  uint64_t write_generation() const { return write_generation_.load(std::memory_order_acquire); }

  // Zones: named polygons per site. PutZone validates (>= 3 finite vertices) and replaces.
  void PutZone(const std::string& site_id, const maps::Zone& zone);
  std::vector<maps::Zone> ListZones(const std::string& site_id);
  bool DeleteZone(const std::string& site_id, const std::string& name);

  // API tokens. CreateToken throws Conflict if the name is taken (revoked names stay taken).
  void CreateToken(const TokenRecord& token);
  bool RevokeToken(const std::string& name);
  std::vector<TokenRecord> ListTokens();

  // The site's static map (static_map.h), replaced as a whole; bumps the site's data version.
  void PutStaticMap(const std::string& site_id, const maps::StaticMap& map);
  std::optional<maps::StaticMap> GetStaticMap(const std::string& site_id);

  // Trained classifiers (model_repository.h). AddModel stores a new version (returned) of
  // record.kind, inactive; ActivateModel makes one version the kind's only active one (NotFound
  // if it does not exist); PruneModels deletes all but the newest `keep` versions and the active
  // one. List returns metadata only (model and range left empty), newest first.
  int64_t AddModel(const ModelRecord& record);
  void ActivateModel(const std::string& kind, int64_t version);
  void DeactivateModels(const std::string& kind);  // none of the kind active
  std::optional<ModelRecord> FindModel(const std::string& kind, int64_t version);
  std::optional<ModelRecord> ActiveModel(const std::string& kind);
  std::vector<ModelRecord> ListModels(const std::string& kind);
  int PruneModels(const std::string& kind, int keep);

  // Throws StorageError unless the database can take a write lock right now (read-only file,
  // locked by another process, ...). Writes nothing.
  void CheckWritable();

  // Runs PRAGMA integrity_check; returns "ok" or SQLite's report. On PostgreSQL, "ok" if the
  // database answers (it checks its own pages).
  std::string IntegrityCheck();

 private:
  // One repository per concern (repositories.h); the public methods lock, open the transaction
  // and compose them.
  struct Repositories;

  void Commit(Transaction& tx);  // commits and counts the commit in write_generation_

  MapStoreConfig config_;
  std::mutex mutex_;
  std::unique_ptr<Database> db_;
  std::unique_ptr<Repositories> repos_;  // uses *db_: declared after it, destroyed before it
  std::atomic<uint64_t> write_generation_{0};
};

// Whether a MapStoreConfig::path names a PostgreSQL database (postgresql:// or postgres://),
// which other servers may share.
bool IsPostgresUrl(std::string_view path);
// The URL with any password replaced by "***", for messages and logs.
std::string RedactedUrl(std::string_view url);

// Site and mission ids: 1..64 characters of [A-Za-z0-9._-]. Throws InvalidInput otherwise.
void ValidateId(const std::string& id, const char* what);

}  // namespace cleanmap::mapstore
