// The one ingest pipeline: how a sensor frame becomes map data, for every front end (the HTTP
// routes, `cleanmap replay` of mission logs). Each kind of frame goes through two stages:
//   Perceive*  pure perception of one frame (decoding done by the caller, detection, transform to
//              the map frame); thread-safe, so replay runs it ahead on a second thread;
//   Apply*     in time order per mission: the writer (store), the live tracker, online learning
//              and the static map.
// The one-call forms (LidarFrame, LaserScanFrame, FloorFrame) run both, as the routes do.
// Where the data goes is the MissionWriter's business (mission_writer.h); nothing else differs
// between a live mission and a replayed one.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "geometry/frames.h"
#include "mapstore/map_store.h"
#include "perception/floor/floor_pipeline.h"
#include "perception/laser/laser_scan.h"
#include "perception/laser/leg_detector.h"
#include "perception/lidar/human_detector.h"
#include "pipeline/lidar_models.h"
#include "pipeline/mission_tracking.h"
#include "pipeline/mission_writer.h"
#include "pipeline/online_learning.h"
#include "pipeline/pipeline_config.h"
#include "pipeline/rgbd_detections.h"
#include "pipeline/static_map_updater.h"

namespace cleanmap::pipeline {

struct PerceivedLidarFrame {
  double t = 0;
  geometry::Pose2D pose;
  Eigen::Isometry3d map_from_sensor = Eigen::Isometry3d::Identity();
  perception::LidarCloud cloud;               // kept for the static map
  std::vector<maps::Detection> people;        // map frame
  std::vector<LearningCandidate> candidates;  // every cluster after the volume filter
};

struct PerceivedScan {
  double t = 0;
  geometry::Pose2D pose;
  Eigen::Isometry3d map_from_laser = Eigen::Isometry3d::Identity();
  std::vector<perception::LegPerson> people;  // laser frame
  std::vector<maps::Detection> detections;    // map frame, "legs"
};

struct PerceivedRgbdFrame {
  double t = 0;
  geometry::Pose2D pose;
  Eigen::Isometry3d map_from_camera = Eigen::Isometry3d::Identity();
  perception::RgbdPeople people;  // camera frame
  RgbdDetections detections;      // map frame
};

// A floor frame's images as the robot sent them, for a site that keeps its floor images
// (maps::Site::floor_image_days); empty when they are not to be kept.
struct FloorPngs {
  std::string color;
  std::string depth;
};

struct PerceivedFloorFrame {
  double t = 0;
  geometry::Pose2D pose;
  perception::FloorPipelineConfig config;
  perception::PerceivedFloor perceived;  // the pure stage's output, consumed by ApplyFloor
  perception::FloorFrameResult result;   // after ApplyFloor: dirt, cells and objects (map frame)
  FloorPngs pngs;                        // handed to the writer by ApplyFloor
};

class FrameIngest {
 public:
  // Detectors load on first use; CheckDetectors() loads them now.
  FrameIngest(mapstore::MapStore& store, MissionWriter& writer, const PipelineConfig& config);

  const PipelineConfig& config() const { return config_; }
  // ModelUnavailable naming the detector whose model cannot be loaded.
  void CheckDetectors();
  std::shared_ptr<const perception::HumanDetector> LidarDetector();
  std::shared_ptr<const perception::LegDetector> LegDetector();
  std::shared_ptr<const perception::DepthTemplate> UpperBodyTemplate();

  // Raw mission data that needs no perception.
  void AddPoses(const std::string& mission, std::span<const maps::Pose> poses);
  void AddTracks(const std::string& mission, std::span<const maps::Track> tracks);
  void AddDirt(const std::string& mission, std::span<const maps::DirtObservation> dirt);
  // Detections of a configured detector (InvalidInput otherwise), on to the live tracker.
  void AddDetections(const std::string& mission, const std::string& detector,
                     std::span<const maps::Detection> detections);

