#include "sim/people_eval.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "geometry/grid_geometry.h"
#include "maps/mission_contribution.h"
#include "missionlog/csv_table.h"
#include "sim/ray_cast.h"

namespace cleanmap::sim {
namespace {

// The walls and shelves as footprints: the sight test is planar, so each box spans z in [-1, 1]
// and sight lines run at z = 0. Structure lower than the lidar (an airport's benches) hides
// nobody from it: the lidar sees the body above it, so it is left out.
std::vector<WorldBox> Walls(const missionlog::MissionLog& log) {
  const auto walls = missionlog::CsvTable::ReadFile((log.dir / "truth" / "walls.csv").string());
  const double lidar_height = log.info.lidar_mount.translation.z();
  std::vector<WorldBox> boxes;
  for (size_t r = 0; r < walls.row_count(); ++r) {
    if (walls.Number(r, 4) < lidar_height) continue;
    boxes.push_back({Eigen::Vector3d(walls.Number(r, 0), walls.Number(r, 1), -1.0),
                     Eigen::Vector3d(walls.Number(r, 2), walls.Number(r, 3), 1.0)});
  }
  return boxes;
}

struct SplitPeople {
  std::vector<maps::Track> visible;   // pieces, id "person#piece"
  std::vector<maps::Track> everyone;  // whole trajectories, by person id
};

bool InSight(const geometry::Pose2D& robot, double x, double y, const std::vector<WorldBox>& boxes,
             double range) {
  if (!(std::hypot(x - robot.x, y - robot.y) < range)) return false;
  const Eigen::Vector3d from(robot.x, robot.y, 0.0), to(x - robot.x, y - robot.y, 0.0);
  return std::none_of(boxes.begin(), boxes.end(), [&](const WorldBox& b) {
    const auto hit = RayBox(from, to, b);
    return hit && *hit <= 1.0;
  });
}

SplitPeople SplitTruth(const missionlog::MissionLog& log, const std::vector<WorldBox>& boxes,
                       double sight_range_m) {
  const auto people = missionlog::CsvTable::ReadFile((log.dir / "truth" / "people.csv").string());
  SplitPeople split;
  std::map<std::string, std::vector<maps::Track>> pieces;
  std::map<std::string, std::vector<maps::TrackPoint>> everyone;
  std::map<std::string, double> last_visible;
  for (size_t r = 0; r < people.row_count(); ++r) {
    const std::string id = people.Field(r, 0);
    const double t = people.Number(r, 1), x = people.Number(r, 2), y = people.Number(r, 3);
    const geometry::Pose2D robot = geometry::PoseAt(log.poses, t);
    const bool visible = InSight(robot, x, y, boxes, sight_range_m);
    auto& whole = everyone[id];
    whole.push_back({t, x, y});
    if (!visible) continue;
    auto& list = pieces[id];
    if (list.empty() || t - last_visible[id] > 1.0) {
      list.push_back({id + "#" + std::to_string(list.size()), {}});
    }
    list.back().points.push_back({t, x, y});
    last_visible[id] = t;
  }
  for (auto& [id, list] : pieces) {
    for (auto& piece : list) {
      if (piece.points.size() >= 2) split.visible.push_back(std::move(piece));
    }
  }
  for (auto& [id, points] : everyone) {
    std::sort(points.begin(), points.end(),
              [](const maps::TrackPoint& a, const maps::TrackPoint& b) { return a.t < b.t; });
    split.everyone.push_back({id, std::move(points)});
  }
  return split;
}

// Person-seconds per block of `block_m`, unobserved cells counting 0.
std::map<std::pair<int64_t, int64_t>, double> Blocks(const maps::TiledLayer& layer,
                                                     double cell_size, double block_m) {
  const geometry::GridGeometry grid(cell_size);
  std::map<std::pair<int64_t, int64_t>, double> blocks;
  for (const auto& [index, tile] : layer.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (!(tile[k] > 0)) continue;  // NaN (unknown) and 0 add nothing
      const geometry::Position c = grid.CellCentre(geometry::GridGeometry::CellAt(index, k));
      blocks[{static_cast<int64_t>(std::floor(c.x / block_m)),
              static_cast<int64_t>(std::floor(c.y / block_m))}] += tile[k];
    }
  }
  return blocks;
}

void ScoreBlocks(const maps::TiledLayer& replayed, const maps::TiledLayer& truth, double cell_size,
                 double block_m, PeopleEval* e) {
  const auto r = Blocks(replayed, cell_size, block_m);
  const auto v = Blocks(truth, cell_size, block_m);
  for (const auto& [block, seconds] : r) {
    e->replayed_person_seconds += seconds;
    e->replayed_sq += seconds * seconds;
    const auto it = v.find(block);
    if (it == v.end()) continue;
    e->replayed_in_true_blocks += seconds;
    e->dot += seconds * it->second;
  }
  for (const auto& [block, seconds] : v) {
    e->visible_person_seconds += seconds;
    e->visible_sq += seconds * seconds;
  }
}

// Each track's position at time t, where its points around t are at most max_gap apart.
std::vector<perception::MotObject> TracksAt(std::span<const maps::Track> tracks, double t,
                                            double max_gap) {
  std::vector<perception::MotObject> out;
  for (size_t k = 0; k < tracks.size(); ++k) {
    const auto& p = tracks[k].points;
    const auto it = std::lower_bound(p.begin(), p.end(), t,
                                     [](const maps::TrackPoint& a, double v) { return a.t < v; });
    if (it == p.end()) continue;
    if (it->t == t) {
      out.push_back({static_cast<int>(k), it->x, it->y});
      continue;
    }
    if (it == p.begin() || it->t - (it - 1)->t > max_gap) continue;
    const auto& a = *(it - 1);
    const double f = (t - a.t) / (it->t - a.t);
    out.push_back({static_cast<int>(k), a.x + f * (it->x - a.x), a.y + f * (it->y - a.y)});
  }
  return out;
}

// Whether another person stands across the robot's line of sight to `o`, in front of them: close
// enough to the line to cover its middle (a body's half width), so the lidar sees little of `o`.
bool BehindSomeone(const geometry::Pose2D& robot, const perception::MotObject& o,
                   std::span<const perception::MotObject> people) {
  constexpr double kHalfWidth = 0.2;
  const Eigen::Vector2d from(robot.x, robot.y);
  const Eigen::Vector2d sight = Eigen::Vector2d(o.x, o.y) - from;
  const double range = sight.norm();
  if (range < 1e-6) return false;
  const Eigen::Vector2d along = sight / range;
  return std::any_of(people.begin(), people.end(), [&](const perception::MotObject& q) {
    if (q.id == o.id) return false;
    const Eigen::Vector2d d = Eigen::Vector2d(q.x, q.y) - from;
    const double ahead = d.dot(along);
    return ahead > 0.0 && ahead < range - 2 * kHalfWidth &&
           std::abs(d.x() * along.y() - d.y() * along.x()) < kHalfWidth;
  });
}

void CountBehindPeople(const geometry::Pose2D& robot,
                       std::span<const perception::MotObject> visible,
                       std::span<const perception::MotObject> hidden, PeopleEval* e) {
  for (const auto& o : visible) {
    ++e->sightings;
    e->sightings_behind_people +=
        BehindSomeone(robot, o, visible) || BehindSomeone(robot, o, hidden);
  }
}

// Frames every `kFrameSeconds` of the mission, both sides interpolated to them (the simulator
// samples each person at its own times). A track on a person the robot could not see is neither
// right nor wrong: it is left out of the frame, as MOT benchmarks do with "don't care" regions,
// and a track that was only ever on such people (the lidar sees farther than the sight range)
// is counted apart from the tracks per person.
constexpr double kFrameSeconds = 0.5;

void ScoreTracks(const missionlog::MissionLog& log, const std::vector<WorldBox>& boxes,
                 const SplitPeople& truth, std::span<const maps::Track> tracks,
                 const PeopleEvalConfig& config, PeopleEval* e) {
  std::map<int, double> last_seen;  // by person, when last in sight
  std::set<int> scored_tracks;      // tracks in some frame: not only ever on hidden people
  perception::MotFrames truth_frames, track_frames;
  for (double t = log.info.start_t; t <= log.info.end_t; t += kFrameSeconds) {
    const geometry::Pose2D robot = geometry::PoseAt(log.poses, t);
    std::vector<perception::MotObject> visible, hidden;
    for (const auto& o : TracksAt(truth.everyone, t, config.max_track_gap_s)) {
      (InSight(robot, o.x, o.y, boxes, config.sight_range_m) ? visible : hidden).push_back(o);
    }
    std::vector<perception::MotObject> hypotheses = TracksAt(tracks, t, config.max_track_gap_s);
    std::erase_if(hypotheses, [&](const perception::MotObject& h) {
      return std::any_of(hidden.begin(), hidden.end(), [&](const perception::MotObject& p) {
        return std::hypot(h.x - p.x, h.y - p.y) <= config.match_m;
      });
    });
    for (const auto& h : hypotheses) scored_tracks.insert(h.id);
    if (visible.empty() && hypotheses.empty()) continue;
    CountBehindPeople(robot, visible, hidden, e);
    for (const auto& o : visible) {
      const auto [it, first] = last_seen.try_emplace(o.id, t);
      if (first || t - it->second > config.encounter_gap_s) ++e->encounters;
      it->second = t;
    }
    truth_frames[t] = std::move(visible);
    track_frames[t] = std::move(hypotheses);
  }
  e->people_in_sight = static_cast<int>(last_seen.size());
  e->tracks = static_cast<int>(scored_tracks.size());
  e->tracks_out_of_sight = static_cast<int>(tracks.size() - scored_tracks.size());
  e->mot = perception::ScoreClearMot(truth_frames, track_frames, config.match_m);
  e->identity = perception::ScoreIdentities(truth_frames, track_frames, config.match_m);
}

}  // namespace

