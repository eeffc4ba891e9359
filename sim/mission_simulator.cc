#include "sim/mission_simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "common/progress.h"
#include "common/time_format.h"
#include "maps/local_time.h"
#include "missionlog/mission_log.h"
#include "perception/floor/image_io.h"
#include "perception/laser/scan_csv.h"
#include "sim/crowd.h"
#include "sim/floor_render.h"
#include "sim/forward_camera.h"
#include "sim/laser_sim.h"
#include "sim/lidar_sim.h"

namespace cleanmap::sim {
namespace {

namespace fs = std::filesystem;

// `hour` hours after local midnight of `day` (hours beyond 24 run into the following days).
double LocalToUtc(const std::string& timezone, const std::string& day, double hour) {
  const auto date = maps::ParseLocalDate(day);
  if (!date) throw InvalidInput("--start must be a valid date YYYY-MM-DD, got '" + day + "'");
  return maps::LocalToUtc(timezone, *date, std::round(hour * 3600));
}

double RouteLength(const std::vector<Eigen::Vector2d>& route) {
  double total = 0;
  for (size_t k = 0; k < route.size(); ++k) {
    total += (route[(k + 1) % route.size()] - route[k]).norm();
  }
  return total;
}

// The robot's pose at distance s along the closed route, facing along it.
geometry::Pose2D RouteAt(const std::vector<Eigen::Vector2d>& route, double s) {
  s = std::fmod(s, RouteLength(route));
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
  for (char ch : FormatRfc3339(std::floor(t))) {
    if (ch != '-' && ch != ':') compact += ch;
  }
  return compact;
}

std::string Numbered(int k, const char* suffix) {
  std::ostringstream s;
  s << std::setw(6) << std::setfill('0') << k << suffix;
  return s.str();
}

// The robot's sensors: where they sit and what the floor camera sees with.
struct Rig {
  geometry::Extrinsics lidar_mount, laser_mount, rgbd_mount;
  ForwardCameraConfig forward;
  FloorSceneConfig floor;
  bool glossy_floor = true;
};

Rig MakeRig(const SimulationConfig& c) {
  Rig rig;
  rig.lidar_mount.translation = {0.2, 0.0, 0.8};    // the paper's VLP-16 height
  rig.laser_mount.translation = {0.45, 0.0, 0.15};  // on the front bumper, at leg height
  rig.rgbd_mount.translation = {0.35, 0.0, 0.55};   // the paper's forward Xtion
  rig.forward.width = c.rgbd_width;
  rig.forward.height = c.rgbd_width * 3 / 4;
  rig.forward.intrinsics = ForwardIntrinsics(c.rgbd_width);
  rig.floor.camera.intrinsics = {525.0 * c.floor_width / 640.0, 525.0 * c.floor_width / 640.0,
                                 (c.floor_width - 1) / 2.0, (c.floor_width * 3 / 4 - 1) / 2.0};
  rig.floor.width = c.floor_width;
  rig.floor.height = c.floor_width * 3 / 4;
  rig.floor.sag_m = 0.0;  // a flat site floor (the tests cover curved ones)
  rig.floor.highlights.clear();
  rig.floor.pattern = SiteFloorPattern(c.site, &rig.glossy_floor);
  return rig;
}

// Ceiling lamps on a 6 m grid, 4 m up. On a glossy floor a lamp appears where the line from the
// camera to its mirror image below the floor meets the floor: a streak that moves through the
// image as the robot drives.
std::vector<Eigen::Vector3d> LampReflections(const FloorSceneConfig& s) {
  constexpr double kSpacing = 6.0, kHeight = 4.0;
  const Eigen::Isometry3d map_from_sensor = geometry::MapFromSensor(s.pose, s.camera.extrinsics);
  const Eigen::Matrix3d optical_from_map =
      (map_from_sensor.linear() * perception::BodyFromOptical()).transpose();
  const Eigen::Vector3d o = map_from_sensor.translation();
  const auto& k = s.camera.intrinsics;
  std::vector<Eigen::Vector3d> out;
  for (double lx = std::floor(o.x() / kSpacing - 2) * kSpacing; lx <= o.x() + 2 * kSpacing;
       lx += kSpacing) {
    for (double ly = std::floor(o.y() / kSpacing - 2) * kSpacing; ly <= o.y() + 2 * kSpacing;
         ly += kSpacing) {
      const Eigen::Vector3d mirror(lx + 3.0, ly + 3.0, -kHeight);
      const Eigen::Vector3d on_floor = o + (mirror - o) * (o.z() / (o.z() + kHeight));
      const Eigen::Vector3d q = optical_from_map * (on_floor - o);
      if (q.z() <= 0.1) continue;
      const double u = k.fx * q.x() / q.z() + k.cx, v = k.fy * q.y() / q.z() + k.cy;
      if (u > -40 && u < s.width + 40 && v > -40 && v < s.height + 40) {
        out.emplace_back(u, v, 30.0 * s.width / 640.0);
      }
    }
  }
  return out;
}

// Soft shadows under the ceiling lamps: around each person near the robot, and a band along
// each side of the shelves and racks close by.
std::vector<FloorShadow> ShadowsNear(const World& world, const geometry::Pose2D& pose) {
  std::vector<FloorShadow> out;
  for (const WorldPerson& p : world.people) {
    if (std::hypot(p.x - pose.x, p.y - pose.y) < 3.0) {
      out.push_back({p.x + 0.08, p.y + 0.05, 0.3, 0.22, 0.0, 0.3, 0.12});
    }
  }
  for (const WorldBox& b : world.boxes) {
    if (b.max.z() < 1.0 || b.yaw != 0.0) continue;
    const double cx = 0.5 * (b.min.x() + b.max.x()), cy = 0.5 * (b.min.y() + b.max.y());
    const double hx = 0.5 * (b.max.x() - b.min.x()), hy = 0.5 * (b.max.y() - b.min.y());
    const double dx = std::max(0.0, std::abs(pose.x - cx) - hx);
    const double dy = std::max(0.0, std::abs(pose.y - cy) - hy);
    if (std::hypot(dx, dy) > 2.5) continue;
    for (int side : {-1, 1}) {
      out.push_back({cx + side * (hx + 0.05), cy, 0.25, hy, 0.0, 0.22, 0.2});
      out.push_back({cx, cy + side * (hy + 0.05), hx, 0.25, 0.0, 0.22, 0.2});
    }
  }
  return out;
}

struct Spill {
  FloorBlob blob;
  double x, y, r, t_appear, t_cleaned;
};

// Things left on the floor beside the route (a bag, a box, a bottle on its side) that someone
// picks up after a while.
struct LostObject {
  FloorBox box;
  double t_appear, t_removed;
};

// What one mission meets besides people, strewn along the stretch of the loop it covers so the
// mission has something to find.
struct Scenario {
  double start_s = 0;  // where on its loop the robot starts
  std::vector<Spill> spills;
  std::vector<LostObject> objects;
};

// Spills near the cleaning route, where the floor camera will see them: most were there before
// the mission, some happen during it. The robot scrubs a spill away when its squeegee passes
// over it after it appeared.
Spill MakeSpill(const geometry::Pose2D& at, double t0, double t1,
                std::uniform_real_distribution<double>& unit, std::mt19937& rng) {
  const double ahead = 1.0, side = 0.3 * (2 * unit(rng) - 1);
  const double x = at.x + ahead * std::cos(at.yaw) - side * std::sin(at.yaw);
  const double y = at.y + ahead * std::sin(at.yaw) + side * std::cos(at.yaw);
  const double r = 0.05 + 0.05 * unit(rng);
  const double appear = unit(rng) < 0.7 ? t0 - 3600 * unit(rng) : t0 + (t1 - t0) * unit(rng);
  return {{{{x, y, r}, {x + 0.6 * r, y + 0.4 * r, 0.7 * r}}, {105, 68, 32}},
          x,
          y,
          1.3 * r,
          appear,
          std::numeric_limits<double>::infinity()};
}

LostObject MakeLostObject(const geometry::Pose2D& at, double t0, double t1,
                          std::uniform_real_distribution<double>& unit, std::mt19937& rng) {
  // Beside the robot's path (its body is 0.7 m wide), inside the floor camera's view.
  const double side = (unit(rng) < 0.5 ? -1 : 1) * (0.45 + 0.1 * unit(rng));
  const double x = at.x + 1.0 * std::cos(at.yaw) - side * std::sin(at.yaw);
  const double y = at.y + 1.0 * std::sin(at.yaw) + side * std::cos(at.yaw);
  const double w = 0.08 + 0.17 * unit(rng), l = 0.08 + 0.17 * unit(rng);
  const double h = 0.03 + 0.22 * unit(rng);
  const double appear = t0 - 600 + (t1 - t0 + 600) * unit(rng);
  return {{x - w / 2, y - l / 2, x + w / 2, y + l / 2, h}, appear, appear + 120 + 900 * unit(rng)};
}

Scenario MakeScenario(const SimulationConfig& c, const SiteLayout& layout, double t0, double t1,
                      std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scenario s;
  s.start_s = RouteLength(layout.robot_route) * unit(rng);
  const double covered = std::min(RouteLength(layout.robot_route), c.robot_speed * (t1 - t0));
  for (int k = 0; k < c.spills_per_mission; ++k) {
    const auto at = RouteAt(layout.robot_route, s.start_s + covered * unit(rng));
    s.spills.push_back(MakeSpill(at, t0, t1, unit, rng));
  }
  for (int k = 0; k < c.objects_per_mission; ++k) {
    const auto at = RouteAt(layout.robot_route, s.start_s + covered * unit(rng));
    s.objects.push_back(MakeLostObject(at, t0, t1, unit, rng));
  }
  return s;
}

// truth/walls.csv and truth/people.csv.
void WriteStructureAndPeople(const fs::path& dir, const SiteLayout& layout,
                             const std::vector<PersonTrack>& people, double t0, double t1) {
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
        truth << p.id << "," << q.t << "," << q.x << "," << q.y << "," << ToString(p.carrying)
              << "\n";
      }
    }
  }
}

