// The records one mission is made of, as the robot reports them and the store keeps them. Times
// are UTC seconds since the Unix epoch; positions are map-frame metres (geometry/).
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geometry/grid_geometry.h"
#include "geometry/pose.h"
#include "maps/weekly_hours.h"

namespace cleanmap::maps {

struct Site {
  std::string id;
  std::string name;
  std::string timezone = "UTC";  // IANA name, e.g. Europe/Rome
  double cell_size = 0.2;        // metres
  int slot_minutes = 60;         // slot length; the period is always one week
  // When the site is open to the public, on its clocks; nullopt: not known (planning then takes
  // every hour as possibly open).
  std::optional<WeeklyHours> opening_hours = std::nullopt;
  // Floor-camera images are dropped once processed unless the site opts in to keeping them
  // (to train or audit the dirt detector, say): then they are kept this many days after they were
  // taken. 0: never kept.
  int floor_image_days = 0;
};

// A robot trajectory sample (geometry/pose.h): the store keeps a mission's poses as these.
using Pose = geometry::StampedPose;

struct TrackPoint {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
};

struct Track {
  std::string id;
  std::vector<TrackPoint> points;  // any order on input; stored sorted by t, unique t
};

struct DirtObservation {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double score = 0.0;  // detector novelty score (higher = more unusual)
  bool dirty = false;  // the detector's decision for this observation
  // How many of the cell's pixels the frame judged: the observation's vote in its pass's median
  // (a near view that sees the whole cell outweighs a far one of its edge). 1 when not known.
  int samples = 1;
};

// An object on the floor seen by the floor camera in one frame (map frame; for reports).
struct FloorObjectSighting {
  double t = 0.0;
  double x = 0.0;  // centre of its footprint
  double y = 0.0;
  double width = 0.0, length = 0.0;  // footprint along the floor camera's axes, m
  double height = 0.0;               // m
};

// A person seen by one detector in one frame, in the map frame.
struct Detection {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double probability = 1.0;
  // For range/bearing detectors, the sensor pose (map frame) it was measured from, so that the
  // tracker can apply the detector's polar noise model; NaN for detectors that report positions.
  double sensor_x = std::numeric_limits<double>::quiet_NaN();
  double sensor_y = std::numeric_limits<double>::quiet_NaN();
  double sensor_yaw = std::numeric_limits<double>::quiet_NaN();
  // What the detector saw of the person that stays the same minutes later, NaN where it could
  // not tell (perception/lidar/human_detector.h's Appearance): height above the floor (m) and the
  // median reflectivity of the legs' and the torso's returns.
  double height = std::numeric_limits<double>::quiet_NaN();
  double legs_reflectivity = std::numeric_limits<double>::quiet_NaN();
  double torso_reflectivity = std::numeric_limits<double>::quiet_NaN();
  bool has_sensor() const { return sensor_x == sensor_x; }
};

struct Mission {
  std::string id;
  std::string site_id;
  std::string robot;
  std::optional<double> start_t;
  std::optional<double> end_t;
  bool ended = false;
};

struct Zone {
  std::string name;
  std::vector<geometry::Position> polygon;  // map frame, at least 3 vertices, implicitly closed
};

// One floor-camera frame's images as the robot sent them (colour PNG; depth PNG, 16-bit mm), kept
// only where the site opts in (Site::floor_image_days).
struct FloorImage {
  Pose pose;  // the robot's, at the frame's time
  std::string color_png;
  std::string depth_png;
};

// Everything recorded for one mission, as imported from files or replayed.
struct MissionData {
  Mission mission;
  std::vector<Pose> poses;
  std::vector<Track> tracks;
  std::vector<DirtObservation> dirt;
  std::map<std::string, std::vector<Detection>> detections;  // by detector
  std::vector<FloorObjectSighting> floor_objects;
  std::vector<FloorImage> floor_images;  // stored only if the site keeps floor images
};

}  // namespace cleanmap::maps