double PeopleEval::ratio() const {
  return visible_person_seconds > 0 ? replayed_person_seconds / visible_person_seconds : 0.0;
}
double PeopleEval::cosine() const {
  return replayed_sq > 0 && visible_sq > 0 ? dot / std::sqrt(replayed_sq * visible_sq) : 0.0;
}
double PeopleEval::precision() const {
  return replayed_person_seconds > 0 ? replayed_in_true_blocks / replayed_person_seconds : 0.0;
}
double PeopleEval::tracks_per_person() const {
  return people_in_sight > 0 ? static_cast<double>(tracks) / people_in_sight : 0.0;
}

double PeopleEval::behind_people_share() const {
  return sightings > 0 ? static_cast<double>(sightings_behind_people) / sightings : 0.0;
}

double PeopleEval::tracks_per_encounter() const {
  return encounters > 0 ? static_cast<double>(tracks) / encounters : 0.0;
}

void PeopleEval::Add(const PeopleEval& o) {
  replayed_person_seconds += o.replayed_person_seconds;
  visible_person_seconds += o.visible_person_seconds;
  replayed_in_true_blocks += o.replayed_in_true_blocks;
  dot += o.dot, replayed_sq += o.replayed_sq, visible_sq += o.visible_sq;
  people_in_sight += o.people_in_sight;
  encounters += o.encounters;
  tracks += o.tracks;
  tracks_out_of_sight += o.tracks_out_of_sight;
  sightings += o.sightings;
  sightings_behind_people += o.sightings_behind_people;
  mot.frames += o.mot.frames;
  mot.ground_truth += o.mot.ground_truth;
  mot.matches += o.mot.matches;
  mot.misses += o.mot.misses;
  mot.false_positives += o.mot.false_positives;
  mot.identity_switches += o.mot.identity_switches;
  mot.total_distance += o.mot.total_distance;
  identity.idtp += o.identity.idtp;
  identity.idfn += o.identity.idfn;
  identity.idfp += o.identity.idfp;
}