  // `mount`: where the lidar sat on the robot (the configured mount unless a log says).
  // `structure` (if given): the site's fixed structure, whose returns people are not looked for
  // among (the frame keeps every return for the static map).
  PerceivedLidarFrame PerceiveLidar(double t, const geometry::Pose2D& pose,
                                    perception::LidarCloud cloud, const geometry::Extrinsics& mount,
                                    const maps::StructureGrid* structure = nullptr);
  // The structure of the mission's site for PerceiveLidar, as mapped when this was first asked
  // for the mission (null when config.subtract_structure is off). Kept until EndMission.
  std::shared_ptr<const maps::StructureGrid> LidarBackground(const std::string& mission_id,
                                                             const std::string& site_id);
  void ApplyLidar(const std::string& mission, const PerceivedLidarFrame& frame);
  PerceivedLidarFrame LidarFrame(const std::string& mission, double t, const geometry::Pose2D& pose,
                                 perception::LidarCloud cloud);

  PerceivedScan PerceiveScan(double t, const geometry::Pose2D& pose,
                             const perception::LaserScan& scan, const geometry::Extrinsics& mount);
  void ApplyScan(const std::string& mission, const PerceivedScan& scan);
  PerceivedScan LaserScanFrame(const std::string& mission, double t, const geometry::Pose2D& pose,
                               const perception::LaserScan& scan);

  // The forward camera's frame (its colour, if any, is read here and not kept): upper bodies and
  // leg pairs, stored and tracked as "upper_body" and "rgbd_legs" detections.
  PerceivedRgbdFrame PerceiveRgbd(double t, const geometry::Pose2D& pose,
                                  const perception::RgbdFrame& frame,
                                  const geometry::Extrinsics& mount);
  void ApplyRgbd(const std::string& mission, const PerceivedRgbdFrame& frame);
  PerceivedRgbdFrame RgbdFrame(const std::string& mission, double t, const geometry::Pose2D& pose,
                               const perception::RgbdFrame& frame);

  // The floor camera's settings for a mission: the configured camera (or `intrinsics`), the
  // mission's site's cell size. NotFound for an unknown mission.
  perception::FloorPipelineConfig FloorConfig(
      const std::string& mission, const std::optional<perception::CameraIntrinsics>& intrinsics,
      const std::optional<geometry::Extrinsics>& mount = std::nullopt);
  static PerceivedFloorFrame PerceiveFloor(double t, const perception::FloorFrame& frame,
                                           const perception::FloorPipelineConfig& config);
  // Dirt against the floor appearance model of the mission's site (one per site, learnt from all
  // its floor frames in time order, kept while the server runs), then the writer, with the
  // frame's PNGs if it has both (the store keeps them only if the site does).
  void ApplyFloor(const std::string& mission, PerceivedFloorFrame& frame);
  PerceivedFloorFrame FloorFrame(const std::string& mission, double t,
                                 const perception::FloorFrame& frame,
                                 const std::optional<perception::CameraIntrinsics>& intrinsics,
                                 FloorPngs pngs = {});

  // The tracker's trajectories of the mission's detections, the static map its site's scans
  // extended, and the end, in one transaction; then the live tracker and the learner let go of
  // the mission. Returns the trajectories.
  std::vector<maps::Track> EndMission(const std::string& mission, std::optional<double> end_t);

  MissionTracking& tracking() { return tracking_; }
  OnlineLearner& learner() { return learner_; }
  LidarModels& lidar_models() { return lidar_; }

 private:
  maps::Mission RequireMission(const std::string& mission);
  void ApplyLidar(const maps::Mission& mission, const PerceivedLidarFrame& frame);

  mapstore::MapStore& store_;
  MissionWriter& writer_;
  PipelineConfig config_;
  LidarModels lidar_;
  MissionTracking tracking_;
  OnlineLearner learner_;  // trains models into lidar_; declared after it, so it goes first
                           // and its destructor waits for a running round
  StaticMapUpdater static_maps_;
  struct SiteFloorModel {
    std::mutex mutex;
    perception::FloorAppearanceModel model;
  };
  SiteFloorModel& FloorModelOf(const std::string& site);

  std::mutex floor_models_mutex_;
  std::map<std::string, std::unique_ptr<SiteFloorModel>> floor_models_;
  std::mutex backgrounds_mutex_;
  std::map<std::string, std::shared_ptr<const maps::StructureGrid>> backgrounds_;  // by mission
  std::mutex leg_detector_mutex_;
  std::shared_ptr<const perception::LegDetector> leg_detector_;
  std::shared_ptr<const perception::DepthTemplate> upper_body_template_;
};

}  // namespace cleanmap::pipeline
