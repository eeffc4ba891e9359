// Simulate, replay, compare with the simulator's ground truth: the human layers of the replayed
// mission against the truth trajectories rasterised with the same rules, the dirt layer against
// the spills, and replaying again or with a corrupt frame.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "api/auth.h"
#include "api/routes.h"
#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "missionlog/csv_table.h"
#include "missionlog/mission_log.h"
#include "planning/mission_report.h"
#include "server/cli.h"
#include "sim/dirt_map_eval.h"
#include "sim/mission_simulator.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

nlohmann::json Cleanmap(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int rc = server::RunCli(args, out, err);
  EXPECT_EQ(rc, 0) << err.str();
  std::string last, line;
  std::istringstream lines(out.str());
  while (std::getline(lines, line)) {
    if (!line.empty() && line[0] == '{') last = line;
  }
  return last.empty() ? nlohmann::json() : nlohmann::json::parse(last);
}

class SimReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("sim_replay");
    // Two 2-minute missions in a busy supermarket hour, lidar at 5 Hz, floor camera at 1 Hz.
    Cleanmap({"sim",
              "--site",
              "supermarket",
              "--days",
              "1",
              "--mission-hours",
              "12,18",
              "--mission-minutes",
              "2",
              "--lidar-hz",
              "5",
              "--azimuth-step",
              "0.4",
              "--floor-hz",
              "1",
              "--floor-width",
              "320",
              "--spills",
              "12",
              "--objects",
              "12",
              "--seed",
              "4",
              "--out",
              dir_->File("logs")});
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::vector<std::string> Logs() {
    std::vector<std::string> logs;
    for (const auto& e : std::filesystem::directory_iterator(dir_->File("logs"))) {
      logs.push_back(e.path().string());
    }
    std::sort(logs.begin(), logs.end());
    return logs;
  }
  static testing::TempDir* dir_;
};
testing::TempDir* SimReplayTest::dir_ = nullptr;

// What `cleanmap sim` says it will write before it starts is what it wrote, within a third.
TEST_F(SimReplayTest, TheSizeSaidBeforeWritingIsTheSizeWritten) {
  sim::SimulationConfig c;
  c.mission_hours = {12, 18};
  c.mission_minutes = 2;
  c.lidar_hz = 5;
  c.azimuth_step_deg = 0.4;
  c.floor_hz = 1;
  c.floor_width = 320;
  const sim::LogSizeEstimate said = sim::EstimateLogSize(c);
  double lidar = 0, floor = 0;
  for (const std::string& log : Logs()) {
    for (const auto& f : std::filesystem::directory_iterator(log + "/lidar")) {
      lidar += static_cast<double>(f.file_size());
    }
    for (const auto& f : std::filesystem::directory_iterator(log + "/floor")) {
      floor += static_cast<double>(f.file_size());
    }
  }
  std::cout << "lidar " << lidar << " B (said " << said.lidar_bytes << "), floor " << floor
            << " B (said " << said.floor_bytes << ")\n";
  EXPECT_NEAR(lidar / said.lidar_bytes, 1.0, 0.34);
  EXPECT_NEAR(floor / said.floor_bytes, 1.0, 0.67);
}

