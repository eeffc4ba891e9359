#include "missionlog/mission_files.h"

#include <fstream>
#include <map>
#include <sstream>

#include "common/errors.h"
#include "common/input_files.h"
#include "missionlog/csv_table.h"

namespace cleanmap::missionlog {

std::vector<maps::Track> ReadTracksCsv(const std::string& path) {
  const CsvTable csv = CsvTable::ReadFile(path);
  const size_t id = csv.Column("track_id"), t = csv.Column("t"), x = csv.Column("x"),
               y = csv.Column("y");
  std::map<std::string, size_t> index;
  std::vector<maps::Track> tracks;
  for (size_t r = 0; r < csv.row_count(); ++r) {
    const std::string& track_id = csv.Field(r, id);
    if (track_id.empty() || track_id.size() > 128)
      csv.Fail(r, id, "track id must be 1..128 characters");
    auto [it, inserted] = index.try_emplace(track_id, tracks.size());
    if (inserted) tracks.push_back({track_id, {}});
    tracks[it->second].points.push_back({csv.Instant(r, t), csv.Number(r, x), csv.Number(r, y)});
  }
  return tracks;
}

std::vector<maps::Pose> ReadPosesCsv(const std::string& path) {
  const CsvTable csv = CsvTable::ReadFile(path);
  const size_t t = csv.Column("t"), x = csv.Column("x"), y = csv.Column("y"),
               yaw = csv.Column("yaw");
  std::vector<maps::Pose> poses;
  poses.reserve(csv.row_count());
  for (size_t r = 0; r < csv.row_count(); ++r) {
    poses.push_back({csv.Instant(r, t), csv.Number(r, x), csv.Number(r, y), csv.Number(r, yaw)});
  }
  return poses;
}

std::vector<maps::DirtObservation> ReadDirtCsv(const std::string& path) {
  const CsvTable csv = CsvTable::ReadFile(path);
  const size_t t = csv.Column("t"), x = csv.Column("x"), y = csv.Column("y"),
               score = csv.Column("score"), dirty = csv.Column("dirty");
  const std::optional<size_t> samples = csv.FindColumn("samples");  // 1 vote each without it
  std::vector<maps::DirtObservation> observations;
  observations.reserve(csv.row_count());
  for (size_t r = 0; r < csv.row_count(); ++r) {
    observations.push_back({csv.Instant(r, t), csv.Number(r, x), csv.Number(r, y),
                            csv.Number(r, score), csv.Flag(r, dirty),
                            samples ? csv.Count(r, *samples) : 1});
  }
  return observations;
}

std::vector<maps::Track> ReadObsmat(const std::string& path, double start_t,
                                    double seconds_per_frame) {
  RequireInputFile(path, kMaxTableFileBytes);
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot open file");
  std::map<long, size_t> index;
  std::vector<maps::Track> tracks;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream fields(line);
    double v[8];
    int n = 0;
    while (n < 8 && fields >> v[n]) ++n;
    if (n == 0 && fields.eof()) continue;  // blank line
    if (n != 8) {
      throw InvalidInput(path + ":" + std::to_string(line_number) +
                         ": expected 8 numbers (frame ped_id x z y vx vz vy)");
    }
    const long ped = static_cast<long>(v[1]);
    auto [it, inserted] = index.try_emplace(ped, tracks.size());
    if (inserted) tracks.push_back({"ped" + std::to_string(ped), {}});
    tracks[it->second].points.push_back({start_t + v[0] * seconds_per_frame, v[2], v[4]});
  }
  return tracks;
}

}  // namespace cleanmap::missionlog
