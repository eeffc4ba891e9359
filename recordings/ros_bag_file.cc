#include "recordings/ros_bag_file.h"

#include <cv_bridge/cv_bridge.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/String.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "common/errors.h"
#include "perception/floor/image_io.h"

namespace cleanmap::recordings {
namespace {

double Seconds(const ros::Time& t) { return t.toSec(); }

// The header's stamp, or the record time when the publisher left it zero.
double StampOr(const ros::Time& stamp, const ros::Time& recorded) {
  return stamp.isZero() ? Seconds(recorded) : Seconds(stamp);
}

// A message's std_msgs/Header, which every stamped message starts with, read from its bytes
// (which also makes the bag decompress and check the chunk holding it).
std_msgs::Header HeaderOf(const rosbag::MessageInstance& m, std::vector<uint8_t>* buffer) {
  buffer->resize(m.size());
  ros::serialization::OStream out(buffer->data(), static_cast<uint32_t>(buffer->size()));
  m.write(out);
  std_msgs::Header header;
  ros::serialization::IStream in(buffer->data(), static_cast<uint32_t>(buffer->size()));
  ros::serialization::deserialize(in, header);
  return header;
}

// sensor_msgs' readPointCloud2BufferValue dereferences a cast pointer, which is undefined for a
// field at an unaligned offset (a float64 after a float32, say); memcpy reads any layout.
template <typename T>
double ReadAs(const uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return static_cast<double>(value);
}

double ReadField(const uint8_t* p, uint8_t datatype) {
  using sensor_msgs::PointField;
  switch (datatype) {
    case PointField::INT8:
      return ReadAs<int8_t>(p);
    case PointField::UINT8:
      return ReadAs<uint8_t>(p);
    case PointField::INT16:
      return ReadAs<int16_t>(p);
    case PointField::UINT16:
      return ReadAs<uint16_t>(p);
    case PointField::INT32:
      return ReadAs<int32_t>(p);
    case PointField::UINT32:
      return ReadAs<uint32_t>(p);
    case PointField::FLOAT32:
      return ReadAs<float>(p);
    case PointField::FLOAT64:
      return ReadAs<double>(p);
    default:
      return 0;
  }
}

const sensor_msgs::PointField* FindField(const sensor_msgs::PointCloud2& cloud,
                                         std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const auto& f : cloud.fields) {
      if (f.name == name) return &f;
    }
  }
  return nullptr;
}

// The field fits in every point and is one value of a known type.
void CheckField(const sensor_msgs::PointField& f, const sensor_msgs::PointCloud2& cloud,
                const std::string& what) {
  const int size = ::sizeOfPointField(f.datatype);
  if (size == 0 || f.offset + static_cast<uint64_t>(size) > cloud.point_step) {
    throw InvalidInput(what + ": field " + f.name + " does not fit in a point of " +
                       std::to_string(cloud.point_step) + " bytes");
  }
}

perception::LidarCloud ToCloud(const sensor_msgs::PointCloud2& msg, const std::string& what) {
  const sensor_msgs::PointField* x = FindField(msg, {"x"});
  const sensor_msgs::PointField* y = FindField(msg, {"y"});
  const sensor_msgs::PointField* z = FindField(msg, {"z"});
  const sensor_msgs::PointField* i = FindField(msg, {"intensity", "i", "reflectivity"});
  if (!x || !y || !z) throw InvalidInput(what + ": a PointCloud2 needs x, y and z fields");
  if (msg.is_bigendian) throw InvalidInput(what + ": big-endian point clouds are not read");
  for (const auto* f : {x, y, z, i}) {
    if (f) CheckField(*f, msg, what);
  }
  const uint64_t rows = msg.height, cols = msg.width;
  if (rows * cols > 0 && (msg.row_step < cols * msg.point_step ||
                          msg.data.size() < (rows - 1) * msg.row_step + cols * msg.point_step)) {
    throw InvalidInput(what + ": the PointCloud2's data is shorter than its width and height");
  }
  perception::LidarCloud cloud;
  cloud.reserve(rows * cols);
  for (uint64_t r = 0; r < rows; ++r) {
    const uint8_t* row = msg.data.data() + r * msg.row_step;
    for (uint64_t c = 0; c < cols; ++c) {
      const uint8_t* p = row + c * msg.point_step;
      const perception::LidarPoint point{
          static_cast<float>(ReadField(p + x->offset, x->datatype)),
          static_cast<float>(ReadField(p + y->offset, y->datatype)),
          static_cast<float>(ReadField(p + z->offset, z->datatype)),
          i ? static_cast<float>(ReadField(p + i->offset, i->datatype)) : 0.0f};
      if (std::isfinite(point.x) && std::isfinite(point.y) && std::isfinite(point.z)) {
        cloud.push_back(point);
      }
    }
  }
  return cloud;
}