TEST_F(SimReplayTest, ReplayedHumanLayersFollowTheTruth) {
  const auto logs = Logs();
  ASSERT_EQ(logs.size(), 2u);
  std::vector<std::string> args = {"replay", "--db", dir_->File("map.db")};
  args.insert(args.end(), logs.begin(), logs.end());
  const auto replay = Cleanmap(args);
  ASSERT_EQ(replay["missions"].size(), 2u);
  for (const auto& m : replay["missions"]) {
    EXPECT_EQ(m["lidar_frames"], 600);
    EXPECT_EQ(m["skipped_frames"], 0);
    EXPECT_GT(m["tracks"].get<int>(), 10);
    std::cout << "replay " << m.dump() << "\n";
  }
  {
    // The logs carry the site's zones, and the replay gave the new site all of them.
    mapstore::MapStoreConfig config;
    config.path = dir_->File("map.db");
    mapstore::MapStore store(config);
    std::set<std::string> names;
    for (const auto& z : store.ListZones("supermarket")) names.insert(z.name);
    for (const char* zone : {"entrance", "checkout", "aisle-1", "aisle-4", "back-aisle"}) {
      EXPECT_TRUE(names.count(zone)) << zone;
    }
  }
  // The truth: the simulator's people the lidar could have seen (within 12 m, not behind a shelf
  // or a wall), rasterised by the store's rules, against the stored layers, on 1 m blocks.
  std::vector<std::string> eval = {"eval-people", "--db", dir_->File("map.db"), "--range", "12"};
  eval.insert(eval.end(), logs.begin(), logs.end());
  const auto score = Cleanmap(eval);
  const double replayed_total = score["replayed_person_seconds"];
  const double truth_total = score["visible_person_seconds"];
  const double cosine = score["block_cosine"], precision = score["block_precision"];
  std::cout << "people " << score.dump() << "\n";
  // What the pipeline stores is where people truly were, and more of it than before issue 17
  // (lidar at 0.8 m with the floor fitted, bodies the shipped model recognises, clusters split
  // from shelves and trolleys, pieces of a walk stitched, people met again re-identified,
  // detections on shelf faces dropped, person-seconds only inside the footprint). Measured on
  // this scene: 75 % of the visible person-seconds, 94 % of them in the right blocks, cosine
  // 0.89, MOTA 0.39, IDF1 0.49, 1.12 tracks per person, the reports' people met 43 for 43
  // (before: 39 %, 79 %, 0.53, 0.13, 0.25, 2.1 tracks, every track met). Occlusion by other people,
  // trolleys and shelves beside people keep the rest out of reach; the guards sit a little under
  // the measurement.
  EXPECT_GT(precision, 0.88);
  EXPECT_GT(replayed_total, 0.65 * truth_total);
  EXPECT_LT(replayed_total, 1.3 * truth_total);
  EXPECT_GT(cosine, 0.8);
  EXPECT_GT(score["idf1"].get<double>(), 0.44);
  EXPECT_GT(score["mota"].get<double>(), 0.3);
  EXPECT_LT(score["tracks_per_person"].get<double>(), 1.35);
  const double people = score["people_in_sight"];
  EXPECT_GT(score["report_people_met"].get<double>(), 0.8 * people);
  EXPECT_LT(score["report_people_met"].get<double>(), 1.25 * people);
  EXPECT_LT(score["motp_m"].get<double>(), 0.25);
}