// truth/dirt.csv and truth/floor_objects.csv, once the mission has scrubbed what it passed.
void WriteScenarioTruth(const fs::path& dir, const Scenario& s, double t1) {
  std::ofstream dirt(dir / "truth" / "dirt.csv");
  dirt.precision(12);
  dirt << "x,y,radius,t_appear,t_cleaned\n";
  for (const auto& spill : s.spills) {
    dirt << spill.x << "," << spill.y << "," << spill.r << "," << spill.t_appear << ","
         << (std::isfinite(spill.t_cleaned) ? spill.t_cleaned : t1 + 1) << "\n";
  }
  std::ofstream lost(dir / "truth" / "floor_objects.csv");
  lost.precision(12);
  lost << "min_x,min_y,max_x,max_y,height,t_appear,t_removed\n";
  for (const auto& o : s.objects) {
    lost << o.box.x0 << "," << o.box.y0 << "," << o.box.x1 << "," << o.box.y1 << "," << o.box.height
         << "," << o.t_appear << "," << o.t_removed << "\n";
  }
}

// Writes the sensor streams of one mission log as the robot drives.
class SensorRecorder {
 public:
  SensorRecorder(const fs::path& dir, const SimulationConfig& c, const Rig& rig)
      : dir_(dir), c_(c), rig_(rig), floor_(rig.floor) {
    Open(poses_, dir / "poses.csv", "t,x,y,yaw\n");
    Open(lidar_index_, dir / "lidar" / "index.csv", "t,file\n");
    Open(floor_index_, dir / "floor" / "index.csv", "t,color,depth\n");
    if (c.rgbd_hz > 0) Open(rgbd_index_, dir / "rgbd" / "index.csv", "t,depth\n");
    if (c.scan2d_hz > 0) {
      scans_.open(dir / "scan2d.csv");
      scans_ << "# 2D laser at leg height (mission.json laser2d.mount); "
                "perception/laser/scan_csv.h\n"
                "# stamp_sec,stamp_nsec,frame_id,angle_min,angle_max,angle_increment,"
                "time_increment,scan_time,range_min,range_max,n_ranges,ranges...\n";
    }
  }