perception::LaserScan ToScan(const sensor_msgs::LaserScan& msg, double t, const std::string& what) {
  if (msg.ranges.empty() || !std::isfinite(msg.angle_min) || !std::isfinite(msg.angle_increment) ||
      msg.angle_increment == 0) {
    throw InvalidInput(what + ": a LaserScan needs ranges and a non-zero angle increment");
  }
  perception::LaserScan scan;
  scan.t = t;
  scan.angle_min = msg.angle_min;
  scan.angle_increment = msg.angle_increment;
  scan.range_min = msg.range_min;
  scan.range_max = msg.range_max;
  scan.ranges = msg.ranges;
  return scan;
}

// The size a raw image claims, bounded like an upload's, and its data long enough for it.
void CheckImage(const sensor_msgs::Image& msg, const std::string& what) {
  if (msg.width == 0 || msg.height == 0 || msg.width > perception::kMaxImageSide ||
      msg.height > perception::kMaxImageSide ||
      static_cast<uint64_t>(msg.width) * msg.height > perception::kMaxImagePixels) {
    throw InvalidInput(what + ": an image of " + std::to_string(msg.width) + "x" +
                       std::to_string(msg.height) + " pixels is empty or too large");
  }
  int bytes = 0;
  try {
    bytes = sensor_msgs::image_encodings::numChannels(msg.encoding) *
            sensor_msgs::image_encodings::bitDepth(msg.encoding) / 8;
  } catch (const std::exception&) {
    throw InvalidInput(what + ": unknown image encoding \"" + msg.encoding + "\"");
  }
  if (msg.step < static_cast<uint64_t>(msg.width) * bytes ||
      msg.data.size() < static_cast<uint64_t>(msg.step) * msg.height) {
    throw InvalidInput(what + ": the image's data is shorter than its step and height");
  }
  if (msg.is_bigendian && bytes / sensor_msgs::image_encodings::numChannels(msg.encoding) > 1) {
    throw InvalidInput(what + ": big-endian images are not read");
  }
}

perception::DepthImage ToDepth(const sensor_msgs::Image& msg, const std::string& what) {
  namespace enc = sensor_msgs::image_encodings;
  CheckImage(msg, what);
  const bool millimetres = msg.encoding == enc::TYPE_16UC1 || msg.encoding == enc::MONO16;
  if (!millimetres && msg.encoding != enc::TYPE_32FC1) {
    throw InvalidInput(what + ": depth must be 16UC1 (mm) or 32FC1 (m), not " + msg.encoding);
  }
  const cv_bridge::CvImageConstPtr cv = cv_bridge::toCvShare(msg, nullptr);
  perception::DepthImage depth(static_cast<int>(msg.width), static_cast<int>(msg.height));
  for (int r = 0; r < depth.height; ++r) {
    uint16_t* out = depth.Row(r);
    if (millimetres) {
      std::memcpy(out, cv->image.ptr<uint16_t>(r), sizeof(uint16_t) * depth.width);
      continue;
    }
    const float* metres = cv->image.ptr<float>(r);
    for (int c = 0; c < depth.width; ++c) {
      const float mm = std::round(metres[c] * 1000.0f);
      out[c] = std::isfinite(mm) && mm > 0 && mm <= 65535 ? static_cast<uint16_t>(mm) : 0;
    }
  }
  return depth;
}

perception::ColorImage ToColor(const sensor_msgs::Image& msg, const std::string& what) {
  CheckImage(msg, what);
  cv_bridge::CvImageConstPtr cv;
  try {
    cv = cv_bridge::toCvShare(msg, nullptr, sensor_msgs::image_encodings::RGB8);
  } catch (const cv_bridge::Exception& e) {
    throw InvalidInput(what + ": cannot convert " + msg.encoding + " to rgb8: " + e.what());
  }
  perception::ColorImage color(static_cast<int>(msg.width), static_cast<int>(msg.height));
  for (int r = 0; r < color.height; ++r) {
    std::memcpy(color.Row(r), cv->image.ptr<uint8_t>(r), 3u * color.width);
  }
  return color;
}

