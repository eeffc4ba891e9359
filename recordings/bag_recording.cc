#include "recordings/bag_recording.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/time_format.h"
#include "perception/floor/image_io.h"
#include "recordings/ros_bag_file.h"

namespace cleanmap::recordings {
namespace {

using missionlog::RecordedFrame;
using missionlog::Sensor;

// The first candidate the bag has with a message type the sensor takes.
std::string FirstPresent(const RosBagFile& bag, const std::vector<std::string>& candidates,
                         std::initializer_list<const char*> types) {
  for (const std::string& topic : candidates) {
    const std::string type = bag.TypeOf(topic);
    for (const char* accepted : types) {
      if (type == accepted) return topic;
    }
  }
  return "";
}

constexpr const char* kImage = "sensor_msgs/Image";
constexpr const char* kCompressed = "sensor_msgs/CompressedImage";
constexpr const char* kCameraInfo = "sensor_msgs/CameraInfo";

std::string FirstFrame(const RosBagFile& bag, const std::vector<std::string>& candidates) {
  for (const std::string& frame : candidates) {
    if (bag.HasFrame(frame)) return frame;
  }
  return "";
}

Eigen::Isometry3d ToIsometry(const RosTransform& t) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = Eigen::Quaterniond(t.qw, t.qx, t.qy, t.qz).normalized().toRotationMatrix();
  m.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  return m;
}

// Roll, pitch and yaw of R = Rz(yaw) Ry(pitch) Rx(roll), as frames.h composes them.
geometry::Extrinsics ToExtrinsics(const Eigen::Isometry3d& m) {
  const Eigen::Matrix3d& r = m.linear();
  geometry::Extrinsics e;
  e.translation = m.translation();
  e.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  if (std::abs(r(2, 0)) > 1.0 - 1e-9) {
    // Looking straight down or up (a floor camera): roll and yaw turn about the same axis, so
    // all of it is yaw.
    e.roll = 0;
    e.yaw = std::atan2(-r(0, 1), r(1, 1));
  } else {
    e.roll = std::atan2(r(2, 1), r(2, 2));
    e.yaw = std::atan2(r(1, 0), r(0, 0));
  }
  return e;
}

double YawOf(const RosTransform& t) {
  return std::atan2(2.0 * (t.qw * t.qz + t.qx * t.qy), 1.0 - 2.0 * (t.qy * t.qy + t.qz * t.qz));
}

// For each message of `first`, the nearest message of `second` within `window` seconds (-1 for
// none), one to one: where two messages of `first` have the same nearest partner (a colour stream
// twice as fast as its depth), the closer one gets it. Both are in time order.
std::vector<long> NearestPartners(const std::vector<BagMessage>& first,
                                  const std::vector<BagMessage>& second, double window) {
  std::vector<long> partners(first.size(), -1);
  std::vector<long> taken_by(second.size(), -1);
  size_t j = 0;
  for (size_t i = 0; i < first.size(); ++i) {
    while (j + 1 < second.size() &&
           std::abs(second[j + 1].t - first[i].t) <= std::abs(second[j].t - first[i].t)) {
      ++j;
    }
    if (j >= second.size() || std::abs(second[j].t - first[i].t) > window) continue;
    const long rival = taken_by[j];
    if (rival >= 0) {
      if (std::abs(first[static_cast<size_t>(rival)].t - second[j].t) <=
          std::abs(first[i].t - second[j].t)) {
        continue;
      }
      partners[static_cast<size_t>(rival)] = -1;
    }
    partners[i] = static_cast<long>(j);
    taken_by[j] = static_cast<long>(i);
  }
  return partners;
}

}  // namespace

BagRecording::BagRecording(const std::string& path, const BagOptions& options)
    : path_(path), options_(options), bag_(std::make_unique<RosBagFile>(path)) {
  ChooseTopics();
  if (chosen_.lidar.empty() && chosen_.laser.empty() && chosen_.rgbd_depth.empty() &&
      (chosen_.floor_color.empty() || chosen_.floor_depth.empty())) {
    problem_ =
        "the bag has none of the sensor topics cleanmap reads (bag-info lists its "
        "topics; --topics maps them)";
    if (options.require_sensor_topic) throw InvalidInput(path + ": " + problem_);
  }
  Index();
  PairFrames();
  ReadInfo();
  ReadPoses();
  ReadMounts();
}

