#include "missionlog/mission_log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/errors.h"
#include "common/time_format.h"
#include "missionlog/csv_table.h"
#include "perception/laser/scan_csv.h"

namespace cleanmap::missionlog {
namespace {

using nlohmann::json;

json MountToJson(const geometry::Extrinsics& e) {
  return {{"x", e.translation.x()}, {"y", e.translation.y()}, {"z", e.translation.z()},
          {"roll", e.roll},         {"pitch", e.pitch},       {"yaw", e.yaw}};
}

double Number(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number() ||
      !std::isfinite(j[key].get<double>())) {
    throw InvalidInput(where + "." + key + " must be a finite number");
  }
  return j[key].get<double>();
}

geometry::Extrinsics MountFromJson(const json& j, const std::string& where) {
  geometry::Extrinsics e;
  e.translation = {Number(j, "x", where), Number(j, "y", where), Number(j, "z", where)};
  e.roll = Number(j, "roll", where);
  e.pitch = Number(j, "pitch", where);
  e.yaw = Number(j, "yaw", where);
  return e;
}

std::string Text(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) {
    throw InvalidInput(where + "." + key + " must be a string");
  }
  return j[key].get<std::string>();
}

// An optional string member; a member of another type is an error, not a json exception.
std::string OptionalText(const json& j, const char* key, const std::string& fallback,
                         const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_string()) throw InvalidInput(where + "." + key + " must be a string");
  return j[key].get<std::string>();
}

// j[key] for an object, or null: the member accessors above then name what is missing.
const json& Member(const json& j, const char* key) {
  static const json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

double Instant(const json& j, const char* key, const std::string& where) {
  const auto t = ParseRfc3339(Text(j, key, where));
  if (!t) throw InvalidInput(where + "." + key + " must be an RFC 3339 time");
  return *t;
}

}  // namespace

std::string MissionInfoJson(const MissionLogInfo& i) {
  json j = {{"format", "cleanmap-mission-log"},
            {"version", 1},
            {"site",
             {{"id", i.site.id},
              {"name", i.site.name},
              {"timezone", i.site.timezone},
              {"cell_size", i.site.cell_size},
              {"slot_minutes", i.site.slot_minutes}}},
            {"mission",
             {{"id", i.mission_id},
              {"robot", i.robot},
              {"start", FormatRfc3339(i.start_t)},
              {"end", FormatRfc3339(i.end_t)}}},
            {"lidar", {{"mount", MountToJson(i.lidar_mount)}}},
            {"floor_camera",
             {{"mount", MountToJson(i.floor_mount)},
              {"intrinsics",
               {{"fx", i.floor_intrinsics.fx},
                {"fy", i.floor_intrinsics.fy},
                {"cx", i.floor_intrinsics.cx},
                {"cy", i.floor_intrinsics.cy}}}}}};
  if (i.laser_mount) j["laser2d"] = {{"mount", MountToJson(*i.laser_mount)}};
  if (i.rgbd_mount) {
    const auto& k = i.rgbd_intrinsics;
    j["forward_camera"] = {
        {"mount", MountToJson(*i.rgbd_mount)},
        {"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}}};
  }
  if (i.site.opening_hours) {
    j["site"]["opening_hours"] = maps::FormatWeeklyHours(*i.site.opening_hours);
  }
  for (const maps::Zone& z : i.zones) {
    json polygon = json::array();
    for (const auto& p : z.polygon) polygon.push_back({p.x, p.y});
    j["site"]["zones"].push_back({{"name", z.name}, {"polygon", polygon}});
  }
  return j.dump(2) + "\n";
}

void WriteMissionInfo(const std::filesystem::path& dir, const MissionLogInfo& i) {
  std::ofstream out(dir / "mission.json");
  out << MissionInfoJson(i);
  if (!out) throw InvalidInput((dir / "mission.json").string() + ": cannot write");
}

namespace {

json ParseInfoJson(const std::string& text, const std::string& where) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InvalidInput(where + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != "cleanmap-mission-log") {
    throw InvalidInput(where + ": \"format\" must be \"cleanmap-mission-log\"");
  }
  if (!j.contains("version") || j["version"] != 1) {
    throw InvalidInput(where + ": unsupported version (this reader reads version 1)");
  }
  return j;
}

maps::Site SiteFromJson(const json& site, const std::string& where) {
  maps::Site s;
  s.id = Text(site, "id", where);
  s.name = OptionalText(site, "name", s.id, where);
  s.timezone = Text(site, "timezone", where);
  s.cell_size = Number(site, "cell_size", where);
  const double slot_minutes = Number(site, "slot_minutes", where);
  // Range-checked before the conversion; the site's own validation follows on import.
  if (!(slot_minutes >= 1 && slot_minutes <= 1440) || slot_minutes != std::floor(slot_minutes)) {
    throw InvalidInput(where + ".slot_minutes must be a whole number of minutes, 1..1440");
  }
  s.slot_minutes = static_cast<int>(slot_minutes);
  if (site.contains("opening_hours") && !site["opening_hours"].is_null()) {
    const json& hours = site["opening_hours"];
    if (!hours.is_array() || !std::all_of(hours.begin(), hours.end(),
                                          [](const json& line) { return line.is_string(); })) {
      throw InvalidInput(where + ".opening_hours must be a list of lines like \"mon 08:00-20:00\"");
    }
    try {
      s.opening_hours = maps::ParseWeeklyHours(hours.get<std::vector<std::string>>());
    } catch (const InvalidInput& e) {
      throw InvalidInput(where + ".opening_hours: " + e.what());
    }
  }
  return s;
}

// [{name, polygon: [[x, y], ...]}, ...], or null for none; the store validates each zone.
std::vector<maps::Zone> ZonesFromJson(const json& zones, const std::string& where) {
  std::vector<maps::Zone> out;
  if (zones.is_null()) return out;
  if (!zones.is_array()) throw InvalidInput(where + " must be an array");
  for (size_t k = 0; k < zones.size(); ++k) {
    const std::string at = where + "[" + std::to_string(k) + "]";
    maps::Zone z{Text(zones[k], "name", at), {}};
    const json& polygon = Member(zones[k], "polygon");
    if (!polygon.is_array()) throw InvalidInput(at + ".polygon must be an array of [x, y]");
    for (const json& p : polygon) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        throw InvalidInput(at + ".polygon must be an array of [x, y]");
      }
      z.polygon.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    out.push_back(std::move(z));
  }
  return out;
}

}  // namespace

