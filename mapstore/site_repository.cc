#include "mapstore/site_repository.h"

#include "common/errors.h"
#include "maps/time_slots.h"
#include "mapstore/limits.h"
#include "mapstore/map_store.h"
#include "mapstore/sqlite_db.h"

namespace cleanmap::mapstore {
namespace {

maps::Site ReadSiteRow(const Statement& s) {
  return maps::Site{s.ColumnText(0), s.ColumnText(1), s.ColumnText(2), s.ColumnDouble(3),
                    static_cast<int>(s.ColumnInt(4))};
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
}

void SiteRepository::Insert(const maps::Site& site) {
  Statement exists = db_.Prepare("SELECT 1 FROM sites WHERE id = ?");
  exists.Bind(1, site.id);
  if (exists.Step()) throw Conflict("site '" + site.id + "' already exists", "site-exists");
  db_.Prepare(
         "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) "
         "VALUES(?, ?, ?, ?, ?, ?)")
      .Bind(1, site.id)
      .Bind(2, site.name.empty() ? site.id : site.name)
      .Bind(3, site.timezone)
      .Bind(4, site.cell_size)
      .Bind(5, site.slot_minutes)
      .Bind(6, clock_.Now())
      .Run();
}

std::optional<maps::Site> SiteRepository::Find(const std::string& id) {
  Statement s =
      db_.Prepare("SELECT id, name, timezone, cell_size, slot_minutes FROM sites WHERE id = ?");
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
  Statement s =
      db_.Prepare("SELECT id, name, timezone, cell_size, slot_minutes FROM sites ORDER BY id");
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