BagRecording::~BagRecording() = default;

void BagRecording::ChooseTopics() {
  const BagTopics& t = options_.topics;
  const RosBagFile& bag = *bag_;
  chosen_ = {FirstPresent(bag, t.lidar, {"sensor_msgs/PointCloud2"}),
             FirstPresent(bag, t.laser, {"sensor_msgs/LaserScan"}),
             FirstPresent(bag, t.rgbd_depth, {kImage, kCompressed}),
             FirstPresent(bag, t.rgbd_color, {kImage, kCompressed}),
             FirstPresent(bag, t.rgbd_info, {kCameraInfo}),
             FirstPresent(bag, t.floor_color, {kImage, kCompressed}),
             FirstPresent(bag, t.floor_depth, {kImage, kCompressed}),
             FirstPresent(bag, t.floor_info, {kCameraInfo}),
             FirstPresent(bag, t.odometry, {"nav_msgs/Odometry"}),
             FirstPresent(bag, t.mission, {"std_msgs/String"})};
}

void BagRecording::Index() {
  BagIndexRequest request;
  for (const std::string* topic :
       {&chosen_.lidar, &chosen_.laser, &chosen_.rgbd_depth, &chosen_.rgbd_color,
        &chosen_.floor_color, &chosen_.floor_depth}) {
    if (!topic->empty()) request.sensor_topics.insert(*topic);
  }
  request.tf_topics.insert(options_.topics.tf.begin(), options_.topics.tf.end());
  request.static_tf_topics.insert(options_.topics.tf_static.begin(),
                                  options_.topics.tf_static.end());
  if (!chosen_.odometry.empty()) request.odometry_topics.insert(chosen_.odometry);
  for (const std::string* topic : {&chosen_.rgbd_info, &chosen_.floor_info}) {
    if (!topic->empty()) request.camera_info_topics.insert(*topic);
  }
  if (!chosen_.mission.empty()) request.string_topics.insert(chosen_.mission);
  bag_->Index(request);
}

void BagRecording::PairFrames() {
  const double window = options_.pairing_window_s;
  if (!chosen_.floor_color.empty() && !chosen_.floor_depth.empty()) {
    const auto& color = bag_->Messages(chosen_.floor_color);
    const auto partners = NearestPartners(color, bag_->Messages(chosen_.floor_depth), window);
    for (size_t i = 0; i < color.size(); ++i) {
      // A floor frame needs both images; its time is the colour's, as the robot uploads it.
      if (partners[i] >= 0)
        floor_.push_back({color[i].t, static_cast<size_t>(partners[i]), static_cast<long>(i)});
    }
  }
  if (!chosen_.rgbd_depth.empty()) {
    const auto& depth = bag_->Messages(chosen_.rgbd_depth);
    std::vector<long> partners(depth.size(), -1);
    if (!chosen_.rgbd_color.empty()) {
      partners = NearestPartners(depth, bag_->Messages(chosen_.rgbd_color), window);
    }
    for (size_t i = 0; i < depth.size(); ++i) rgbd_.push_back({depth[i].t, i, partners[i]});
  }
}

void BagRecording::ReadInfo() {
  if (const auto text = bag_->FirstString(chosen_.mission)) {
    info_ = missionlog::ParseMissionInfo(*text, path_ + ": " + chosen_.mission);
    has_mission_record_ = true;
  } else {
    info_.site.id = info_.site.name = options_.site_id;
    info_.robot = options_.robot;
    info_.mission_id = options_.mission_id.empty() ? std::filesystem::path(path_).stem().string()
                                                   : options_.mission_id;
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (const RecordedFrame& f : Frames()) {
      first = std::min(first, f.t);
      last = std::max(last, f.t);
    }
    if (!std::isfinite(first) && !options_.require_sensor_topic) {
      for (const BagTopicStats& t : bag_->Topics()) {  // what bag-info can still say
        first = std::min(first, t.first);
        last = std::max(last, t.last);
      }
    }
    if (!std::isfinite(first)) throw InvalidInput(path_ + ": the bag's sensor topics are empty");
    info_.start_t = first;
    info_.end_t = last;
  }
  if (!has_mission_record_) {
    info_.floor_intrinsics = options_.floor_intrinsics;
    info_.rgbd_intrinsics = options_.rgbd_intrinsics;
  }
  if (const auto k = bag_->Intrinsics(chosen_.floor_info)) info_.floor_intrinsics = *k;
  if (const auto k = bag_->Intrinsics(chosen_.rgbd_info)) info_.rgbd_intrinsics = *k;
}

