#include "mapstore/mission_repository.h"

#include <cstdint>

#include "common/errors.h"
#include "mapstore/database.h"
#include "mapstore/limits.h"

namespace cleanmap::mapstore {
namespace {

constexpr const char* kMissionColumns = "id, site_id, robot, start_t, end_t, ended, raw_deleted_at";

maps::Mission ReadMissionRow(Statement& s) {
  maps::Mission m;
  m.id = s.ColumnText(0);
  m.site_id = s.ColumnText(1);
  m.robot = s.ColumnText(2);
  if (!s.IsNull(3)) m.start_t = s.ColumnDouble(3);
  if (!s.IsNull(4)) m.end_t = s.ColumnDouble(4);
  m.ended = s.ColumnInt(5) != 0;
  return m;
}

}  // namespace

void ValidateSpan(const maps::Mission& m) {
  if (m.start_t && m.end_t) {
    if (*m.end_t < *m.start_t) throw InvalidInput("mission '" + m.id + "' ends before it starts");
    if (*m.end_t - *m.start_t > kMaxMissionSeconds) {
      throw InvalidInput("mission '" + m.id + "' spans " +
                         std::to_string(static_cast<int64_t>((*m.end_t - *m.start_t) / 3600)) +
                         " h; a mission may span at most 48 h");
    }
  }
}

void RequireOpen(const maps::Mission& m) {
  if (m.ended) {
    throw Conflict("mission '" + m.id + "' has ended; re-import it to change its data",
                   "mission-ended");
  }
}

void MissionRepository::Upsert(const maps::Mission& m) {
  Statement s = db_.Prepare(
      "INSERT INTO missions(id, site_id, robot, start_t, end_t, ended) VALUES(?, ?, ?, ?, ?, ?) "
      "ON CONFLICT(id) DO UPDATE SET robot = excluded.robot, start_t = excluded.start_t, "
      "end_t = excluded.end_t, ended = excluded.ended");
  s.Bind(1, m.id).Bind(2, m.site_id).Bind(3, m.robot);
  m.start_t ? s.Bind(4, *m.start_t) : s.BindNull(4);
  m.end_t ? s.Bind(5, *m.end_t) : s.BindNull(5);
  s.Bind(6, m.ended ? 1 : 0).Run();
}

std::optional<maps::Mission> MissionRepository::Find(const std::string& id) {
  Statement s =
      db_.Prepare(std::string("SELECT ") + kMissionColumns + " FROM missions WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step()) return std::nullopt;
  return ReadMissionRow(s);
}

maps::Mission MissionRepository::Get(const std::string& id) {
  std::optional<maps::Mission> m = Find(id);
  if (!m) throw NotFound("no mission '" + id + "'", "mission-not-found");
  return *std::move(m);
}

std::vector<maps::Mission> MissionRepository::List(const std::string& site_id) {
  std::vector<maps::Mission> missions;
  Statement s = db_.Prepare(std::string("SELECT ") + kMissionColumns +
                            " FROM missions WHERE site_id = ? ORDER BY start_t NULLS FIRST, id");
  s.Bind(1, site_id);
  while (s.Step()) missions.push_back(ReadMissionRow(s));
  return missions;
}

std::vector<maps::Mission> MissionRepository::EndedOverlapping(const std::string& site_id,
                                                               double from, double to) {
  std::vector<maps::Mission> missions;
  // A mission spans at most kMaxMissionSeconds: the start bound keeps this to an index range.
  Statement s = db_.Prepare(std::string("SELECT ") + kMissionColumns +
                            " FROM missions WHERE site_id = ? AND start_t > ? AND start_t < ? "
                            "AND end_t > ? AND ended <> 0 AND raw_deleted_at IS NULL "
                            "ORDER BY start_t, id");
  s.Bind(1, site_id).Bind(2, from - kMaxMissionSeconds - 1.0).Bind(3, to).Bind(4, from);
  while (s.Step()) missions.push_back(ReadMissionRow(s));
  return missions;
}

std::vector<std::string> MissionRepository::EndedBeforeWithRawData(double t) {
  std::vector<std::string> ids;
  Statement s = db_.Prepare(
      "SELECT id FROM missions WHERE ended <> 0 AND end_t < ? AND raw_deleted_at IS NULL "
      "ORDER BY id");
  s.Bind(1, t);
  while (s.Step()) ids.push_back(s.ColumnText(0));
  return ids;
}

std::optional<double> MissionRepository::RawDeletedAt(const std::string& id) {
  Statement s = db_.Prepare("SELECT raw_deleted_at FROM missions WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step() || s.IsNull(0)) return std::nullopt;
  return s.ColumnDouble(0);
}

void MissionRepository::SetRawDeletedAt(const std::string& id, std::optional<double> t) {
  Statement s = db_.Prepare("UPDATE missions SET raw_deleted_at = ? WHERE id = ?");
  t ? s.Bind(1, *t) : s.BindNull(1);
  s.Bind(2, id).Run();
}

bool MissionRepository::ExistsAtSite(const std::string& id, const std::string& site_id) {
  Statement s = db_.Prepare("SELECT site_id FROM missions WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step()) return false;
  if (s.ColumnText(0) != site_id) {
    throw Conflict("mission '" + id + "' belongs to site '" + s.ColumnText(0) + "'",
                   "mission-other-site");
  }
  return true;
}

MissionSummary MissionRepository::Summary(const std::string& id) {
  MissionSummary summary;
  summary.mission = Get(id);
  summary.raw_deleted_at = RawDeletedAt(id);
  auto count = [&](const char* sql) {
    Statement s = db_.Prepare(sql);
    s.Bind(1, id);
    s.Step();
    return s.ColumnInt(0);
  };
  summary.track_count = count("SELECT count(*) FROM tracks WHERE mission_id = ?");
  summary.track_point_count =
      count("SELECT coalesce(sum(point_count), 0) FROM tracks WHERE mission_id = ?");
  summary.detection_count =
      count("SELECT coalesce(sum(count), 0) FROM detection_chunks WHERE mission_id = ?");
  summary.floor_object_count =
      count("SELECT coalesce(sum(count), 0) FROM floor_object_chunks WHERE mission_id = ?");
  return summary;
}

}  // namespace cleanmap::mapstore