  void Pose(double t, const geometry::Pose2D& pose) {
    poses_ << t << "," << pose.x << "," << pose.y << "," << pose.yaw << "\n";
  }

  void Lidar(double t, const geometry::Pose2D& pose, const World& world) {
    Vlp16Config vlp;
    vlp.azimuth_step_deg = c_.azimuth_step_deg;
    const auto cloud = RenderVlp16(world, geometry::MapFromSensor(pose, rig_.lidar_mount), vlp,
                                   c_.seed + static_cast<unsigned>(lidar_k_));
    const std::string name = Numbered(lidar_k_++, ".bin");
    std::ofstream bin(dir_ / "lidar" / name, std::ios::binary);
    bin.write(reinterpret_cast<const char*>(cloud.data()),
              static_cast<std::streamsize>(cloud.size() * sizeof(cloud[0])));
    lidar_index_ << t << "," << name << "\n";
  }

  void Scan(double t, const geometry::Pose2D& pose, const World& world) {
    auto scan = RenderScan2d(world, geometry::MapFromSensor(pose, rig_.laser_mount), {},
                             c_.seed * 31u + static_cast<unsigned>(scan_k_++));
    scan.t = t;
    scans_ << perception::FormatScanCsvRow(scan, "laser") << "\n";
  }

  void Floor(double t, const geometry::Pose2D& pose, const Scenario& s, const World& world) {
    floor_.pose = pose;
    floor_.highlights =
        rig_.glossy_floor ? LampReflections(floor_) : std::vector<Eigen::Vector3d>{};
    floor_.shadows = ShadowsNear(world, pose);
    floor_.seed = c_.seed + static_cast<unsigned>(floor_k_);
    floor_.spills.clear();
    for (const auto& spill : s.spills) {
      if (spill.t_appear <= t && t < spill.t_cleaned) floor_.spills.push_back(spill.blob);
    }
    floor_.boxes.clear();
    for (const auto& o : s.objects) {
      if (o.t_appear <= t && t < o.t_removed) floor_.boxes.push_back(o.box);
    }
    const auto frame = RenderFloorScene(floor_);
    const std::string color = Numbered(floor_k_, ".color.png");
    const std::string depth = Numbered(floor_k_++, ".depth.png");
    std::ofstream(dir_ / "floor" / color, std::ios::binary)
        << perception::EncodePng(frame.frame.color);
    std::ofstream(dir_ / "floor" / depth, std::ios::binary)
        << perception::EncodePng(frame.frame.depth);
    floor_index_ << t << "," << color << "," << depth << "\n";
  }

