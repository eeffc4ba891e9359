#include "server/simulate.h"

#include <date/tz.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "mapstore/local_time.h"
#include "mapstore/time_format.h"
#include "perception/floor/image_io.h"
#include "perception/laser/scan_csv.h"
#include "server/command_line.h"
#include "server/mission_log.h"
#include "sim/crowd.h"
#include "sim/floor_render.h"
#include "sim/laser_sim.h"
#include "sim/lidar_sim.h"

namespace cleanmap::server {
namespace {

// `hour` hours after local midnight of `day` (hours beyond 24 run into the following days).
double LocalToUtc(const std::string& timezone, const std::string& day, double hour) {
  const auto date = mapstore::ParseLocalDate(day);
  if (!date) throw InvalidInput("--start must be a valid date YYYY-MM-DD, got '" + day + "'");
  return mapstore::LocalToUtc(timezone, *date, std::round(hour * 3600));
}

// The robot's pose at distance s along the closed route, facing along it.
perception::Pose2D RouteAt(const std::vector<Eigen::Vector2d>& route, double s) {
  double total = 0;
  for (size_t k = 0; k < route.size(); ++k)
    total += (route[(k + 1) % route.size()] - route[k]).norm();
  s = std::fmod(s, total);
  for (size_t k = 0; k < route.size(); ++k) {
    const Eigen::Vector2d a = route[k], b = route[(k + 1) % route.size()];
    const double length = (b - a).norm();
    if (s <= length || k + 1 == route.size()) {
      const Eigen::Vector2d p = a + (b - a) * (length > 0 ? s / length : 0.0);
      return {p.x(), p.y(), std::atan2(b.y() - a.y(), b.x() - a.x())};
    }
    s -= length;
  }
  return {route[0].x(), route[0].y(), 0.0};
}

// 2026-12-07T06:00:00Z -> 20261207T060000Z: a mission id part that sorts by time.
std::string CompactTime(double t) {
  std::string compact;
  for (char ch : mapstore::FormatRfc3339(std::floor(t))) {
    if (ch != '-' && ch != ':') compact += ch;
  }
  return compact;
}

std::string Numbered(int k, const char* suffix) {
  std::ostringstream s;
  s << std::setw(6) << std::setfill('0') << k << suffix;
  return s.str();
}

void Validate(const SimulationConfig& c) {
  sim::MakeSiteLayout(c.site);  // throws for an unknown kind
  if (c.days < 1 || c.days > 366) throw InvalidInput("--days must be 1..366");
  if (c.mission_hours.empty()) throw InvalidInput("at least one mission per day");
  for (double h : c.mission_hours) {
    if (!(h >= 0 && h < 24)) throw InvalidInput("mission hours must be within [0, 24)");
  }
  if (!(c.mission_minutes > 0 && c.mission_minutes <= 600)) {
    throw InvalidInput("--mission-minutes must be within (0, 600]");
  }
  if (!(c.lidar_hz >= 0 && c.lidar_hz <= 20) || !(c.floor_hz >= 0 && c.floor_hz <= 30) ||
      !(c.scan2d_hz >= 0 && c.scan2d_hz <= 40)) {
    throw InvalidInput("--lidar-hz must be 0..20, --floor-hz 0..30 and --scan-hz 0..40");
  }
  if (!(c.azimuth_step_deg >= 0.1 && c.azimuth_step_deg <= 2)) {
    throw InvalidInput("--azimuth-step must be 0.1..2 degrees");
  }
  if (c.spills_per_mission < 0 || c.spills_per_mission > 1000 || c.objects_per_mission < 0 ||
      c.objects_per_mission > 1000) {
    throw InvalidInput("--spills and --objects must be 0..1000");
  }
  if (c.floor_width < 64 || c.floor_width > 1280 || c.floor_width % 4 != 0) {
    throw InvalidInput("--floor-width must be 64..1280 and a multiple of 4");
  }
}

}  // namespace

SimulationSummary Simulate(const SimulationConfig& c, const std::filesystem::path& out,
                           std::ostream& progress) {
  Validate(c);
  const sim::SiteLayout layout = sim::MakeSiteLayout(c.site);
  SimulationSummary summary;
  std::filesystem::create_directories(out);
  perception::Extrinsics lidar_mount;
  lidar_mount.translation = {0.2, 0.0, 1.1};
  perception::Extrinsics laser_mount;  // on the front bumper, at leg height
  laser_mount.translation = {0.45, 0.0, 0.15};
  sim::FloorSceneConfig floor;
  floor.camera.intrinsics = {525.0 * c.floor_width / 640.0, 525.0 * c.floor_width / 640.0,
                             (c.floor_width - 1) / 2.0, (c.floor_width * 3 / 4 - 1) / 2.0};
  floor.width = c.floor_width;
  floor.height = c.floor_width * 3 / 4;
  floor.sag_m = 0.0;  // a flat site floor (the tests cover curved ones)
  floor.highlight.reset();
  std::mt19937 rng(c.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int mission_index = 0;
  for (int day = 0; day < c.days; ++day) {
    const std::string first = c.first_day;
    for (double hour : c.mission_hours) {
      ++mission_index;
      const double t0 = LocalToUtc(c.timezone, first, 24.0 * day + hour);
      const double t1 = t0 + 60.0 * c.mission_minutes;
      MissionLogInfo info;
      info.site = {c.site, c.site, c.timezone, 0.2, 60};
      info.mission_id = c.site + "-" + CompactTime(t0);
      info.robot = "sim-robot";
      info.start_t = t0;
      info.end_t = t1;
      info.lidar_mount = lidar_mount;
      info.floor_mount = floor.camera.extrinsics;
      info.floor_intrinsics = floor.camera.intrinsics;
      if (c.scan2d_hz > 0) info.laser_mount = laser_mount;
      const std::filesystem::path dir = out / info.mission_id;
      std::filesystem::create_directories(dir / "lidar");
      std::filesystem::create_directories(dir / "floor");
      std::filesystem::create_directories(dir / "truth");
      WriteMissionInfo(dir, info);

      const auto people = sim::SimulateCrowd(layout, t0, t1, c.timezone, {},
                                             c.seed * 7919u + static_cast<unsigned>(mission_index));
      summary.people += static_cast<int>(people.size());
      // Spills near the cleaning route, where the floor camera will see them: most were there
      // before the mission, some happen during it. The robot scrubs a spill away when its
      // squeegee passes over it after it appeared.
      double route_length = 0;
      for (size_t k = 0; k < layout.robot_route.size(); ++k) {
        route_length +=
            (layout.robot_route[(k + 1) % layout.robot_route.size()] - layout.robot_route[k])
                .norm();
      }
      // Where on its loop the robot starts, and the stretch it covers in this mission: spills and
      // objects lie along it, so the mission has something to find.
      const double start_s = route_length * unit(rng);
      const double covered = std::min(route_length, c.robot_speed * (t1 - t0));
      struct Spill {
        sim::FloorBlob blob;
        double x, y, r, t_appear, t_cleaned;
      };
      std::vector<Spill> spills;
      for (int k = 0; k < c.spills_per_mission; ++k) {
        const perception::Pose2D at = RouteAt(layout.robot_route, start_s + covered * unit(rng));
        const double ahead = 1.0, side = 0.3 * (2 * unit(rng) - 1);
        const double x = at.x + ahead * std::cos(at.yaw) - side * std::sin(at.yaw);
        const double y = at.y + ahead * std::sin(at.yaw) + side * std::cos(at.yaw);
        const double r = 0.05 + 0.05 * unit(rng);
        const double appear = unit(rng) < 0.7 ? t0 - 3600 * unit(rng) : t0 + (t1 - t0) * unit(rng);
        spills.push_back({{{{x, y, r}, {x + 0.6 * r, y + 0.4 * r, 0.7 * r}}, {105, 68, 32}},
                          x,
                          y,
                          1.3 * r,
                          appear,
                          std::numeric_limits<double>::infinity()});
      }
      // Things left on the floor beside the route (a bag, a box, a bottle on its side) that
      // someone picks up after a while.
      struct LostObject {
        sim::FloorBox box;
        double t_appear, t_removed;
      };
      std::vector<LostObject> objects;
      for (int k = 0; k < c.objects_per_mission; ++k) {
        const perception::Pose2D at = RouteAt(layout.robot_route, start_s + covered * unit(rng));
        // Beside the robot's path (its body is 0.7 m wide), inside the floor camera's view.
        const double side = (unit(rng) < 0.5 ? -1 : 1) * (0.45 + 0.1 * unit(rng));
        const double x = at.x + 1.0 * std::cos(at.yaw) - side * std::sin(at.yaw);
        const double y = at.y + 1.0 * std::sin(at.yaw) + side * std::cos(at.yaw);
        const double w = 0.08 + 0.17 * unit(rng), l = 0.08 + 0.17 * unit(rng);
        const double h = 0.03 + 0.22 * unit(rng);
        const double appear = t0 - 600 + (t1 - t0 + 600) * unit(rng);
        objects.push_back({{x - w / 2, y - l / 2, x + w / 2, y + l / 2, h},
                           appear,
                           appear + 120 + 900 * unit(rng)});
      }
      std::ofstream walls(dir / "truth" / "walls.csv");
      walls << "min_x,min_y,max_x,max_y,height\n";
      for (const auto& b : layout.boxes) {
        walls << b.min.x() << "," << b.min.y() << "," << b.max.x() << "," << b.max.y() << ","
              << b.max.z() << "\n";
      }
      std::ofstream truth(dir / "truth" / "people.csv");
      truth.precision(12);
      truth << "track_id,t,x,y,carrying\n";
      for (const auto& p : people) {
        for (const auto& q : p.points) {
          if (q.t >= t0 && q.t <= t1) {
            truth << p.id << "," << q.t << "," << q.x << "," << q.y << ","
                  << sim::ToString(p.carrying) << "\n";
          }
        }
      }
      auto world_at = [&](double t) {
        sim::World world = sim::WorldAt(layout, people, t);
        for (const auto& o : objects) {
          if (o.t_appear <= t && t < o.t_removed) {
            world.boxes.push_back(
                {{o.box.x0, o.box.y0, 0.0}, {o.box.x1, o.box.y1, o.box.height}, 60.0f, false});
          }
        }
        return world;
      };
      std::ofstream poses(dir / "poses.csv");
      poses.precision(12);
      poses << "t,x,y,yaw\n";
      std::ofstream lidar_index(dir / "lidar" / "index.csv");
      lidar_index.precision(12);
      lidar_index << "t,file\n";
      std::ofstream floor_index(dir / "floor" / "index.csv");
      floor_index.precision(12);
      floor_index << "t,color,depth\n";
      const double lidar_dt = c.lidar_hz > 0 ? 1.0 / c.lidar_hz : 1e300;
      const double floor_dt = c.floor_hz > 0 ? 1.0 / c.floor_hz : 1e300;
      const double scan_dt = c.scan2d_hz > 0 ? 1.0 / c.scan2d_hz : 1e300;
      double next_lidar = t0, next_floor = t0 + 0.05, next_scan = t0 + 0.02;
      int lidar_k = 0, floor_k = 0, scan_k = 0;
      std::ofstream scans;
      if (c.scan2d_hz > 0) {
        scans.open(dir / "scan2d.csv");
        scans << "# 2D laser at leg height (mission.json laser2d.mount); "
                 "perception/laser/scan_csv.h\n"
                 "# stamp_sec,stamp_nsec,frame_id,angle_min,angle_max,angle_increment,"
                 "time_increment,scan_time,range_min,range_max,n_ranges,ranges...\n";
      }
      for (double t = t0; t <= t1; t += 0.1) {
        const perception::Pose2D pose =
            RouteAt(layout.robot_route, start_s + c.robot_speed * (t - t0));
        poses << t << "," << pose.x << "," << pose.y << "," << pose.yaw << "\n";
        for (auto& spill : spills) {  // the scrub deck is 0.7 m wide under the robot's centre
          if (spill.t_appear <= t && t < spill.t_cleaned &&
              std::hypot(spill.x - pose.x, spill.y - pose.y) < 0.35) {
            spill.t_cleaned = t;
          }
        }
        if (t >= next_lidar) {
          next_lidar += lidar_dt;
          const sim::World world = world_at(t);
          sim::Vlp16Config vlp;
          vlp.azimuth_step_deg = c.azimuth_step_deg;
          const auto cloud = sim::RenderVlp16(world, perception::MapFromSensor(pose, lidar_mount),
                                              vlp, c.seed + static_cast<unsigned>(lidar_k));
          const std::string name = Numbered(lidar_k++, ".bin");
          std::ofstream bin(dir / "lidar" / name, std::ios::binary);
          bin.write(reinterpret_cast<const char*>(cloud.data()),
                    static_cast<std::streamsize>(cloud.size() * sizeof(cloud[0])));
          lidar_index << t << "," << name << "\n";
          ++summary.lidar_frames;
        }
        if (t >= next_scan) {
          next_scan += scan_dt;
          const sim::World world = world_at(t);
          auto scan = sim::RenderScan2d(world, perception::MapFromSensor(pose, laser_mount), {},
                                        c.seed * 31u + static_cast<unsigned>(scan_k++));
          scan.t = t;
          scans << perception::FormatScanCsvRow(scan, "laser") << "\n";
          ++summary.scans;
        }
        if (t >= next_floor) {
          next_floor += floor_dt;
          floor.pose = pose;
          floor.seed = c.seed + static_cast<unsigned>(floor_k);
          floor.spills.clear();
          for (const auto& spill : spills) {
            if (spill.t_appear <= t && t < spill.t_cleaned) floor.spills.push_back(spill.blob);
          }
          floor.boxes.clear();
          for (const auto& o : objects) {
            if (o.t_appear <= t && t < o.t_removed) floor.boxes.push_back(o.box);
          }
          const auto frame = sim::RenderFloorScene(floor);
          const std::string color = Numbered(floor_k, ".color.png");
          const std::string depth = Numbered(floor_k++, ".depth.png");
          std::ofstream(dir / "floor" / color, std::ios::binary)
              << perception::EncodePng(frame.frame.color);
          std::ofstream(dir / "floor" / depth, std::ios::binary)
              << perception::EncodePng(frame.frame.depth);
          floor_index << t << "," << color << "," << depth << "\n";
          ++summary.floor_frames;
        }
      }
      std::ofstream dirt(dir / "truth" / "dirt.csv");
      dirt.precision(12);
      dirt << "x,y,radius,t_appear,t_cleaned\n";
      for (const auto& spill : spills) {
        dirt << spill.x << "," << spill.y << "," << spill.r << "," << spill.t_appear << ","
             << (std::isfinite(spill.t_cleaned) ? spill.t_cleaned : t1 + 1) << "\n";
      }
      std::ofstream lost(dir / "truth" / "floor_objects.csv");
      lost.precision(12);
      lost << "min_x,min_y,max_x,max_y,height,t_appear,t_removed\n";
      for (const auto& o : objects) {
        lost << o.box.x0 << "," << o.box.y0 << "," << o.box.x1 << "," << o.box.y1 << ","
             << o.box.height << "," << o.t_appear << "," << o.t_removed << "\n";
      }
      summary.missions.push_back(dir);
      progress << "simulated " << info.mission_id << ": " << lidar_k << " lidar frames, " << floor_k
               << " floor frames, " << scan_k << " laser scans, " << people.size() << " people\n";
    }
  }
  return summary;
}

int SimCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(
      args, {"--site", "--days", "--out", "--seed", "--timezone", "--start", "--mission-hours",
             "--mission-minutes", "--lidar-hz", "--floor-hz", "--azimuth-step", "--floor-width",
             "--spills", "--scan-hz", "--objects"});
  SimulationConfig c;
  c.site = cl.Optional("--site").value_or(c.site);
  c.days = cl.Integer("--days", c.days);
  c.seed = static_cast<unsigned>(cl.Integer("--seed", static_cast<int>(c.seed)));
  c.timezone = cl.Optional("--timezone").value_or(c.timezone);
  c.first_day = cl.Optional("--start").value_or(c.first_day);
  if (const auto hours = cl.Optional("--mission-hours")) {
    c.mission_hours.clear();
    std::stringstream list(*hours);
    for (std::string item; std::getline(list, item, ',');) {
      try {
        c.mission_hours.push_back(std::stod(item));
      } catch (const std::exception&) {
        throw InvalidInput("--mission-hours must be a list of hours like 7,13.5");
      }
    }
  }
  c.mission_minutes = cl.Number("--mission-minutes", c.mission_minutes);
  c.lidar_hz = cl.Number("--lidar-hz", c.lidar_hz);
  c.floor_hz = cl.Number("--floor-hz", c.floor_hz);
  c.scan2d_hz = cl.Number("--scan-hz", c.scan2d_hz);
  c.azimuth_step_deg = cl.Number("--azimuth-step", c.azimuth_step_deg);
  c.floor_width = cl.Integer("--floor-width", c.floor_width);
  c.spills_per_mission = cl.Integer("--spills", c.spills_per_mission);
  c.objects_per_mission = cl.Integer("--objects", c.objects_per_mission);
  try {
    date::locate_zone(c.timezone);
  } catch (const std::exception&) {
    throw InvalidInput("unknown time zone '" + c.timezone + "'");
  }
  const auto summary = Simulate(c, cl.Required("--out"), out);
  out << nlohmann::json{{"missions", summary.missions.size()},
                        {"lidar_frames", summary.lidar_frames},
                        {"floor_frames", summary.floor_frames},
                        {"laser_scans", summary.scans},
                        {"people", summary.people}}
             .dump()
      << "\n";
  return 0;
}

}  // namespace cleanmap::server