void BagRecording::ReadPoses() {
  map_frame_ = FirstFrame(*bag_, options_.topics.map_frames);
  base_frame_ = FirstFrame(*bag_, options_.topics.base_frames);
  if (!map_frame_.empty() && !base_frame_.empty()) {
    // A pose at each time the robot moved in the tree: the nearest link above the base that is
    // published over time (base_footprint -> base_link is often static).
    std::string moving = base_frame_;
    while (bag_->TfTimes(moving).empty() && moving != map_frame_) {
      const auto parent = bag_->Parent(moving);
      if (!parent) break;
      moving = *parent;
    }
    for (const double t : bag_->TfTimes(moving)) {
      if (const auto m = bag_->Lookup(map_frame_, base_frame_, t)) {
        poses_.push_back({t, m->x, m->y, YawOf(*m)});
      }
    }
  }
  if (!poses_.empty()) {
    pose_source_ = "tf " + map_frame_ + " -> " + base_frame_;
    return;
  }
  if (!chosen_.odometry.empty()) {
    for (const BagPose& p : bag_->Odometry(chosen_.odometry)) {
      poses_.push_back({p.t, p.x, p.y, p.yaw});
    }
  }
  if (!poses_.empty()) {
    pose_source_ = "odometry " + chosen_.odometry;
    return;
  }
  // A fixed sensor (the leg_tracker bags, a lidar on a tripod): the robot stands at the origin.
  pose_source_ = "none: the robot stands at the map origin";
  poses_ = {{info_.start_t, 0, 0, 0}, {info_.end_t, 0, 0, 0}};
}

geometry::Extrinsics BagRecording::MountOf(const std::string& sensor, const std::string& frame,
                                           const geometry::Extrinsics& recorded, bool has_record,
                                           const geometry::Extrinsics& fallback) {
  if (!base_frame_.empty() && !frame.empty() && bag_->HasFrame(frame)) {
    if (const auto m = bag_->Lookup(base_frame_, frame, 0)) {  // mounts stay put: the latest
      Eigen::Isometry3d robot_from_sensor = ToIsometry(*m);
      if (frame.find("optical") != std::string::npos) {
        // The image's frame is the optical one (z forward); cleanmap's mount is the body's.
        robot_from_sensor.linear() =
            robot_from_sensor.linear() * perception::BodyFromOptical().transpose();
      }
      mount_sources_.push_back({sensor, "tf " + base_frame_ + " -> " + frame});
      return ToExtrinsics(robot_from_sensor);
    }
  }
  mount_sources_.push_back({sensor, has_record ? "the mission record" : "the configuration"});
  return has_record ? recorded : fallback;
}

void BagRecording::ReadMounts() {
  const bool record = has_mission_record_;
  auto frame_of = [&](const std::string& topic) {
    const auto& messages = bag_->Messages(topic);
    return messages.empty() ? std::string() : messages.front().frame;
  };
  if (!chosen_.lidar.empty()) {
    info_.lidar_mount =
        MountOf("lidar", frame_of(chosen_.lidar), info_.lidar_mount, record, options_.lidar_mount);
  }
  if (!chosen_.laser.empty()) {
    info_.laser_mount =
        MountOf("laser", frame_of(chosen_.laser), info_.laser_mount.value_or(options_.laser_mount),
                record && info_.laser_mount, options_.laser_mount);
  }
  if (!floor_.empty()) {
    info_.floor_mount = MountOf("floor_camera", frame_of(chosen_.floor_depth), info_.floor_mount,
                                record, options_.floor_mount);
  }
  if (!rgbd_.empty()) {
    info_.rgbd_mount = MountOf("forward_camera", frame_of(chosen_.rgbd_depth),
                               info_.rgbd_mount.value_or(options_.rgbd_mount),
                               record && info_.rgbd_mount, options_.rgbd_mount);
  }
}