// The lidar detector frame by frame against the people in sight, with the shipped model or one
// stored in a map store (there: none learnt yet, so the shipped one, version 0).
TEST_F(SimReplayTest, EvalLidarScoresTheShippedOrAStoredModel) {
  const auto logs = Logs();
  std::vector<std::string> args = {"eval-lidar"};
  args.insert(args.end(), logs.begin(), logs.end());
  std::vector<std::string> with_misses = args;
  with_misses.insert(with_misses.begin() + 1, {"--misses", dir_->File("misses.csv")});
  const auto shipped = Cleanmap(with_misses);
  std::cout << "eval-lidar " << shipped.dump() << "\n";
  // Every observable person without a candidate is a row, and no candidate was centred on them.
  const auto misses = missionlog::CsvTable::ReadFile(dir_->File("misses.csv"));
  EXPECT_EQ(static_cast<int>(misses.row_count()),
            shipped["observable_without_candidate"].get<int>());
  EXPECT_GT(misses.row_count(), 0u);
  for (size_t r = 0; r < misses.row_count(); ++r) {
    EXPECT_GT(misses.Number(r, 7), 0.5) << r;  // nearest_candidate_m
    EXPECT_GE(misses.Number(r, 5), 10) << r;   // returns: observable
  }
  EXPECT_EQ(shipped["frames"], 240);  // every 5th of 2 x 600
  EXPECT_EQ(shipped["model_version"], 0);
  EXPECT_EQ(shipped["by_bearing"].size(), 3u);
  EXPECT_EQ(shipped["missions"].size(), 2u);
  EXPECT_GT(shipped["visible"].get<int>(), 500);
  // Measured: candidates for 59 % of the people in sight and 89 % of those the frames show
  // (lidar at 5 Hz, 0.4 degree steps here); detections 90 % precise, F1 0.58.
  EXPECT_GT(shipped["candidate_recall"].get<double>(), 0.5);
  EXPECT_GT(shipped["observable_candidate_recall"].get<double>(), 0.8);
  EXPECT_GT(shipped["precision"].get<double>(), 0.85);
  EXPECT_GT(shipped["f1"].get<double>(), 0.5);

  Cleanmap({"site", "create", "--db", dir_->File("eval_lidar.db"), "--id", "shop", "--timezone",
            "Europe/Rome"});
  args.insert(args.begin() + 1, {"--db", dir_->File("eval_lidar.db")});
  const auto stored = Cleanmap(args);
  EXPECT_EQ(stored["model_version"], 0);
  EXPECT_EQ(stored["f1"], shipped["f1"]);
  std::ostringstream out, err;
  args.insert(args.begin() + 1, {"--model-version", "7"});
  EXPECT_EQ(server::RunCli(args, out, err), 3) << err.str();  // no such version
  EXPECT_EQ(server::RunCli({"eval-lidar", "--model-version", "1", logs[0]}, out, err), 2);
}