// mission.json: the site, the mission and the sensors' mounts.
MissionLogInfo ParseMissionInfo(const std::string& text, const std::string& where) {
  const json j = ParseInfoJson(text, where);
  MissionLogInfo i;
  i.site = SiteFromJson(Member(j, "site"), where + ": site");
  i.zones = ZonesFromJson(Member(Member(j, "site"), "zones"), where + ": site.zones");
  const json& mission = Member(j, "mission");
  i.mission_id = Text(mission, "id", where + ": mission");
  i.robot = OptionalText(mission, "robot", "", where + ": mission");
  i.start_t = Instant(mission, "start", where + ": mission");
  i.end_t = Instant(mission, "end", where + ": mission");
  i.lidar_mount = MountFromJson(Member(Member(j, "lidar"), "mount"), where + ": lidar.mount");
  const json& camera = Member(j, "floor_camera");
  i.floor_mount = MountFromJson(Member(camera, "mount"), where + ": floor_camera.mount");
  const json& k = Member(camera, "intrinsics");
  const std::string intrinsics = where + ": floor_camera.intrinsics";
  i.floor_intrinsics = {Number(k, "fx", intrinsics), Number(k, "fy", intrinsics),
                        Number(k, "cx", intrinsics), Number(k, "cy", intrinsics)};
  if (j.contains("laser2d")) {
    i.laser_mount = MountFromJson(Member(j["laser2d"], "mount"), where + ": laser2d.mount");
  }
  if (j.contains("forward_camera")) {
    const json& forward = j["forward_camera"];
    i.rgbd_mount = MountFromJson(Member(forward, "mount"), where + ": forward_camera.mount");
    const json& fk = Member(forward, "intrinsics");
    const std::string at = where + ": forward_camera.intrinsics";
    i.rgbd_intrinsics = {Number(fk, "fx", at), Number(fk, "fy", at), Number(fk, "cx", at),
                         Number(fk, "cy", at)};
  }
  return i;
}