maps::TiledLayer PersonSecondsOf(const missionlog::MissionLog& log,
                                 std::span<const maps::Track> tracks,
                                 const maps::HumanLayerConfig& human) {
  maps::MissionRecord record;
  record.site = &log.info.site;
  record.start_t = log.info.start_t;
  record.end_t = log.info.end_t;
  record.poses = log.poses;
  for (const auto& t : tracks) record.tracks.push_back(t.points);
  maps::TiledLayer sum(0.0);
  for (const auto& [key, layer] :
       maps::ComputeMissionContribution(log.info.mission_id, record, human)) {
    if (key.first != maps::StoredLayer::kPersonSeconds) continue;
    for (const auto& [index, tile] : layer.tiles()) {
      maps::Tile& dst = sum.MutableTile(index);
      for (int k = 0; k < geometry::kCellsPerTile; ++k) dst[k] += tile[k];
    }
  }
  return sum;
}

std::vector<maps::Track> VisibleTruth(const missionlog::MissionLog& log, double sight_range_m) {
  return SplitTruth(log, Walls(log), sight_range_m).visible;
}

PeopleEval EvaluatePeople(const missionlog::MissionLog& log, std::span<const maps::Track> tracks,
                          const maps::TiledLayer& person_seconds,
                          const maps::HumanLayerConfig& human, const PeopleEvalConfig& config) {
  const std::vector<WorldBox> boxes = Walls(log);
  const SplitPeople truth = SplitTruth(log, boxes, config.sight_range_m);
  PeopleEval e;
  ScoreBlocks(person_seconds, PersonSecondsOf(log, truth.visible, human), log.info.site.cell_size,
              config.block_m, &e);
  ScoreTracks(log, boxes, truth, tracks, config, &e);
  return e;
}

}  // namespace cleanmap::sim