TEST_F(SimReplayTest, DirtLayerAndFloorObjectsFollowTheTruth) {
  const auto logs = Logs();
  Cleanmap({"replay", "--db", dir_->File("dirt.db"), logs[0]});
  mapstore::MapStoreConfig config;
  config.path = dir_->File("dirt.db");
  mapstore::MapStore store(config);
  const auto log = missionlog::ReadMissionLog(logs[0]);
  const auto state = store.ReadMissionLayer(log.info.mission_id, maps::StoredLayer::kDirtState);
  const auto spills = missionlog::CsvTable::ReadFile(
      (std::filesystem::path(logs[0]) / "truth" / "dirt.csv").string());
  const auto report = planning::BuildMissionReport(store, log.info.mission_id);
  std::vector<Eigen::Vector2d> spots;
  for (const auto& spot : report.dirt_spots) spots.emplace_back(spot.x, spot.y);
  const auto dirt = sim::EvaluateDirtMap(log, state, geometry::GridGeometry(0.2), spots, {});
  std::cout << "spills seen " << dirt.spills_seen << " found " << dirt.spills_found
            << "; dirty cells " << dirt.dirty_cells << " of " << dirt.cells_observed
            << " observed, " << dirt.false_dirty_cells << " away from every spill; "
            << dirt.dirt_spots << " report spots, " << dirt.spots_on_spills << " on spills\n";
  ASSERT_GT(dirt.spills_seen, 3);
  EXPECT_GT(dirt.cells_observed, 100);
  // The issue's targets: at most 1 % of the observed floor falsely dirty, at least 80 % of the
  // spills seen found, and as many report spots as spills within 30 %.
  EXPECT_LE(dirt.false_dirty_fraction(), 0.01);
  EXPECT_GE(dirt.spill_recall(), 0.8);
  EXPECT_NEAR(dirt.spots_per_spill(), 1.0, 0.3);

  // Floor objects: every sighting is of a true object that was on the floor at the time, and
  // the objects that stood in the camera's view (about 0.6-1.4 m ahead, within 0.5 m of its
  // axis) for at least two frames were sighted.
  const auto truth = missionlog::CsvTable::ReadFile(
      (std::filesystem::path(logs[0]) / "truth" / "floor_objects.csv").string());
  const auto sightings = store.ReadFloorObjects(log.info.mission_id);
  int true_sightings = 0;
  for (const auto& o : sightings) {
    bool matches = false;
    for (size_t r = 0; r < truth.row_count(); ++r) {
      const double cx = 0.5 * (truth.Number(r, 0) + truth.Number(r, 2));
      const double cy = 0.5 * (truth.Number(r, 1) + truth.Number(r, 3));
      matches |= std::hypot(o.x - cx, o.y - cy) < 0.3 && truth.Number(r, 5) <= o.t &&
                 o.t < truth.Number(r, 6);
    }
    true_sightings += matches;
  }
  int in_view = 0, sighted = 0;
  for (size_t r = 0; r < truth.row_count(); ++r) {
    const double cx = 0.5 * (truth.Number(r, 0) + truth.Number(r, 2));
    const double cy = 0.5 * (truth.Number(r, 1) + truth.Number(r, 3));
    int frames = 0;
    for (const auto& f : log.floor) {
      if (f.t < truth.Number(r, 5) || f.t >= truth.Number(r, 6)) continue;
      const auto it = std::lower_bound(log.poses.begin(), log.poses.end(), f.t,
                                       [](const maps::Pose& p, double v) { return p.t < v; });
      if (it == log.poses.end()) continue;
      const double dx = cx - it->x, dy = cy - it->y;
      const double ahead = std::cos(it->yaw) * dx + std::sin(it->yaw) * dy;
      const double side = -std::sin(it->yaw) * dx + std::cos(it->yaw) * dy;
      frames += ahead > 0.6 && ahead < 1.4 && std::abs(side) < 0.5;
    }
    if (frames < 2) continue;
    ++in_view;
    bool found_it = false;
    for (const auto& o : sightings) found_it |= std::hypot(o.x - cx, o.y - cy) < 0.3;
    sighted += found_it;
  }
  std::cout << "floor objects: " << sightings.size() << " sightings, " << true_sightings
            << " of true objects; " << sighted << " of " << in_view << " objects in view sighted\n";
  EXPECT_GE(true_sightings, static_cast<int>(sightings.size()) * 9 / 10);
  ASSERT_GT(in_view, 0);
  EXPECT_GE(sighted, in_view * 3 / 4);

  // The mission's report, against the same truth.
  double path = 0;
  for (size_t k = 1; k < log.poses.size(); ++k) {
    path += std::hypot(log.poses[k].x - log.poses[k - 1].x, log.poses[k].y - log.poses[k - 1].y);
  }
  std::cout << "report: path " << report.path_length_m << " m (truth " << path << "), swept "
            << report.covered_m2 << " m2, " << report.dirt_spots.size() << " dirt spots, "
            << report.objects.size() << " floor objects, " << report.people_met
            << " people met, closest " << report.closest_approach_m << " m\n";
  EXPECT_NEAR(report.path_length_m, path, 1e-6 * path + 1e-6);
  EXPECT_GT(report.covered_m2, 0.8 * 0.7 * path);
  EXPECT_LT(report.covered_m2, 1.3 * 0.7 * path);
  // Spots are numbered by size, largest first, with an area and no raw score.
  for (size_t k = 0; k < report.dirt_spots.size(); ++k) {
    EXPECT_EQ(report.dirt_spots[k].number, static_cast<int>(k) + 1);
    if (k > 0) {
      EXPECT_LE(report.dirt_spots[k].area_m2, report.dirt_spots[k - 1].area_m2);
    }
  }
  for (const auto& o : report.objects) {
    bool matches = false;
    for (size_t r = 0; r < truth.row_count(); ++r) {
      matches |= std::hypot(o.x - 0.5 * (truth.Number(r, 0) + truth.Number(r, 2)),
                            o.y - 0.5 * (truth.Number(r, 1) + truth.Number(r, 3))) < 0.3;
    }
    EXPECT_TRUE(matches) << o.x << "," << o.y;
  }
  EXPECT_LE(report.objects.size(), truth.row_count());
  // People met are the tracks that came within 10 m (the lidar tracks people further away).
  EXPECT_GT(report.people_met, 0);
  EXPECT_LE(report.people_met, store.GetMissionSummary(log.info.mission_id).track_count);
  EXPECT_TRUE(std::isfinite(report.closest_approach_m));
  EXPECT_EQ(report.rolling.missions, 1);

  // The nightly files for that day: one page and one JSON per mission, and an index.
  const std::string day = FormatRfc3339(log.info.start_t).substr(0, 10);
  const auto files = Cleanmap({"report", "--db", dir_->File("dirt.db"), "--site", "supermarket",
                               "--date", day, "--out", dir_->File("reports")});
  EXPECT_EQ(files["reports"], 1);
  std::ifstream page(dir_->File("reports") + "/" + log.info.mission_id + ".html");
  std::stringstream html;
  html << page.rdbuf();
  EXPECT_NE(html.str().find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.str().find("Dirt spots"), std::string::npos);
  std::ifstream index(dir_->File("reports") + "/index.html");
  std::stringstream listing;
  listing << index.rdbuf();
  EXPECT_NE(listing.str().find(log.info.mission_id + ".html"), std::string::npos);
  const auto json_report = nlohmann::json::parse(
      std::ifstream(dir_->File("reports") + "/" + log.info.mission_id + ".json"));
  EXPECT_EQ(json_report["dirt_spots"].size(), report.dirt_spots.size());
  EXPECT_EQ(json_report["dirt_spots_total"], report.dirt_spots_total);
  for (const auto& spot : json_report["dirt_spots"]) {
    EXPECT_TRUE(spot.contains("number") && spot.contains("area_m2"));
    EXPECT_FALSE(spot.contains("score"));
  }
  // Each listed spot's number is drawn on the coverage map.
  size_t labels = 0;
  for (size_t at = html.str().find("class=\"spot\""); at != std::string::npos;
       at = html.str().find("class=\"spot\"", at + 1)) {
    ++labels;
  }
  EXPECT_EQ(labels, report.dirt_spots.size());
}