namespace {

MissionLogInfo ReadInfo(const std::filesystem::path& info_path) {
  std::ifstream in(info_path);
  if (!in) throw InvalidInput(info_path.string() + ": cannot read (not a mission log?)");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return ParseMissionInfo(text, info_path.string());
}

// poses.csv, and the lidar and floor-camera frame indexes where the log has them.
void ReadIndexes(const std::filesystem::path& dir, MissionLog* log) {
  const CsvTable poses = CsvTable::ReadFile((dir / "poses.csv").string());
  const size_t pt = poses.Column("t"), px = poses.Column("x"), py = poses.Column("y"),
               pyaw = poses.Column("yaw");
  for (size_t r = 0; r < poses.row_count(); ++r) {
    log->poses.push_back(
        {poses.Instant(r, pt), poses.Number(r, px), poses.Number(r, py), poses.Number(r, pyaw)});
  }
  if (std::filesystem::exists(dir / "lidar" / "index.csv")) {
    const CsvTable lidar = CsvTable::ReadFile((dir / "lidar" / "index.csv").string());
    const size_t lt = lidar.Column("t"), lf = lidar.Column("file");
    for (size_t r = 0; r < lidar.row_count(); ++r) {
      log->lidar.push_back({lidar.Instant(r, lt), lidar.Field(r, lf)});
    }
  }
  if (std::filesystem::exists(dir / "floor" / "index.csv")) {
    const CsvTable floor = CsvTable::ReadFile((dir / "floor" / "index.csv").string());
    const size_t ft = floor.Column("t"), fc = floor.Column("color"), fd = floor.Column("depth");
    for (size_t r = 0; r < floor.row_count(); ++r) {
      log->floor.push_back({floor.Instant(r, ft), floor.Field(r, fc), floor.Field(r, fd)});
    }
  }
  if (std::filesystem::exists(dir / "rgbd" / "index.csv")) {
    const CsvTable rgbd = CsvTable::ReadFile((dir / "rgbd" / "index.csv").string());
    const size_t rt = rgbd.Column("t"), rd = rgbd.Column("depth");
    for (size_t r = 0; r < rgbd.row_count(); ++r) {
      log->rgbd.push_back({rgbd.Instant(r, rt), rgbd.Field(r, rd)});
    }
  }
}

// Only each scan row's time and file offset: the scans themselves are read when replayed.
std::vector<Scan2dRef> IndexScans(const std::filesystem::path& path) {
  std::vector<Scan2dRef> scans;
  std::ifstream in(path);
  std::string line;
  size_t number = 0;
  while (true) {
    const std::streamoff offset = in.tellg();
    if (!std::getline(in, line)) break;
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const size_t c1 = line.find(','), c2 = line.find(',', c1 + 1);
    int64_t sec = 0, nsec = 0;
    const char* b = line.data();
    if (c1 == std::string::npos || c2 == std::string::npos ||
        std::from_chars(b, b + c1, sec).ptr != b + c1 ||
        std::from_chars(b + c1 + 1, b + c2, nsec).ptr != b + c2) {
      throw InvalidInput(path.string() + " line " + std::to_string(number) +
                         ": a row starts with stamp_sec,stamp_nsec");
    }
    scans.push_back({static_cast<double>(sec) + static_cast<double>(nsec) * 1e-9, offset});
  }
  return scans;
}

}  // namespace

MissionLog ReadMissionLog(const std::filesystem::path& dir) {
  MissionLog log;
  log.dir = dir;
  log.info = ReadInfo(dir / "mission.json");
  ReadIndexes(dir, &log);
  if (std::filesystem::exists(dir / "scan2d.csv")) {
    if (!log.info.laser_mount) {
      throw InvalidInput((dir / "mission.json").string() + ": scan2d.csv needs laser2d.mount");
    }
    log.scans = IndexScans(dir / "scan2d.csv");
  }
  if (!log.rgbd.empty() && !log.info.rgbd_mount) {
    throw InvalidInput((dir / "mission.json").string() +
                       ": rgbd/index.csv needs forward_camera (mount and intrinsics)");
  }
  return log;
}

Scan2dReader::Scan2dReader(const MissionLog& log)
    : in_(log.dir / "scan2d.csv"), path_((log.dir / "scan2d.csv").string()) {}

perception::LaserScan Scan2dReader::Read(const Scan2dRef& ref) {
  in_.clear();
  in_.seekg(ref.offset);
  std::string line;
  if (!std::getline(in_, line)) throw InvalidInput(path_ + ": cannot read the scan row");
  std::istringstream row(line);
  auto scans = perception::ReadScanCsv(row, false);
  if (scans.size() != 1) throw InvalidInput(path_ + ": not a scan row");
  return std::move(scans[0].scan);
}

std::string FramePath(const MissionLog& log, const std::string& folder, const std::string& file) {
  const std::filesystem::path name(file);
  const bool plain = !name.empty() && name.is_relative() &&
                     std::none_of(name.begin(), name.end(),
                                  [](const auto& part) { return part == ".." || part == "."; });
  const std::filesystem::path path = log.dir / folder / name;
  std::error_code error;
  const auto root = std::filesystem::canonical(log.dir, error);
  const auto resolved = std::filesystem::weakly_canonical(path, error);
  const auto inside = std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
  if (!plain || error || inside.first != root.end()) {
    throw InvalidInput(folder +
                       "/index.csv names a file outside the mission log: " + file.substr(0, 200));
  }
  return path.string();
}

}  // namespace cleanmap::missionlog
