#include "mapstore/zone_sums_repository.h"

#include "mapstore/database.h"

namespace cleanmap::mapstore {

void ZoneSumsRepository::ReplaceMission(const std::string& mission_id,
                                        const std::vector<maps::ZoneMissionSums>& sums) {
  db_.Prepare("DELETE FROM zone_mission_sums WHERE mission_id = ?").Bind(1, mission_id).Run();
  Insert(mission_id, sums);
}

void ZoneSumsRepository::Insert(const std::string& mission_id,
                                const std::vector<maps::ZoneMissionSums>& sums) {
  Statement insert = db_.Prepare(
      "INSERT INTO zone_mission_sums(mission_id, zone, slot, observed_cells, observed_seconds, "
      "presence, t) VALUES(?, ?, ?, ?, ?, ?, ?)");
  for (const maps::ZoneMissionSums& z : sums) {
    insert.Bind(1, mission_id).Bind(2, z.zone).Bind(3, z.slot);
    insert.Bind(4, z.sums.observed_cells).Bind(5, z.sums.observed_seconds);
    insert.Bind(6, z.sums.presence).Bind(7, z.t).Run();
    insert.Reset();
  }
}

void ZoneSumsRepository::DeleteZone(const std::string& site_id, const std::string& zone) {
  db_.Prepare(
         "DELETE FROM zone_mission_sums WHERE zone = ? AND mission_id IN "
         "(SELECT id FROM missions WHERE site_id = ?)")
      .Bind(1, zone)
      .Bind(2, site_id)
      .Run();
}

std::vector<maps::ZoneMissionSums> ZoneSumsRepository::ReadMission(const std::string& mission_id) {
  std::vector<maps::ZoneMissionSums> out;
  Statement s = db_.Prepare(
      "SELECT zone, slot, observed_cells, observed_seconds, presence, t FROM zone_mission_sums "
      "WHERE mission_id = ? ORDER BY zone, slot");
  s.Bind(1, mission_id);
  while (s.Step()) {
    out.push_back({s.ColumnText(0),
                   static_cast<int>(s.ColumnInt(1)),
                   {static_cast<int>(s.ColumnInt(2)), s.ColumnDouble(3), s.ColumnDouble(4)},
                   s.ColumnDouble(5)});
  }
  return out;
}

std::map<std::string, std::vector<MissionZoneSums>> ZoneSumsRepository::Read(
    const std::string& site_id) {
  std::map<std::string, std::vector<MissionZoneSums>> out;
  Statement s = db_.Prepare(
      "SELECT z.zone, z.mission_id, z.slot, z.observed_cells, z.observed_seconds, z.presence, "
      "z.t FROM zone_mission_sums z JOIN missions m ON m.id = z.mission_id WHERE m.site_id = ? "
      "ORDER BY z.zone, z.mission_id, z.slot");
  s.Bind(1, site_id);
  while (s.Step()) {
    MissionZoneSums row;
    row.mission_id = s.ColumnText(1);
    row.slot = static_cast<int>(s.ColumnInt(2));
    row.sums = {static_cast<int>(s.ColumnInt(3)), s.ColumnDouble(4), s.ColumnDouble(5)};
    row.t = s.ColumnDouble(6);
    out[s.ColumnText(0)].push_back(std::move(row));
  }
  return out;
}

std::map<std::string, maps::PresenceMoments> ZoneSumsRepository::ReadMoments(
    const std::string& site_id) {
  std::map<std::string, maps::PresenceMoments> out;
  Statement s = db_.Prepare("SELECT zone, data FROM zone_moments WHERE site_id = ?");
  s.Bind(1, site_id);
  while (s.Step()) out.emplace(s.ColumnText(0), maps::PresenceMoments::Decode(s.ColumnBlob(1)));
  return out;
}

void ZoneSumsRepository::WriteMoments(const std::string& site_id, const std::string& zone,
                                      const maps::PresenceMoments& moments) {
  db_.Prepare(
         "INSERT INTO zone_moments(site_id, zone, data) VALUES(?, ?, ?) ON CONFLICT(site_id, zone) "
         "DO UPDATE SET data = excluded.data")
      .Bind(1, site_id)
      .Bind(2, zone)
      .BindBlob(3, moments.Encode())
      .Run();
}

void ZoneSumsRepository::DeleteMoments(const std::string& site_id, const std::string& zone) {
  db_.Prepare("DELETE FROM zone_moments WHERE site_id = ? AND zone = ?")
      .Bind(1, site_id)
      .Bind(2, zone)
      .Run();
}

void ZoneSumsRepository::WriteSlotSums(const std::string& site_id, const std::string& zone,
                                       int slot, const maps::ZoneSlotSums& sums) {
  if (sums.Empty()) {
    db_.Prepare("DELETE FROM zone_slot_sums WHERE site_id = ? AND zone = ? AND slot = ?")
        .Bind(1, site_id)
        .Bind(2, zone)
        .Bind(3, slot)
        .Run();
    return;
  }
  Statement s = db_.Prepare(
      "INSERT INTO zone_slot_sums(site_id, zone, slot, observed_cells, observed_seconds, "
      "presence, dirt_observed_cells, dirt_frequency) VALUES(?, ?, ?, ?, ?, ?, ?, ?) "
      "ON CONFLICT(site_id, zone, slot) DO UPDATE SET observed_cells = excluded.observed_cells, "
      "observed_seconds = excluded.observed_seconds, presence = excluded.presence, "
      "dirt_observed_cells = excluded.dirt_observed_cells, "
      "dirt_frequency = excluded.dirt_frequency");
  s.Bind(1, site_id).Bind(2, zone).Bind(3, slot).Bind(4, sums.presence.observed_cells);
  s.Bind(5, sums.presence.observed_seconds).Bind(6, sums.presence.presence);
  s.Bind(7, sums.dirt_observed_cells).Bind(8, sums.dirt_frequency).Run();
}

std::map<std::string, std::map<int, maps::ZoneSlotSums>> ZoneSumsRepository::ReadSlotSums(
    const std::string& site_id) {
  std::map<std::string, std::map<int, maps::ZoneSlotSums>> out;
  Statement s = db_.Prepare(
      "SELECT zone, slot, observed_cells, observed_seconds, presence, dirt_observed_cells, "
      "dirt_frequency FROM zone_slot_sums WHERE site_id = ?");
  s.Bind(1, site_id);
  while (s.Step()) {
    maps::ZoneSlotSums& sums = out[s.ColumnText(0)][static_cast<int>(s.ColumnInt(1))];
    sums.presence = {static_cast<int>(s.ColumnInt(2)), s.ColumnDouble(3), s.ColumnDouble(4)};
    sums.dirt_observed_cells = static_cast<int>(s.ColumnInt(5));
    sums.dirt_frequency = s.ColumnDouble(6);
  }
  return out;
}

void ZoneSumsRepository::DeleteSlotSums(const std::string& site_id, const std::string& zone) {
  db_.Prepare("DELETE FROM zone_slot_sums WHERE site_id = ? AND zone = ?")
      .Bind(1, site_id)
      .Bind(2, zone)
      .Run();
}

std::vector<std::string> ZoneSumsRepository::PendingSites() {
  std::vector<std::string> sites;
  Statement s = db_.Prepare("SELECT site_id FROM zone_sums_pending ORDER BY site_id");
  while (s.Step()) sites.push_back(s.ColumnText(0));
  return sites;
}

bool ZoneSumsRepository::IsPending(const std::string& site_id) {
  Statement s = db_.Prepare("SELECT 1 FROM zone_sums_pending WHERE site_id = ?");
  s.Bind(1, site_id);
  return s.Step();
}

void ZoneSumsRepository::ClearPending(const std::string& site_id) {
  db_.Prepare("DELETE FROM zone_sums_pending WHERE site_id = ?").Bind(1, site_id).Run();
}

}  // namespace cleanmap::mapstore