TEST_F(SimReplayTest, ReplayingAgainCountsOnceAndCorruptFramesAreSkipped) {
  const auto logs = Logs();
  // A copy of the first mission with one truncated lidar frame.
  const std::filesystem::path copy = dir_->File("corrupt");
  std::filesystem::copy(logs[0], copy, std::filesystem::copy_options::recursive);
  std::filesystem::resize_file(copy / "lidar" / "000010.bin", 1001);
  const auto log = missionlog::ReadMissionLog(copy);
  mapstore::MapStoreConfig config;
  config.path = dir_->File("again.db");
  auto stored = [&] { return mapstore::MapStore(config).GetMissionSummary(log.info.mission_id); };
  // The second replay would otherwise look for people off the shelves the first one mapped, and
  // find others (below).
  const std::string same_map = dir_->File("same_map.json");
  std::ofstream(same_map) << R"({"static_map": {"subtract_structure": false}})";
  const auto first =
      Cleanmap({"replay", "--db", dir_->File("again.db"), "--config", same_map, copy.string()});
  EXPECT_EQ(first["missions"][0]["skipped_frames"], 1);
  const auto once = stored();
  const auto second =
      Cleanmap({"replay", "--db", dir_->File("again.db"), "--config", same_map, copy.string()});
  EXPECT_EQ(second["missions"][0]["tracks"], first["missions"][0]["tracks"]);
  const auto summary = stored();
  EXPECT_EQ(summary.track_count, first["missions"][0]["tracks"].get<int>());
  // The log's poses and, as a live robot's frames do, the pose of every frame that was stored.
  EXPECT_GE(summary.pose_count, static_cast<int64_t>(log.poses.size()));
  EXPECT_EQ(summary.pose_count, once.pose_count);
  EXPECT_EQ(summary.detection_count, once.detection_count);
  EXPECT_EQ(summary.dirt_observation_count, once.dirt_observation_count);
  // Replayed on the map the first two made, the people found differ, and replace the old ones.
  const auto mapped =
      Cleanmap({"replay", "--db", dir_->File("again.db"), copy.string()})["missions"][0];
  const auto replaced = stored();
  EXPECT_NE(mapped["detections"], first["missions"][0]["detections"]);
  EXPECT_EQ(replaced.track_count, mapped["tracks"].get<int>());
  EXPECT_EQ(replaced.detection_count,
            mapped["detections"].get<int64_t>() + mapped["leg_detections"].get<int64_t>());
  EXPECT_EQ(replaced.pose_count, once.pose_count);
  // Partial runs.
  const auto partial =
      Cleanmap({"replay", "--db", dir_->File("partial.db"), "--frames", "50", copy.string()});
  EXPECT_EQ(partial["missions"][0]["lidar_frames"].get<int>() +
                partial["missions"][0]["floor_frames"].get<int>() +
                partial["missions"][0]["laser_scans"].get<int>(),
            50 - partial["missions"][0]["skipped_frames"].get<int>());
}

