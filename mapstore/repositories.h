// MapStore's pimpl: one repository per concern over the store's one connection, and the
// compositions of several that more than one public method needs. Only map_store*.cc include
// this; like the repositories, its members assume the caller holds MapStore's mutex and, for
// writes, an open Transaction. mapstore-internal.
#pragma once

#include <optional>
#include <set>
#include <string>

#include "common/clock.h"
#include "maps/human_layers.h"
#include "maps/static_map.h"
#include "mapstore/floor_image_repository.h"
#include "mapstore/layer_repository.h"
#include "mapstore/map_store.h"
#include "mapstore/mission_repository.h"
#include "mapstore/model_repository.h"
#include "mapstore/sample_repository.h"
#include "mapstore/site_repository.h"
#include "mapstore/static_map_repository.h"
#include "mapstore/token_repository.h"
#include "mapstore/zone_repository.h"
#include "mapstore/zone_sums_repository.h"

namespace cleanmap::mapstore {

struct MapStore::Repositories {
  Repositories(Database& db, const Clock& clock)
      : sites(db, clock),
        missions(db),
        samples(db),
        layers(db),
        zones(db),
        zone_sums(db),
        tokens(db, clock),
        models(db, clock),
        static_maps(db, clock),
        floor_images(db) {}

  // Replaces the site's static map (NotFound if there is no such site) and bumps its data
  // version.
  void ReplaceStaticMap(const std::string& site_id, const maps::StaticMap& map);
  // Recomputes the mission's contribution from its stored data and the site's static map as it
  // stands now, replaces the stored one by it and bumps the site's data version. Other robots'
  // missions at the site at the same time count once: a mission's human layers are what it adds,
  // over its span, to its predecessors' (maps::ComputeJointHumanLayers with and without it), so
  // at every moment the aggregates hold what the robots there saw together. The missions after
  // it that share its time (or did before this change: `before`, its old span) are recomputed.
  void RecomputeMission(const std::string& mission_id,
                        std::optional<std::pair<double, double>> before = std::nullopt);
  // The ended missions whose spans overlap the mission's and that started before it (by start_t,
  // then id), at most kMaxConcurrentMissions.
  std::vector<maps::Mission> Predecessors(const maps::Mission& mission);
  static constexpr size_t kMaxConcurrentMissions = 16;
  // What a mission recorded, for its contribution.
  maps::MissionRecord RecordOf(const maps::Mission& m, const maps::Site& site,
                               const maps::StaticMap* static_map);
  void StoreWithPredecessors(const maps::Site& site, const maps::Mission& m,
                             const maps::StaticMap* static_map);
  // Stores one mission's contribution with the zones' rows (from `alone`: what it saw by
  // itself), moments and slot sums it moves.
  void StoreMission(const maps::Site& site, const maps::Mission& m,
                    const maps::MissionContribution& fresh, const maps::MissionContribution& alone);
  // The zones' shares of one stored mission (maps::ZoneSumsOf over its stored layers).
  std::vector<maps::ZoneMissionSums> StoredZoneSums(const maps::Mission& mission,
                                                    const std::vector<maps::Zone>& zones,
                                                    const maps::Site& site);
  // Recomputes `zone`'s rows of every mission of the site and its moments (after the zone
  // changed).
  void RecomputeZoneSums(const std::string& site_id, const maps::Zone& zone);
  // Moves the moments of the site's zones from one mission's rows `before` to its rows `after`.
  void UpdateZoneMoments(const maps::Site& site, const std::vector<maps::Zone>& zones,
                         const std::vector<maps::ZoneMissionSums>& before,
                         const std::vector<maps::ZoneMissionSums>& after);
  // The moments of `zones` from their stored rows (after the zones or opening hours changed).
  std::map<std::string, maps::PresenceMoments> MomentsFromRows(
      const maps::Site& site, const std::vector<maps::Zone>& zones,
      const std::map<std::string, std::vector<MissionZoneSums>>& rows);
  void RebuildZoneMoments(const maps::Site& site, const std::vector<maps::Zone>& zones);
  // The zones' shares of the given slots' aggregates, and of the whole week's dirt
  // (maps::kWholeWeekSlot) when `whole_week_dirt`; by zone name, then slot.
  using SlotSumsByZone = std::map<std::string, std::map<int, maps::ZoneSlotSums>>;
  SlotSumsByZone ZoneSlotSumsOf(const maps::Site& site, const std::vector<maps::Zone>& zones,
                                const std::set<int>& slots, bool whole_week_dirt);
  // Stores them (rows of empty sums are deleted).
  void UpdateZoneSlotSums(const maps::Site& site, const std::vector<maps::Zone>& zones,
                          const std::set<int>& slots, bool whole_week_dirt);
  // Every slot of the site's week.
  static std::set<int> AllSlots(const maps::Site& site);
  // Fills the rows, moments and slot sums of the sites stored before the tables existed.
  void FillPendingZoneSums();
  // Keeps the mission's floor image if its site keeps them and it is not already past its time.
  void KeepFloorImage(const maps::Site& site, const std::string& mission_id,
                      const maps::FloorImage& image, double now);

  // The store's rules for the human layers (MapStoreConfig::human).
  maps::HumanLayerConfig human;
  SiteRepository sites;
  MissionRepository missions;
  SampleRepository samples;
  LayerRepository layers;
  ZoneRepository zones;
  ZoneSumsRepository zone_sums;
  TokenRepository tokens;
  ModelRepository models;
  StaticMapRepository static_maps;
  FloorImageRepository floor_images;
};

}  // namespace cleanmap::mapstore