// image_transport's compressedDepth: a 12-byte header (the format and two quantisation floats),
// then a PNG of the 16-bit depth.
constexpr size_t kCompressedDepthHeader = 12;

// The largest message read: a 4096 x 3072 float image is 50 MB; a VLP-32's cloud a few.
constexpr uint32_t kMaxMessageBytes = 256u << 20;

std::string CompressedBytes(const sensor_msgs::CompressedImage& msg, bool depth,
                            const std::string& what) {
  const bool with_header = msg.format.find("compressedDepth") != std::string::npos;
  // A 32FC1 compressedDepth PNG holds quantised inverse depth, and RVL is another codec: neither
  // is millimetres, so neither is guessed at.
  if (depth && with_header && msg.format.rfind("16UC1", 0) != 0) {
    throw InvalidInput(what + ": compressed depth \"" + msg.format +
                       "\" is not read (16UC1 compressedDepth or PNG is)");
  }
  const size_t skip = with_header && depth ? kCompressedDepthHeader : 0;
  if (msg.data.size() < skip) throw InvalidInput(what + ": a compressed image without data");
  return {reinterpret_cast<const char*>(msg.data.data()) + skip, msg.data.size() - skip};
}

}  // namespace

struct RosBagFile::Impl {
  rosbag::Bag bag;
  std::mutex bag_mutex;  // rosbag reads one chunk at a time into one buffer
  std::map<std::string, std::vector<rosbag::MessageInstance>> instances;
  std::map<std::string, std::vector<BagMessage>> messages;
  std::map<std::string, std::string> types;  // of the indexed sensor topics
  std::map<std::string, std::string> strings;
  std::map<std::string, perception::CameraIntrinsics> intrinsics;
  std::map<std::string, std::vector<BagPose>> odometry;
  tf2::BufferCore tf{ros::Duration(366.0 * 24 * 3600)};  // the whole recording
  std::map<std::string, std::vector<double>> tf_times;   // by child frame

  template <typename T>
  boost::shared_ptr<T> Instantiate(const std::string& topic, size_t index,
                                   const std::string& path) {
    const auto found = instances.find(topic);
    if (found == instances.end() || index >= found->second.size()) {
      throw InvalidInput(path + ": no message " + std::to_string(index) + " on " + topic);
    }
    const rosbag::MessageInstance& m = found->second[index];
    std::lock_guard lock(bag_mutex);  // even size() reads the chunk
    try {
      if (m.size() > kMaxMessageBytes) {
        throw InvalidInput(path + ": a message of " + std::to_string(m.size()) + " bytes on " +
                           topic + " (at most " + std::to_string(kMaxMessageBytes) + ")");
      }
      auto message = m.instantiate<T>();
      if (!message) throw InvalidInput(path + ": " + topic + " is not of the expected type");
      return message;
    } catch (const rosbag::BagException& e) {
      throw UnreadableRecording(path + ": cannot read a message on " + topic + ": " + e.what());
    } catch (const ros::Exception& e) {
      throw InvalidInput(path + ": a corrupt message on " + topic + ": " + e.what());
    } catch (const std::length_error&) {
      // roscpp sizes a vector from its length field before checking it against the message.
      throw InvalidInput(path + ": a corrupt message on " + topic + ": a length past its end");
    } catch (const std::bad_alloc&) {
      throw InvalidInput(path + ": a corrupt message on " + topic + ": a length past its end");
    }
  }