std::vector<RecordedFrame> BagRecording::Frames() const {
  std::vector<RecordedFrame> frames;
  const auto& lidar = bag_->Messages(chosen_.lidar);
  for (size_t k = 0; k < lidar.size(); ++k) frames.push_back({lidar[k].t, Sensor::kLidar, k});
  for (size_t k = 0; k < floor_.size(); ++k) frames.push_back({floor_[k].t, Sensor::kFloor, k});
  const auto& laser = bag_->Messages(chosen_.laser);
  for (size_t k = 0; k < laser.size(); ++k) frames.push_back({laser[k].t, Sensor::kLaser, k});
  for (size_t k = 0; k < rgbd_.size(); ++k) frames.push_back({rgbd_[k].t, Sensor::kRgbd, k});
  return frames;
}

perception::LidarCloud BagRecording::ReadLidar(size_t index) {
  return bag_->ReadCloud(chosen_.lidar, index);
}

perception::LaserScan BagRecording::ReadScan(size_t index) {
  return bag_->ReadScan(chosen_.laser, index);
}

missionlog::RecordedRgbdImages BagRecording::ReadRgbd(size_t index) {
  const Pair& p = rgbd_.at(index);
  missionlog::RecordedRgbdImages images;
  images.depth = bag_->ReadDepth(chosen_.rgbd_depth, p.depth);
  if (p.color >= 0) {
    images.color = bag_->ReadColor(chosen_.rgbd_color, static_cast<size_t>(p.color), nullptr);
  }
  return images;
}

missionlog::RecordedFloorImages BagRecording::ReadFloor(size_t index, bool keep_png) {
  const Pair& p = floor_.at(index);
  missionlog::RecordedFloorImages images;
  std::string compressed;
  images.color = bag_->ReadColor(chosen_.floor_color, static_cast<size_t>(p.color), &compressed);
  images.depth = bag_->ReadDepth(chosen_.floor_depth, p.depth);
  if (keep_png) {
    // Kept as recorded when the bag holds a PNG; a raw image is kept as a PNG of itself.
    const bool png = compressed.size() > 8 && compressed.compare(1, 3, "PNG") == 0;
    images.color_png = png ? std::move(compressed) : perception::EncodePng(images.color);
    images.depth_png = perception::EncodePng(images.depth);
  }
  return images;
}

std::string BagRecording::DescribeJson() const {
  using nlohmann::json;
  json topics = json::array();
  for (const BagTopicStats& t : bag_->Topics()) {
    topics.push_back({{"topic", t.topic},
                      {"type", t.type},
                      {"count", t.count},
                      {"first", FormatRfc3339(t.first)},
                      {"last", FormatRfc3339(t.last)}});
  }
  auto topic = [](const std::string& t) { return t.empty() ? json(nullptr) : json(t); };
  json mounts = json::object();
  for (const auto& [sensor, source] : mount_sources_) mounts[sensor] = source;
  return json{{"bag", path_},
              {"mission", info_.mission_id},
              {"site", info_.site.id},
              {"mission_record", has_mission_record_},
              {"problem", problem_.empty() ? json(nullptr) : json(problem_)},
              {"start", FormatRfc3339(info_.start_t)},
              {"end", FormatRfc3339(info_.end_t)},
              {"seconds", info_.end_t - info_.start_t},
              {"topics", topics},
              {"mapping",
               {{"lidar", topic(chosen_.lidar)},
                {"laser", topic(chosen_.laser)},
                {"rgbd_depth", topic(chosen_.rgbd_depth)},
                {"rgbd_color", topic(chosen_.rgbd_color)},
                {"floor_color", topic(chosen_.floor_color)},
                {"floor_depth", topic(chosen_.floor_depth)},
                {"odometry", topic(chosen_.odometry)},
                {"mission", topic(chosen_.mission)},
                {"map_frame", topic(map_frame_)},
                {"base_frame", topic(base_frame_)}}},
              {"frames",
               {{"lidar", bag_->Messages(chosen_.lidar).size()},
                {"laser", bag_->Messages(chosen_.laser).size()},
                {"floor", floor_.size()},
                {"rgbd", rgbd_.size()}}},
              {"poses", {{"source", pose_source_}, {"count", poses_.size()}}},
              {"mounts", mounts}}
      .dump(2);
}

}  // namespace cleanmap::recordings
