#include "pipeline/frame_ingest.h"

#include "common/errors.h"
#include "perception/lidar/background.h"
#include "pipeline/leg_detections.h"

namespace cleanmap::pipeline {
namespace {

// The detector's floor defaults to where the configured mount puts it (a log may say otherwise
// per frame, PerceiveLidar).
perception::HumanDetectorConfig LidarOnMount(perception::HumanDetectorConfig lidar,
                                             const geometry::Extrinsics& mount) {
  lidar.ground.sensor_height = static_cast<float>(mount.translation.z());
  return lidar;
}

}  // namespace

FrameIngest::FrameIngest(mapstore::MapStore& store, MissionWriter& writer,
                         const PipelineConfig& config)
    : store_(store),
      writer_(writer),
      config_(config),
      lidar_(store, LidarOnMount(config.lidar, config.lidar_mount), config.learning.keep_models),
      tracking_(writer, config.tracking),
      learner_(config.learning, perception::FeatureCount(config.lidar.layout), lidar_),
      static_maps_(store, config.static_map, config.static_map_every) {
  tracking_.SetStructureSource([this](const std::string& mission) {
    const StructureFilterConfig& filter = tracking_.config().structure;
    return static_maps_.Structure(RequireMission(mission).site_id, filter.min_extent_m,
                                  filter.max_free_share);
  });
}

void FrameIngest::CheckDetectors() {
  LidarDetector();
  LegDetector();
  UpperBodyTemplate();
}

std::shared_ptr<const perception::HumanDetector> FrameIngest::LidarDetector() {
  return lidar_.Detector();
}

std::shared_ptr<const perception::LegDetector> FrameIngest::LegDetector() {
  std::lock_guard lock(leg_detector_mutex_);
  if (!leg_detector_) {
    try {
      leg_detector_ = std::make_shared<const perception::LegDetector>(config_.legs);
    } catch (const InvalidInput& e) {
      throw ModelUnavailable(std::string("2D-laser leg detector: ") + e.what(),
                             "detector-unavailable");
    }
  }
  return leg_detector_;
}

std::shared_ptr<const perception::DepthTemplate> FrameIngest::UpperBodyTemplate() {
  std::lock_guard lock(leg_detector_mutex_);
  if (!upper_body_template_) {
    try {
      upper_body_template_ = std::make_shared<const perception::DepthTemplate>(
          perception::ReadUpperBodyTemplate(config_.upper_body_template));
    } catch (const InvalidInput& e) {
      throw ModelUnavailable(std::string("RGB-D upper-body detector: ") + e.what(),
                             "detector-unavailable");
    }
  }
  return upper_body_template_;
}

maps::Mission FrameIngest::RequireMission(const std::string& mission) {
  auto m = writer_.FindMission(mission);
  if (!m) throw NotFound("no mission '" + mission + "'", "mission-not-found");
  return *m;
}

void FrameIngest::AddPoses(const std::string& mission, std::span<const maps::Pose> poses) {
  writer_.AddPoses(mission, poses);
}

void FrameIngest::AddTracks(const std::string& mission, std::span<const maps::Track> tracks) {
  writer_.AddTracks(mission, tracks);
}

void FrameIngest::AddDirt(const std::string& mission, std::span<const maps::DirtObservation> dirt) {
  writer_.AddDirt(mission, dirt);
}

void FrameIngest::AddDetections(const std::string& mission, const std::string& detector,
                                std::span<const maps::Detection> detections) {
  tracking_.Validate(detector, detections);
  writer_.AddDetections(mission, detector, detections);  // committed before the tracker sees it
  tracking_.OnDetections(mission, detector, detections);
}

std::shared_ptr<const maps::StructureGrid> FrameIngest::LidarBackground(
    const std::string& mission_id, const std::string& site_id) {
  if (!config_.subtract_structure) return nullptr;
  std::lock_guard lock(backgrounds_mutex_);
  if (const auto it = backgrounds_.find(mission_id); it != backgrounds_.end()) return it->second;
  // Missions a client began and never ended must not hold a grid each forever.
  if (backgrounds_.size() >= config_.tracking.max_live_missions) backgrounds_.clear();
  const StructureFilterConfig& filter = tracking_.config().structure;
  auto background = std::make_shared<const maps::StructureGrid>(
      // A map stored before the column counts were says where it is occupied, not how often it
      // was seen through: taking that out would take out wherever someone once stood.
      static_maps_.Structure(site_id, filter.min_extent_m, filter.max_free_share,
                             /*uncounted=*/false));
  backgrounds_.emplace(mission_id, background);
  return background;
}

PerceivedLidarFrame FrameIngest::PerceiveLidar(double t, const geometry::Pose2D& pose,
                                               perception::LidarCloud cloud,
                                               const geometry::Extrinsics& mount,
                                               const maps::StructureGrid* structure) {
  PerceivedLidarFrame frame;
  frame.t = t;
  frame.pose = pose;
  frame.map_from_sensor = geometry::MapFromSensor(pose, mount);
  const auto sensor_height = static_cast<float>(mount.translation.z());
  const bool subtract = structure != nullptr && !structure->empty();
  perception::LidarCloud off_structure;
  if (subtract) {
    off_structure = perception::WithoutStructure(
        cloud, frame.map_from_sensor,
        [structure, margin = config_.structure_margin_m](double x, double y) {
          return structure->Near(x, y, margin);
        });
  }
  const perception::LidarCloud& searched = subtract ? off_structure : cloud;
  for (const auto& c : LidarDetector()->Candidates(searched, sensor_height)) {
    const Eigen::Vector3d p = frame.map_from_sensor * c.centroid.cast<double>();
    frame.candidates.push_back({c.features, p.x(), p.y()});
    if (!c.is_person) continue;
    maps::Detection person{t, p.x(), p.y(), p.z(), c.probability};
    person.height = c.appearance.height;
    person.legs_reflectivity = c.appearance.legs_reflectivity;
    person.torso_reflectivity = c.appearance.torso_reflectivity;
    frame.people.push_back(person);
  }
  frame.cloud = std::move(cloud);
  return frame;
}

void FrameIngest::ApplyLidar(const std::string& mission, const PerceivedLidarFrame& frame) {
  ApplyLidar(RequireMission(mission), frame);
}

void FrameIngest::ApplyLidar(const maps::Mission& m, const PerceivedLidarFrame& frame) {
  const std::string& mission = m.id;
  const maps::Pose robot = maps::Pose::At(frame.t, frame.pose);
  writer_.AddSensorFrame(mission, "lidar", robot, frame.people);
  if (static_maps_.WantsFrame(m.site_id)) {
    static_maps_.AddScan(m.site_id, perception::StaticMapPoints(frame.cloud, frame.map_from_sensor),
                         frame.map_from_sensor.translation());
  }
  tracking_.OnDetections(mission, "lidar", frame.people);
  learner_.AddFrame(mission, frame.t, frame.candidates);
}

PerceivedLidarFrame FrameIngest::LidarFrame(const std::string& mission, double t,
                                            const geometry::Pose2D& pose,
                                            perception::LidarCloud cloud) {
  const maps::Mission m = RequireMission(mission);  // before the detector runs
  const auto structure = LidarBackground(m.id, m.site_id);
  PerceivedLidarFrame frame =
      PerceiveLidar(t, pose, std::move(cloud), config_.lidar_mount, structure.get());
  ApplyLidar(m, frame);
  return frame;
}

PerceivedScan FrameIngest::PerceiveScan(double t, const geometry::Pose2D& pose,
                                        const perception::LaserScan& scan,
                                        const geometry::Extrinsics& mount) {
  PerceivedScan out;
  out.t = t;
  out.pose = pose;
  out.map_from_laser = geometry::MapFromSensor(pose, mount);
  out.people = LegDetector()->DetectPeople(scan);
  out.detections = LegDetectionsInMap(out.people, out.map_from_laser, t);
  return out;
}

// The writer refuses an unknown mission (NotFound) before the tracker sees anything.
void FrameIngest::ApplyScan(const std::string& mission, const PerceivedScan& scan) {
  const maps::Pose robot = maps::Pose::At(scan.t, scan.pose);
  writer_.AddSensorFrame(mission, "legs", robot, scan.detections);
  tracking_.OnDetections(mission, "legs", scan.detections);
}

PerceivedScan FrameIngest::LaserScanFrame(const std::string& mission, double t,
                                          const geometry::Pose2D& pose,
                                          const perception::LaserScan& scan) {
  RequireMission(mission);  // before the detector runs
  PerceivedScan out = PerceiveScan(t, pose, scan, config_.laser_mount);
  ApplyScan(mission, out);
  return out;
}

PerceivedRgbdFrame FrameIngest::PerceiveRgbd(double t, const geometry::Pose2D& pose,
                                             const perception::RgbdFrame& frame,
                                             const geometry::Extrinsics& mount) {
  PerceivedRgbdFrame out;
  out.t = t;
  out.pose = pose;
  out.map_from_camera = geometry::MapFromSensor(pose, mount);
  out.people = perception::DetectRgbdPeople(frame, *UpperBodyTemplate(), config_.rgbd);
  out.detections = RgbdDetectionsInMap(out.people, out.map_from_camera, t, config_.rgbd);
  return out;
}

void FrameIngest::ApplyRgbd(const std::string& mission, const PerceivedRgbdFrame& frame) {
  const maps::Pose robot = maps::Pose::At(frame.t, frame.pose);
  writer_.AddSensorFrame(mission, "upper_body", robot, frame.detections.upper_bodies);
  writer_.AddDetections(mission, "rgbd_legs", frame.detections.legs);
  tracking_.OnDetections(mission, "upper_body", frame.detections.upper_bodies);
  tracking_.OnDetections(mission, "rgbd_legs", frame.detections.legs);
}

PerceivedRgbdFrame FrameIngest::RgbdFrame(const std::string& mission, double t,
                                          const geometry::Pose2D& pose,
                                          const perception::RgbdFrame& frame) {
  RequireMission(mission);  // before the detectors run
  PerceivedRgbdFrame out = PerceiveRgbd(t, pose, frame, config_.rgbd_mount);
  ApplyRgbd(mission, out);
  return out;
}

perception::FloorPipelineConfig FrameIngest::FloorConfig(
    const std::string& mission, const std::optional<perception::CameraIntrinsics>& intrinsics,
    const std::optional<geometry::Extrinsics>& mount) {
  perception::FloorPipelineConfig floor = config_.floor;
  if (intrinsics) floor.intrinsics = *intrinsics;
  if (mount) floor.extrinsics = *mount;
  floor.cell_size_m = store_.GetSite(RequireMission(mission).site_id).cell_size;
  return floor;
}

PerceivedFloorFrame FrameIngest::PerceiveFloor(double t, const perception::FloorFrame& frame,
                                               const perception::FloorPipelineConfig& config) {
  return {t, frame.pose, config, perception::PerceiveFloorFrame(frame, config), {}, {}};
}

FrameIngest::SiteFloorModel& FrameIngest::FloorModelOf(const std::string& site) {
  std::lock_guard lock(floor_models_mutex_);
  auto& model = floor_models_[site];
  if (!model) {
    model = std::make_unique<SiteFloorModel>();
    model->model = perception::FloorAppearanceModel(config_.floor.dirt.appearance);
  }
  return *model;
}

void FrameIngest::ApplyFloor(const std::string& mission, PerceivedFloorFrame& frame) {
  {
    SiteFloorModel& site = FloorModelOf(RequireMission(mission).site_id);
    std::lock_guard lock(site.mutex);
    frame.result =
        perception::DecideFloorDirt(std::move(frame.perceived), frame.config, &site.model);
  }
  std::vector<maps::DirtObservation> cells;
  cells.reserve(frame.result.cells.size());
  for (const auto& c : frame.result.cells) {
    cells.push_back({frame.t, c.x, c.y, c.score, c.dirty, c.pixels});
  }
  std::vector<maps::FloorObjectSighting> objects;
  for (const auto& o : frame.result.objects) {
    objects.push_back({frame.t, o.x, o.y, o.width_m, o.length_m, o.height_m});
  }
  const maps::Pose robot = maps::Pose::At(frame.t, frame.pose);
  if (frame.pngs.color.empty() || frame.pngs.depth.empty()) {
    writer_.AddFloorFrame(mission, robot, cells, objects, nullptr);
    return;
  }
  const maps::FloorImage image{robot, std::move(frame.pngs.color), std::move(frame.pngs.depth)};
  frame.pngs = {};
  writer_.AddFloorFrame(mission, robot, cells, objects, &image);
}

PerceivedFloorFrame FrameIngest::FloorFrame(
    const std::string& mission, double t, const perception::FloorFrame& frame,
    const std::optional<perception::CameraIntrinsics>& intrinsics, FloorPngs pngs) {
  PerceivedFloorFrame out = PerceiveFloor(t, frame, FloorConfig(mission, intrinsics));
  out.pngs = std::move(pngs);
  ApplyFloor(mission, out);
  return out;
}

std::vector<maps::Track> FrameIngest::EndMission(const std::string& mission,
                                                 std::optional<double> end_t) {
  const maps::Mission m = RequireMission(mission);
  const StructureFilterConfig& filter = tracking_.config().structure;
  const maps::StructureGrid structure =
      filter.enabled ? static_maps_.Structure(m.site_id, filter.min_extent_m, filter.max_free_share)
                     : maps::StructureGrid();
  const std::vector<maps::Track> tracks = tracking_.Trajectories(mission, &structure);
  // The static map goes in with the end: the mission's layers see what its own scans mapped.
  const auto pending = static_maps_.Changed(m.site_id, store_.GetSite(m.site_id).cell_size);
  writer_.EndMission(mission, end_t, tracks, pending ? &pending->map : nullptr);
  if (pending) static_maps_.Stored(m.site_id, pending->scans);
  tracking_.Forget(mission);
  learner_.EndMission(mission);
  std::lock_guard lock(backgrounds_mutex_);
  backgrounds_.erase(mission);
  return tracks;
}

}  // namespace cleanmap::pipeline