  // Messages are recorded as they arrived; frames go by their header stamps.
  void SortByTime() {
    for (auto& [topic, list] : messages) {
      std::vector<size_t> order(list.size());
      for (size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::stable_sort(order.begin(), order.end(),
                       [&](size_t a, size_t b) { return list[a].t < list[b].t; });
      std::vector<BagMessage> sorted;
      std::vector<rosbag::MessageInstance> sorted_instances;
      for (const size_t k : order) {
        sorted.push_back(list[k]);
        sorted_instances.push_back(instances.at(topic)[k]);
      }
      list = std::move(sorted);
      instances.at(topic) = std::move(sorted_instances);
    }
  }

  void AddTf(const rosbag::MessageInstance& m, bool is_static) {
    const auto message = m.instantiate<tf2_msgs::TFMessage>();
    if (!message) return;
    for (const geometry_msgs::TransformStamped& t : message->transforms) {
      tf.setTransform(t, "bag", is_static);  // false for a transform that is not valid
      if (!is_static) tf_times[t.child_frame_id].push_back(Seconds(t.header.stamp));
    }
  }

  void AddOdometry(const rosbag::MessageInstance& m) {
    const auto o = m.instantiate<nav_msgs::Odometry>();
    if (!o) return;
    const auto& q = o->pose.pose.orientation;
    const double yaw =
        std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    odometry[m.getTopic()].push_back({StampOr(o->header.stamp, m.getTime()),
                                      o->pose.pose.position.x, o->pose.pose.position.y, yaw});
  }

  void AddCameraInfo(const rosbag::MessageInstance& m) {
    if (intrinsics.count(m.getTopic())) return;
    const auto info = m.instantiate<sensor_msgs::CameraInfo>();
    if (!info || info->K[0] <= 0 || info->K[4] <= 0) return;
    intrinsics[m.getTopic()] = {info->K[0], info->K[4], info->K[2], info->K[5]};
  }

  void AddString(const rosbag::MessageInstance& m) {
    if (strings.count(m.getTopic())) return;
    if (const auto s = m.instantiate<std_msgs::String>()) strings[m.getTopic()] = s->data;
  }
};

RosBagFile::RosBagFile(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::is_regular_file(path)) {
    throw UnreadableRecording(path + ": no such bag file");
  }
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw UnreadableRecording(path +
                              ": the bag has no index (its recording was cut short); "
                              "`rosbag reindex` it first");
  } catch (const rosbag::BagException& e) {
    throw UnreadableRecording(path +
                              ": not a readable ROS 1 bag (truncated or corrupt?): " + e.what());
  }
}

RosBagFile::~RosBagFile() = default;

std::vector<BagTopicStats> RosBagFile::Topics() const {
  std::vector<BagTopicStats> topics;
  rosbag::View all(impl_->bag);
  std::set<std::string> seen;
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    if (!seen.insert(c->topic).second) continue;
    rosbag::View view(impl_->bag, rosbag::TopicQuery(c->topic));
    topics.push_back({c->topic, c->datatype, view.size(), Seconds(view.getBeginTime()),
                      Seconds(view.getEndTime())});
  }
  std::sort(topics.begin(), topics.end(),
            [](const auto& a, const auto& b) { return a.topic < b.topic; });
  return topics;
}

std::string RosBagFile::TypeOf(const std::string& topic) const {
  const auto indexed = impl_->types.find(topic);
  if (indexed != impl_->types.end()) return indexed->second;
  std::lock_guard lock(impl_->bag_mutex);
  rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
  const auto connections = view.getConnections();
  return connections.empty() ? "" : connections.front()->datatype;
}

void RosBagFile::Index(const BagIndexRequest& request) {
  std::vector<std::string> topics;
  for (const auto* set :
       {&request.sensor_topics, &request.tf_topics, &request.static_tf_topics,
        &request.odometry_topics, &request.camera_info_topics, &request.string_topics}) {
    topics.insert(topics.end(), set->begin(), set->end());
  }
  std::vector<uint8_t> buffer;
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      if (request.sensor_topics.count(topic)) {
        const std_msgs::Header header = HeaderOf(m, &buffer);
        impl_->messages[topic].push_back({StampOr(header.stamp, m.getTime()), header.frame_id});
        impl_->instances[topic].push_back(m);
        impl_->types[topic] = m.getDataType();
      } else if (request.tf_topics.count(topic) || request.static_tf_topics.count(topic)) {
        impl_->AddTf(m, request.static_tf_topics.count(topic) > 0);
      } else if (request.odometry_topics.count(topic)) {
        impl_->AddOdometry(m);
      } else if (request.camera_info_topics.count(topic)) {
        impl_->AddCameraInfo(m);
      } else {
        impl_->AddString(m);
      }
    }
  } catch (const rosbag::BagException& e) {
    throw UnreadableRecording(path_ + ": corrupt bag: " + e.what());
  } catch (const ros::Exception& e) {
    throw UnreadableRecording(path_ + ": corrupt message in the bag: " + e.what());
  } catch (const std::runtime_error& e) {  // a decompressor's own error
    throw UnreadableRecording(path_ + ": corrupt bag: " + e.what());
  }
  impl_->SortByTime();
  for (auto& [child, times] : impl_->tf_times) {
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
  }
}