  // Depth only: a real robot's log holds no colour of the people in front of it.
  void Rgbd(double t, const geometry::Pose2D& pose, const World& world) {
    const ForwardFrame frame =
        RenderForwardCamera(world, geometry::MapFromSensor(pose, rig_.rgbd_mount), rig_.forward,
                            c_.seed * 17u + static_cast<unsigned>(rgbd_k_));
    const std::string depth = Numbered(rgbd_k_++, ".depth.png");
    std::ofstream(dir_ / "rgbd" / depth, std::ios::binary) << perception::EncodePng(frame.depth);
    rgbd_index_ << t << "," << depth << "\n";
  }

  int lidar_frames() const { return lidar_k_; }
  int rgbd_frames() const { return rgbd_k_; }
  int floor_frames() const { return floor_k_; }
  int scans() const { return scan_k_; }

 private:
  static void Open(std::ofstream& out, const fs::path& path, const char* header) {
    out.open(path);
    out.precision(12);
    out << header;
  }

  fs::path dir_;
  const SimulationConfig& c_;
  const Rig& rig_;
  FloorSceneConfig floor_;
  std::ofstream poses_, lidar_index_, floor_index_, scans_, rgbd_index_;
  int lidar_k_ = 0, floor_k_ = 0, scan_k_ = 0, rgbd_k_ = 0;
};

// The world at t: the site and its people, and the lost objects lying about then.
World WorldWithObjects(const SiteLayout& layout, const std::vector<PersonTrack>& people,
                       const Scenario& s, double t) {
  World world = WorldAt(layout, people, t);
  for (const auto& o : s.objects) {
    if (o.t_appear <= t && t < o.t_removed) {
      world.boxes.push_back(
          {{o.box.x0, o.box.y0, 0.0}, {o.box.x1, o.box.y1, o.box.height}, 60.0f, false});
    }
  }
  return world;
}