TEST_F(SimReplayTest, StaticMapMatchesTheWallsAndExportsForMapServer) {
  const auto logs = Logs();
  Cleanmap({"replay", "--db", dir_->File("static.db"), logs[0], logs[1]});
  mapstore::MapStoreConfig config;
  config.path = dir_->File("static.db");
  auto store = std::make_unique<mapstore::MapStore>(config);
  const auto map = store->GetStaticMap("supermarket");
  ASSERT_TRUE(map);
  const auto walls = missionlog::CsvTable::ReadFile(
      (std::filesystem::path(logs[0]) / "truth" / "walls.csv").string());
  // Occupied cells should lie on the true structure (within one cell of a box); cells inside the
  // free aisles the robot drove should be free.
  int occupied = 0, on_structure = 0, free = 0, free_in_structure = 0;
  for (int32_t j = map->j0; j < map->j0 + map->height; ++j) {
    for (int32_t i = map->i0; i < map->i0 + map->width; ++i) {
      const int8_t v = map->At(i, j);
      if (v < 0) continue;
      const double x = (i + 0.5) * 0.2, y = (j + 0.5) * 0.2;
      bool near = false, inside = false;
      for (size_t r = 0; r < walls.row_count(); ++r) {
        const double x0 = walls.Number(r, 0), y0 = walls.Number(r, 1), x1 = walls.Number(r, 2),
                     y1 = walls.Number(r, 3);
        near |= x > x0 - 0.25 && x < x1 + 0.25 && y > y0 - 0.25 && y < y1 + 0.25;
        inside |= x > x0 + 0.15 && x < x1 - 0.15 && y > y0 + 0.15 && y < y1 - 0.15;
      }
      if (v > 0) {
        ++occupied;
        on_structure += near;
      } else {
        ++free;
        free_in_structure += inside;
      }
    }
  }
  std::cout << "static map " << map->width << "x" << map->height << ": occupied " << occupied
            << " (" << on_structure << " on walls or shelves), free " << free << " ("
            << free_in_structure << " inside structure)\n";
  EXPECT_GT(occupied, 200);
  // People move on and leave few marks, but trolleys and luggage parked for a minute or two do.
  EXPECT_GT(on_structure, 0.75 * occupied);
  EXPECT_GT(free, 2000);
  EXPECT_LT(free_in_structure, free / 50);
  // observed_seconds is honest: the second mission was computed with the static map, so the
  // inside of shelves and walls (more than a cell behind their faces) was not observed, while
  // the aisles around them were.
  const auto log1 = missionlog::ReadMissionLog(logs[1]);
  const auto observed_layer =
      store->ReadMissionLayer(log1.info.mission_id, maps::StoredLayer::kObservedSeconds);
  int interior = 0, interior_observed = 0, open_floor = 0, open_observed = 0, far = 0,
      far_observed = 0;
  for (int32_t j = map->j0; j < map->j0 + map->height; ++j) {
    for (int32_t i = map->i0; i < map->i0 + map->width; ++i) {
      const double x = (i + 0.5) * 0.2, y = (j + 0.5) * 0.2;
      bool deep_inside = false, clear = true;
      for (size_t r = 0; r < walls.row_count(); ++r) {
        const double x0 = walls.Number(r, 0), y0 = walls.Number(r, 1), x1 = walls.Number(r, 2),
                     y1 = walls.Number(r, 3);
        deep_inside |= x > x0 + 0.3 && x < x1 - 0.3 && y > y0 + 0.3 && y < y1 - 0.3;
        clear &= !(x > x0 - 0.5 && x < x1 + 0.5 && y > y0 - 0.5 && y < y1 + 0.5);
      }
      double nearest = 1e9;  // to the mission's path
      for (size_t k = 0; k < log1.poses.size(); k += 10) {
        nearest = std::min(nearest, std::hypot(log1.poses[k].x - x, log1.poses[k].y - y));
      }
      const double seen = observed_layer.Get({i, j});
      const bool was_observed = !std::isnan(seen) && seen > 0;
      if (deep_inside) {
        ++interior;
        interior_observed += was_observed;
      } else if (clear && map->At(i, j) == 0 && nearest < 9.5) {
        ++open_floor;
        open_observed += was_observed;
      } else if (nearest > 10.5) {
        ++far;
        far_observed += was_observed;
      }
    }
  }
  std::cout << "observed: " << interior_observed << " of " << interior
            << " cells inside structure, " << open_observed << " of " << open_floor
            << " mapped free cells within range, " << far_observed << " of " << far
            << " cells out of range\n";
  ASSERT_GT(interior, 50);
  EXPECT_LT(interior_observed, interior / 10);
  // Shelves hide the neighbouring aisles, so only part of what is in range is in sight.
  EXPECT_GT(open_observed, open_floor * 3 / 5);
  EXPECT_EQ(far_observed, 0);
  // Over the API: the PNG has one pixel per cell, the JSON says where it is.
  {
    api::ApiContext context(*store, api::ApiConfig{});
    const auto router = api::BuildRouter(context);
    const std::string token = api::IssueToken(*store, "viewer", api::Role::kViewer);
    api::ApiRequest png;
    png.method = "GET";
    png.path = "/api/v1/sites/supermarket/static-map.png";
    png.headers["authorization"] = "Bearer " + token;
    const auto image = router->Dispatch(png);
    ASSERT_EQ(image.status, 200) << image.body;
    EXPECT_EQ(image.content_type, "image/png");
    const auto decoded = cv::imdecode(cv::Mat(1, static_cast<int>(image.body.size()), CV_8U,
                                              const_cast<char*>(image.body.data())),
                                      cv::IMREAD_UNCHANGED);
    EXPECT_EQ(decoded.cols, map->width);
    EXPECT_EQ(decoded.rows, map->height);
    api::ApiRequest meta = png;
    meta.path = "/api/v1/sites/supermarket/static-map.json";
    const auto json = nlohmann::json::parse(router->Dispatch(meta).body);
    EXPECT_EQ(json["occupied_cells"], occupied);
    api::ApiRequest none = png;
    none.path = "/api/v1/sites/nowhere/static-map.png";
    EXPECT_EQ(router->Dispatch(none).status, 404);
  }
  store.reset();
  const auto exported = Cleanmap({"export-map", "--db", dir_->File("static.db"), "--site",
                                  "supermarket", "--out", dir_->File("export")});
  EXPECT_EQ(exported["width"], map->width);
  std::ifstream yaml(dir_->File("export") + "/map.yaml");
  std::stringstream text;
  text << yaml.rdbuf();
  EXPECT_NE(text.str().find("resolution: 0.2"), std::string::npos) << text.str();
  const std::string header =
      "P5\n" + std::to_string(map->width) + " " + std::to_string(map->height) + "\n255\n";
  EXPECT_EQ(std::filesystem::file_size(dir_->File("export") + "/map.pgm"),
            header.size() + static_cast<uintmax_t>(map->width) * map->height);
}

}  // namespace
}  // namespace cleanmap