const std::vector<BagMessage>& RosBagFile::Messages(const std::string& topic) const {
  static const std::vector<BagMessage> kNone;
  const auto found = impl_->messages.find(topic);
  return found == impl_->messages.end() ? kNone : found->second;
}

std::optional<std::string> RosBagFile::FirstString(const std::string& topic) const {
  const auto found = impl_->strings.find(topic);
  if (found == impl_->strings.end()) return std::nullopt;
  return found->second;
}

std::optional<perception::CameraIntrinsics> RosBagFile::Intrinsics(const std::string& topic) const {
  const auto found = impl_->intrinsics.find(topic);
  if (found == impl_->intrinsics.end()) return std::nullopt;
  return found->second;
}

std::vector<BagPose> RosBagFile::Odometry(const std::string& topic) const {
  const auto found = impl_->odometry.find(topic);
  return found == impl_->odometry.end() ? std::vector<BagPose>{} : found->second;
}

std::optional<std::string> RosBagFile::Parent(const std::string& frame) const {
  std::string parent;
  if (!impl_->tf._getParent(frame, ros::Time(0), parent) || parent.empty()) return std::nullopt;
  return parent;
}

bool RosBagFile::HasFrame(const std::string& frame) const { return impl_->tf._frameExists(frame); }

std::vector<double> RosBagFile::TfTimes(const std::string& child) const {
  const auto found = impl_->tf_times.find(child);
  return found == impl_->tf_times.end() ? std::vector<double>{} : found->second;
}

std::optional<RosTransform> RosBagFile::Lookup(const std::string& target, const std::string& source,
                                               double t) const {
  try {
    const geometry_msgs::TransformStamped s =
        impl_->tf.lookupTransform(target, source, ros::Time(t));
    const auto& p = s.transform.translation;
    const auto& q = s.transform.rotation;
    return RosTransform{p.x, p.y, p.z, q.x, q.y, q.z, q.w};
  } catch (const tf2::TransformException&) {
    return std::nullopt;
  }
}

perception::LidarCloud RosBagFile::ReadCloud(const std::string& topic, size_t index) {
  const auto msg = impl_->Instantiate<sensor_msgs::PointCloud2>(topic, index, path_);
  return ToCloud(*msg, path_ + ": " + topic);
}

perception::LaserScan RosBagFile::ReadScan(const std::string& topic, size_t index) {
  const auto msg = impl_->Instantiate<sensor_msgs::LaserScan>(topic, index, path_);
  return ToScan(*msg, Messages(topic).at(index).t, path_ + ": " + topic);
}

perception::DepthImage RosBagFile::ReadDepth(const std::string& topic, size_t index) {
  const std::string what = path_ + ": " + topic;
  if (TypeOf(topic) == "sensor_msgs/CompressedImage") {
    const auto msg = impl_->Instantiate<sensor_msgs::CompressedImage>(topic, index, path_);
    return perception::DecodeDepth(CompressedBytes(*msg, true, what), what);
  }
  return ToDepth(*impl_->Instantiate<sensor_msgs::Image>(topic, index, path_), what);
}

perception::ColorImage RosBagFile::ReadColor(const std::string& topic, size_t index,
                                             std::string* compressed) {
  const std::string what = path_ + ": " + topic;
  if (TypeOf(topic) == "sensor_msgs/CompressedImage") {
    const auto msg = impl_->Instantiate<sensor_msgs::CompressedImage>(topic, index, path_);
    std::string bytes = CompressedBytes(*msg, false, what);
    perception::ColorImage color = perception::DecodeColor(bytes, what);
    if (compressed) *compressed = std::move(bytes);
    return color;
  }
  if (compressed) compressed->clear();
  return ToColor(*impl_->Instantiate<sensor_msgs::Image>(topic, index, path_), what);
}

}  // namespace cleanmap::recordings