// Drives the loop from t0 to t1 in 0.1 s steps, each sensor at its own rate; `progress` hears
// of every simulated second.
void DriveMission(const SimulationConfig& c, const SiteLayout& layout,
                  const std::vector<PersonTrack>& people, double t0, double t1, Scenario* s,
                  SensorRecorder* recorder, Progress* progress) {
  const double lidar_dt = c.lidar_hz > 0 ? 1.0 / c.lidar_hz : 1e300;
  const double floor_dt = c.floor_hz > 0 ? 1.0 / c.floor_hz : 1e300;
  const double scan_dt = c.scan2d_hz > 0 ? 1.0 / c.scan2d_hz : 1e300;
  const double rgbd_dt = c.rgbd_hz > 0 ? 1.0 / c.rgbd_hz : 1e300;
  // A sensor at 0 Hz records nothing, not one frame at the start.
  const auto first = [](double hz, double t) { return hz > 0 ? t : 1e300; };
  double next_lidar = first(c.lidar_hz, t0), next_floor = first(c.floor_hz, t0 + 0.05),
         next_scan = first(c.scan2d_hz, t0 + 0.02), next_rgbd = first(c.rgbd_hz, t0 + 0.07);
  for (double t = t0; t <= t1; t += 0.1) {
    const geometry::Pose2D pose =
        RouteAt(layout.robot_route, s->start_s + c.robot_speed * (t - t0));
    recorder->Pose(t, pose);
    progress->Update(static_cast<size_t>(std::min(t1, t) - t0));
    for (auto& spill : s->spills) {  // the scrub deck is 0.7 m wide under the robot's centre
      if (spill.t_appear <= t && t < spill.t_cleaned &&
          std::hypot(spill.x - pose.x, spill.y - pose.y) < 0.35) {
        spill.t_cleaned = t;
      }
    }
    if (t >= next_lidar) {
      next_lidar += lidar_dt;
      recorder->Lidar(t, pose, WorldWithObjects(layout, people, *s, t));
    }
    if (t >= next_scan) {
      next_scan += scan_dt;
      recorder->Scan(t, pose, WorldWithObjects(layout, people, *s, t));
    }
    if (t >= next_floor) {
      next_floor += floor_dt;
      recorder->Floor(t, pose, *s, WorldWithObjects(layout, people, *s, t));
    }
    if (t >= next_rgbd) {
      next_rgbd += rgbd_dt;
      recorder->Rgbd(t, pose, WorldWithObjects(layout, people, *s, t));
    }
  }
}

missionlog::MissionLogInfo MissionInfo(const SimulationConfig& c, const SiteLayout& layout,
                                       const Rig& rig, double t0, double t1) {
  missionlog::MissionLogInfo info;
  info.site = {c.site, c.site, c.timezone, 0.2, 60, layout.opening_hours};
  info.zones = SiteZones(layout);
  info.mission_id = c.site + "-" + CompactTime(t0);
  info.robot = "sim-robot";
  info.start_t = t0;
  info.end_t = t1;
  info.lidar_mount = rig.lidar_mount;
  info.floor_mount = rig.floor.camera.extrinsics;
  info.floor_intrinsics = rig.floor.camera.intrinsics;
  if (c.scan2d_hz > 0) info.laser_mount = rig.laser_mount;
  if (c.rgbd_hz > 0) {
    info.rgbd_mount = rig.rgbd_mount;
    info.rgbd_intrinsics = rig.forward.intrinsics;
  }
  return info;
}

}  // namespace

void ValidateSimulationConfig(const SimulationConfig& c) {
  MakeSiteLayout(c.site);  // throws for an unknown kind
  if (c.days < 1 || c.days > 366) throw InvalidInput("--days must be 1..366");
  if (c.mission_hours.empty()) throw InvalidInput("at least one mission per day");
  for (double h : c.mission_hours) {
    if (!(h >= 0 && h < 24)) throw InvalidInput("mission hours must be within [0, 24)");
  }
  if (!(c.mission_minutes > 0 && c.mission_minutes <= 600)) {
    throw InvalidInput("--mission-minutes must be within (0, 600]");
  }
  if (!(c.lidar_hz >= 0 && c.lidar_hz <= 20) || !(c.floor_hz >= 0 && c.floor_hz <= 30) ||
      !(c.scan2d_hz >= 0 && c.scan2d_hz <= 40) || !(c.rgbd_hz >= 0 && c.rgbd_hz <= 30)) {
    throw InvalidInput(
        "--lidar-hz must be 0..20, --floor-hz 0..30, --scan-hz 0..40 and --rgbd-hz 0..30");
  }
  if (!(c.azimuth_step_deg >= 0.1 && c.azimuth_step_deg <= 2)) {
    throw InvalidInput("--azimuth-step must be 0.1..2 degrees");
  }
  if (c.spills_per_mission < 0 || c.spills_per_mission > 1000 || c.objects_per_mission < 0 ||
      c.objects_per_mission > 1000) {
    throw InvalidInput("--spills and --objects must be 0..1000");
  }
  if (c.rgbd_width < 64 || c.rgbd_width > 1280 || c.rgbd_width % 4 != 0) {
    throw InvalidInput("--rgbd-width must be 64..1280 and a multiple of 4");
  }
  if (c.floor_width < 64 || c.floor_width > 1280 || c.floor_width % 4 != 0) {
    throw InvalidInput("--floor-width must be 64..1280 and a multiple of 4");
  }
}

