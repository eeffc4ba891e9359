#include "mapstore/site_repository.h"

#include "common/errors.h"
#include "maps/time_slots.h"
#include "mapstore/database.h"
#include "mapstore/limits.h"
#include "mapstore/map_store.h"
#include "mapstore/store_util.h"

namespace cleanmap::mapstore {
namespace {

constexpr const char* kSiteColumns =
    "id, name, timezone, cell_size, slot_minutes, opening_hours, floor_image_days";

maps::Site ReadSiteRow(const Statement& s) {
  maps::Site site{s.ColumnText(0), s.ColumnText(1), s.ColumnText(2), s.ColumnDouble(3),
                  static_cast<int>(s.ColumnInt(4))};
  if (!s.IsNull(5)) site.opening_hours = maps::ParseWeeklyHours(SplitLines(s.ColumnText(5)));
  site.floor_image_days = static_cast<int>(s.ColumnInt(6));
  return site;
}

Statement& BindOpeningHours(Statement& s, int index, const maps::Site& site) {
  if (!site.opening_hours) return s.BindNull(index);
  return s.Bind(index, JoinLines(maps::FormatWeeklyHours(*site.opening_hours)));
}

}  // namespace

void ValidateSite(const maps::Site& site) {
  ValidateId(site.id, "site");
  if (!site.name.empty() && !ValidName(site.name, 128)) {
    throw InvalidInput("site name must be 1..128 characters without control characters");
  }
  if (!(site.cell_size >= 0.01 && site.cell_size <= 10.0)) {
    throw InvalidInput("cell size must be between 0.01 and 10 m");
  }
  const maps::SlotScheme validated(site.timezone, site.slot_minutes);  // throws InvalidInput
  (void)validated;
  if (site.opening_hours && site.opening_hours->Empty()) {
    throw InvalidInput("opening hours must open on some day; leave them out if not known");
  }
  if (site.floor_image_days < 0 || site.floor_image_days > kMaxFloorImageDays) {
    throw InvalidInput("floor_image_days must be 0 (floor images not kept) to " +
                       std::to_string(kMaxFloorImageDays));
  }
}

void SiteRepository::Insert(const maps::Site& site) {
  Statement exists = db_.Prepare("SELECT 1 FROM sites WHERE id = ?");
  exists.Bind(1, site.id);
  if (exists.Step()) throw Conflict("site '" + site.id + "' already exists", "site-exists");
  Statement insert = db_.Prepare(
      "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at, opening_hours, "
      "floor_image_days) VALUES(?, ?, ?, ?, ?, ?, ?, ?)");
  insert.Bind(1, site.id)
      .Bind(2, site.name.empty() ? site.id : site.name)
      .Bind(3, site.timezone)
      .Bind(4, site.cell_size)
      .Bind(5, site.slot_minutes)
      .Bind(6, clock_.Now());
  BindOpeningHours(insert, 7, site).Bind(8, site.floor_image_days).Run();
}

void SiteRepository::Update(const maps::Site& site) {
  const maps::Site stored = Get(site.id);
  if (site.timezone != stored.timezone || site.cell_size != stored.cell_size ||
      site.slot_minutes != stored.slot_minutes) {
    throw Conflict("site '" + site.id +
                       "' keeps its time zone, cell size and slot length: its layers are in them",
                   "site-fixed");
  }
  Statement update = db_.Prepare(
      "UPDATE sites SET name = ?, opening_hours = ?, floor_image_days = ? WHERE id = ?");
  update.Bind(1, site.name.empty() ? site.id : site.name);
  BindOpeningHours(update, 2, site).Bind(3, site.floor_image_days).Bind(4, site.id).Run();
}

std::optional<maps::Site> SiteRepository::Find(const std::string& id) {
  Statement s = db_.Prepare(std::string("SELECT ") + kSiteColumns + " FROM sites WHERE id = ?");
  s.Bind(1, id);
  if (!s.Step()) return std::nullopt;
  return ReadSiteRow(s);
}

maps::Site SiteRepository::Get(const std::string& id) {
  std::optional<maps::Site> site = Find(id);
  if (!site) throw NotFound("no site '" + id + "'", "site-not-found");
  return *std::move(site);
}

std::vector<maps::Site> SiteRepository::List() {
  std::vector<maps::Site> sites;
  Statement s = db_.Prepare(std::string("SELECT ") + kSiteColumns + " FROM sites ORDER BY id");
  while (s.Step()) sites.push_back(ReadSiteRow(s));
  return sites;
}

void SiteRepository::BumpDataVersion(const std::string& site_id) {
  db_.Prepare("UPDATE sites SET data_version = data_version + 1 WHERE id = ?")
      .Bind(1, site_id)
      .Run();
}

int64_t SiteRepository::DataVersion(const std::string& site_id) {
  Statement s = db_.Prepare("SELECT data_version FROM sites WHERE id = ?");
  s.Bind(1, site_id);
  if (!s.Step()) throw NotFound("no site '" + site_id + "'", "site-not-found");
  return s.ColumnInt(0);
}

}  // namespace cleanmap::mapstore
