#include "server/site_commands.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "api/heatmap_png.h"
#include "common/errors.h"
#include "maps/time_slots.h"
#include "mapstore/map_store.h"
#include "missionlog/mission_files.h"
#include "server/data_paths.h"
#include "server/demo_data.h"
#include "server/store_options.h"

namespace cleanmap::server {
namespace {

using mapstore::MapStore;

int SiteCreate(const CommandLine& cl, std::ostream& out) {
  maps::Site site;
  site.id = cl.Required("--id");
  site.timezone = cl.Required("--timezone");
  site.name = cl.Optional("--name").value_or(site.id);
  site.slot_minutes = cl.Integer("--slot-minutes", site.slot_minutes);
  site.cell_size = cl.Number("--cell-size", site.cell_size);
  if (const auto hours = cl.Optional("--opening-hours")) {
    std::vector<std::string> lines;
    std::stringstream text(*hours);
    for (std::string line; std::getline(text, line, ';');) {
      const size_t from = line.find_first_not_of(' '), to = line.find_last_not_of(' ');
      lines.push_back(from == std::string::npos ? "" : line.substr(from, to - from + 1));
    }
    site.opening_hours = maps::ParseWeeklyHours(lines);
  }
  MapStore store(StoreConfig(cl, StoreAccess::kCreate));
  store.CreateSite(site);
  out << "created site " << site.id << " (" << site.timezone << ", " << site.slot_minutes
      << "-minute slots, " << site.cell_size << " m cells)\n";
  return 0;
}

int SiteList(const CommandLine& cl, std::ostream& out) {
  MapStore store(StoreConfig(cl, StoreAccess::kRead));
  out << "id,name,timezone,cell_size,slot_minutes\n";
  for (const auto& s : store.ListSites()) {
    out << s.id << "," << s.name << "," << s.timezone << "," << s.cell_size << "," << s.slot_minutes
        << "\n";
  }
  return 0;
}

int Import(const CommandLine& cl, std::ostream& out) {
  maps::MissionData data;
  data.mission.site_id = cl.Required("--site");
  data.mission.id = cl.Required("--mission");
  data.mission.robot = cl.Optional("--robot").value_or("");
  // Parse everything first: a bad row anywhere stores nothing.
  data.tracks = missionlog::ReadTracksCsv(cl.Required("--tracks"));
  if (const auto poses = cl.Optional("--poses")) data.poses = missionlog::ReadPosesCsv(*poses);
  if (const auto dirt = cl.Optional("--dirt")) data.dirt = missionlog::ReadDirtCsv(*dirt);
  MapStore store(StoreConfig(cl, StoreAccess::kUpdate));
  store.ImportMission(data);
  size_t points = 0;
  for (const auto& t : data.tracks) points += t.points.size();
  out << "imported mission " << data.mission.id << " into site " << data.mission.site_id << ": "
      << data.tracks.size() << " tracks, " << points << " track points, " << data.poses.size()
      << " poses, " << data.dirt.size() << " dirt observations\n";
  return 0;
}

struct LayerRequest {
  maps::Site site;
  maps::LayerName layer;
  mapstore::LayerSelector selector;
  std::string slot_label;
};

LayerRequest ParseLayerRequest(const CommandLine& cl, MapStore& store) {
  LayerRequest r;
  r.site = store.GetSite(cl.Required("--site"));
  const std::string layer = cl.Required("--layer");
  const auto name = maps::ParseLayerName(layer);
  if (!name) throw InvalidInput("unknown layer '" + layer + "'");
  r.layer = *name;
  const auto slot = cl.Optional("--slot");
  const auto mission = cl.Optional("--mission");
  if (slot.has_value() == mission.has_value()) {
    throw InvalidInput("give exactly one of --slot or --mission");
  }
  if (slot) {
    const maps::SlotScheme scheme(r.site.timezone, r.site.slot_minutes);
    const auto index = scheme.ParseLabel(*slot);
    if (!index) {
      throw InvalidInput("unknown slot '" + *slot + "' (expected e.g. " + scheme.Label(0) + ")");
    }
    r.selector = mapstore::LayerSelector::Slot(*index);
    r.slot_label = *slot;
  } else {
    r.selector = mapstore::LayerSelector::Mission(*mission);
  }
  return r;
}

int Layer(const CommandLine& cl, std::ostream& out) {
  const std::string format = cl.Optional("--format").value_or("csv");
  if (format != "csv" && format != "json") throw InvalidInput("--format must be csv or json");
  MapStore store(StoreConfig(cl, StoreAccess::kRead));
  const LayerRequest r = ParseLayerRequest(cl, store);
  const maps::TiledLayer values = store.QueryLayer(r.site.id, r.layer, r.selector);
  const geometry::GridGeometry geometry(r.site.cell_size);
  // Rows in a stable order: by cell row (y), then column (x).
  std::map<std::pair<int32_t, int32_t>, double> cells;
  for (const auto& [t, tile] : values.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (std::isnan(tile[k])) continue;
      const geometry::CellIndex c = geometry::GridGeometry::CellAt(t, k);
      cells[{c.j, c.i}] = tile[k];
    }
  }
  if (format == "csv") {
    out << "x,y,value\n";
    out.precision(10);
    for (const auto& [ji, v] : cells) {
      const geometry::Position p = geometry.CellCentre({ji.second, ji.first});
      out << p.x << "," << p.y << "," << v << "\n";
    }
  } else {
    nlohmann::json j;
    j["site"] = r.site.id;
    j["layer"] = std::string(ToString(r.layer));
    if (r.selector.slot()) j["slot"] = r.slot_label;
    if (const auto* mission = r.selector.mission_id()) j["mission"] = *mission;
    j["cell_size"] = r.site.cell_size;
    j["frame"] = "map";
    j["cells"] = nlohmann::json::array();
    for (const auto& [ji, v] : cells) {
      const geometry::Position p = geometry.CellCentre({ji.second, ji.first});
      j["cells"].push_back({{"x", p.x}, {"y", p.y}, {"value", v}});
    }
    out << j.dump() << "\n";
  }
  return 0;
}

int Heatmap(const CommandLine& cl, std::ostream& out) {
  const std::string path = cl.Required("--out");
  MapStore store(StoreConfig(cl, StoreAccess::kRead));
  const LayerRequest r = ParseLayerRequest(cl, store);
  api::HeatmapOptions options;
  options.scale = cl.Integer("--scale", 1);
  if (cl.Optional("--min")) options.value_min = cl.Number("--min", 0);
  if (cl.Optional("--max")) options.value_max = cl.Number("--max", 0);
  const geometry::GridGeometry geometry(r.site.cell_size);
  const api::Heatmap map =
      api::RenderHeatmap(store.QueryLayer(r.site.id, r.layer, r.selector), geometry, options);
  std::ofstream file(path, std::ios::binary);
  file.write(map.png.data(), static_cast<std::streamsize>(map.png.size()));
  if (!file) throw InvalidInput(path + ": cannot write file");
  const geometry::Position origin = geometry.CellOrigin(map.min_cell);
  out << "wrote " << path << ": " << map.width_cells << "x" << map.height_cells << " cells, "
      << map.known_cells << " known, origin (" << origin.x << ", " << origin.y << ") m, values "
      << map.value_min << ".." << map.value_max << "\n";
  return 0;
}

int Demo(const CommandLine& cl, std::ostream& out) {
  DemoConfig config;
  config.site_id = cl.Optional("--site").value_or(config.site_id);
  config.obsmat_path = cl.Optional("--obsmat").value_or(ShippedPath("data/demo/zara01_obsmat.txt"));
  MapStore store(StoreConfig(cl, StoreAccess::kCreate));
  const DemoSummary s = SeedDemo(store, config);
  out << "seeded site " << config.site_id << ": " << s.missions << " missions, " << s.track_points
      << " track points, " << s.dirt_observations << " dirt observations\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> SiteCommands() {
  const OptionSpec db = RequiredOption("--db", "the map store (SQLite file)");
  const OptionSpec site = RequiredOption("--site", "site id");
  const OptionSpec layer = RequiredOption(
      "--layer",
      "passes, person_seconds, observed_seconds, presence, dirt, dirt_observed, dirt_dirty or "
      "dirt_score (per mission only)");
  const OptionSpec slot = Option(
      "--slot", "a time slot in site local time: mon-00 ... sun-23 (mon-00:30 for shorter slots)");
  const OptionSpec mission = Option("--mission", "one mission's layer (instead of --slot)");
  return {
      {"site create",
       "Create a site: its time zone, time slot length and grid cell size",
       {db, RequiredOption("--id", "site id (letters, digits, '.', '_', '-')"),
        RequiredOption("--timezone", "IANA time zone, e.g. Europe/Rome"),
        Option("--name", "display name (default: the id)"),
        Option("--slot-minutes", "time slot length, a divisor of 60 (default 60)"),
        Option("--cell-size", "grid cell size in metres (default 0.2)"),
        Option("--opening-hours",
               "when it is open, e.g. \"mon-sat 08:00-21:00; sun 09:00-13:00\" (days left out "
               "are closed)")},
       "",
       SiteCreate},
      {"site list", "List the sites as CSV", {db}, "", SiteList},
      {"import",
       "Import one mission's tracks (and poses, dirt) from CSV files",
       {db, site, RequiredOption("--mission", "mission id"), Option("--robot", "robot name"),
        RequiredOption("--tracks", "TRACKS.csv: track_id,t,x,y in the map frame"),
        Option("--poses", "POSES.csv: t,x,y,yaw (what the robot saw)"),
        Option("--dirt", "DIRT.csv: t,x,y,dirty"),
        Option("--footprint-radius", "how far around a person a cell counts as occupied, m")},
       "",
       Import},
      {"layer",
       "Print one layer of a slot or a mission as CSV or JSON (map frame, metres)",
       {db, site, layer, slot, mission, Option("--format", "csv (default) or json")},
       "",
       Layer},
      {"heatmap",
       "Render one layer of a slot or a mission as a PNG heatmap",
       {db, site, layer, slot, mission, RequiredOption("--out", "FILE.png"),
        Option("--scale", "pixels per cell (default 1)"), Option("--min", "value drawn coldest"),
        Option("--max", "value drawn hottest")},
       "",
       Heatmap},
      {"demo",
       "Seed a demo site from a pedestrian trajectory file",
       {db, Option("--site", "site id (default demo)"),
        Option("--obsmat", "ETH/UCY obsmat trajectory file")},
       "",
       Demo},
  };
}

}  // namespace cleanmap::server