LogSizeEstimate EstimateLogSize(const SimulationConfig& c) {
  const double missions = static_cast<double>(c.days) * static_cast<double>(c.mission_hours.size());
  const double seconds = missions * 60.0 * c.mission_minutes;
  const double points = 16.0 * 360.0 / c.azimuth_step_deg;
  const double floor_pixels = c.floor_width * (c.floor_width * 3.0 / 4.0);
  return {seconds * c.lidar_hz * points * 16.0, seconds * c.floor_hz * floor_pixels * 2.5};
}

namespace {

std::string Size(double bytes) {
  char text[32];
  if (bytes >= 1e9) {
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  } else {
    std::snprintf(text, sizeof text, "%.0f MB", std::ceil(bytes / 1e6));
  }
  return text;
}

void SayTheSize(const SimulationConfig& c, const fs::path& out, std::ostream& progress) {
  const LogSizeEstimate size = EstimateLogSize(c);
  progress << "cleanmap sim: " << c.days * static_cast<int>(c.mission_hours.size())
           << " mission(s) of " << c.mission_minutes << " min at a " << c.site << " into "
           << out.string() << ": about " << Size(size.total()) << " (lidar "
           << Size(size.lidar_bytes) << ", floor camera " << Size(size.floor_bytes) << ")";
  if (size.total() > 2e9) {
    progress << "; --mission-minutes, --lidar-hz, --azimuth-step and --floor-hz make it smaller";
  }
  progress << "\n";
}

}  // namespace

SimulationSummary Simulate(const SimulationConfig& c, const fs::path& out, std::ostream& progress,
                           bool progress_bar) {
  ValidateSimulationConfig(c);
  const SiteLayout layout = MakeSiteLayout(c.site);
  const Rig rig = MakeRig(c);
  SimulationSummary summary;
  SayTheSize(c, out, progress);
  fs::create_directories(out);
  std::mt19937 rng(c.seed);
  int mission_index = 0;
  for (int day = 0; day < c.days; ++day) {
    for (double hour : c.mission_hours) {
      ++mission_index;
      const double t0 = LocalToUtc(c.timezone, c.first_day, 24.0 * day + hour);
      const double t1 = t0 + 60.0 * c.mission_minutes;
      const missionlog::MissionLogInfo info = MissionInfo(c, layout, rig, t0, t1);
      const fs::path dir = out / info.mission_id;
      for (const char* sub : {"lidar", "floor", "truth"}) fs::create_directories(dir / sub);
      if (c.rgbd_hz > 0) fs::create_directories(dir / "rgbd");
      missionlog::WriteMissionInfo(dir, info);
      const auto people = SimulateCrowd(layout, t0, t1, c.timezone, {},
                                        c.seed * 7919u + static_cast<unsigned>(mission_index));
      summary.people += static_cast<int>(people.size());
      Scenario scenario = MakeScenario(c, layout, t0, t1, rng);
      WriteStructureAndPeople(dir, layout, people, t0, t1);
      SensorRecorder recorder(dir, c, rig);
      Progress mission_progress(progress, progress_bar, info.mission_id,
                                static_cast<size_t>(t1 - t0), "s simulated");
      DriveMission(c, layout, people, t0, t1, &scenario, &recorder, &mission_progress);
      mission_progress.Update(static_cast<size_t>(t1 - t0));  // ends a redrawn line
      WriteScenarioTruth(dir, scenario, t1);
      summary.lidar_frames += recorder.lidar_frames();
      summary.floor_frames += recorder.floor_frames();
      summary.rgbd_frames += recorder.rgbd_frames();
      summary.scans += recorder.scans();
      summary.missions.push_back(dir);
      progress << "simulated " << info.mission_id << ": " << recorder.lidar_frames()
               << " lidar frames, " << recorder.floor_frames() << " floor frames, "
               << recorder.scans() << " laser scans, " << people.size() << " people\n";
    }
  }
  return summary;
}

}  // namespace cleanmap::sim
