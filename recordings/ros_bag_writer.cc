#include "recordings/ros_bag_writer.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>

#include "common/errors.h"

namespace cleanmap::recordings {
namespace {

std_msgs::Header Header(double t, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = ros::Time(t);
  h.frame_id = frame;
  return h;
}

sensor_msgs::PointField Field(const std::string& name, uint32_t offset, uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

template <typename T>
void Put(uint8_t* p, T value) {
  std::memcpy(p, &value, sizeof value);
}

}  // namespace

struct RosBagWriter::Impl {
  rosbag::Bag bag;

  std::string path;

  template <typename T>
  void Write(const std::string& topic, double t, const T& msg) {
    try {
      bag.write(topic, ros::Time(t), msg);
    } catch (const rosbag::BagException& e) {
      throw InvalidInput(path + ": cannot write " + topic + ": " + e.what());
    }
  }
};

RosBagWriter::RosBagWriter(const std::string& path, BagCompression compression)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw InvalidInput(path + ": cannot create the bag: " + e.what());
  }
  impl_->bag.setCompression(compression == BagCompression::kBz2 ? rosbag::compression::BZ2
                            : compression == BagCompression::kLz4
                                ? rosbag::compression::LZ4
                                : rosbag::compression::Uncompressed);
}

void RosBagWriter::Close() {
  try {
    impl_->bag.close();
  } catch (const rosbag::BagException& e) {
    throw InvalidInput(impl_->path + ": cannot finish the bag: " + e.what());
  }
}

RosBagWriter::~RosBagWriter() {
  try {
    impl_->bag.close();  // a second close does nothing
  } catch (const rosbag::BagException&) {
    // Close() reports it; a destructor must not throw.
  }
}

void RosBagWriter::String(const std::string& topic, double t, const std::string& text) {
  std_msgs::String msg;
  msg.data = text;
  impl_->Write(topic, t, msg);
}

void RosBagWriter::Transforms(const std::string& topic, double t,
                              const std::vector<NamedTransform>& tf) {
  tf2_msgs::TFMessage msg;
  for (const NamedTransform& n : tf) {
    geometry_msgs::TransformStamped s;
    s.header = Header(t, n.parent);
    s.child_frame_id = n.child;
    s.transform.translation.x = n.transform.x;
    s.transform.translation.y = n.transform.y;
    s.transform.translation.z = n.transform.z;
    s.transform.rotation.x = n.transform.qx;
    s.transform.rotation.y = n.transform.qy;
    s.transform.rotation.z = n.transform.qz;
    s.transform.rotation.w = n.transform.qw;
    msg.transforms.push_back(s);
  }
  impl_->Write(topic, t, msg);
}

void RosBagWriter::Odometry(const std::string& topic, double t, const std::string& frame,
                            const std::string& child, double x, double y, double yaw) {
  nav_msgs::Odometry msg;
  msg.header = Header(t, frame);
  msg.child_frame_id = child;
  msg.pose.pose.position.x = x;
  msg.pose.pose.position.y = y;
  msg.pose.pose.orientation.z = std::sin(yaw / 2);
  msg.pose.pose.orientation.w = std::cos(yaw / 2);
  impl_->Write(topic, t, msg);
}

void RosBagWriter::Cloud(const std::string& topic, double t, const std::string& frame,
                         const perception::LidarCloud& cloud, const CloudLayout& layout) {
  using sensor_msgs::PointField;
  sensor_msgs::PointCloud2 msg;
  msg.header = Header(t, frame);
  const uint32_t size = layout.float64 ? 8 : 4;
  const uint8_t type = layout.float64 ? PointField::FLOAT64 : PointField::FLOAT32;
  msg.fields = {Field("x", 0, type), Field("y", size, type), Field("z", 2 * size, type)};
  if (layout.intensity) msg.fields.push_back(Field("intensity", 3 * size, PointField::FLOAT32));
  msg.point_step = 3 * size + (layout.intensity ? 4 : 0) + static_cast<uint32_t>(layout.padding);
  msg.height = 1;
  msg.width = static_cast<uint32_t>(cloud.size());
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.assign(msg.row_step, 0);
  for (size_t k = 0; k < cloud.size(); ++k) {
    uint8_t* p = msg.data.data() + k * msg.point_step;
    const perception::LidarPoint& q = cloud[k];
    if (layout.float64) {
      Put<double>(p, q.x), Put<double>(p + 8, q.y), Put<double>(p + 16, q.z);
    } else {
      Put<float>(p, q.x), Put<float>(p + 4, q.y), Put<float>(p + 8, q.z);
    }
    if (layout.intensity) Put<float>(p + 3 * size, q.intensity);
  }
  impl_->Write(topic, t, msg);
}

void RosBagWriter::Scan(const std::string& topic, double t, const std::string& frame,
                        const perception::LaserScan& scan) {
  sensor_msgs::LaserScan msg;
  msg.header = Header(t, frame);
  msg.angle_min = static_cast<float>(scan.angle_min);
  msg.angle_increment = static_cast<float>(scan.angle_increment);
  msg.angle_max = static_cast<float>(scan.Angle(scan.ranges.size() - 1));
  msg.range_min = static_cast<float>(scan.range_min);
  msg.range_max = static_cast<float>(scan.range_max);
  msg.ranges = scan.ranges;
  impl_->Write(topic, t, msg);
}

void RosBagWriter::Depth(const std::string& topic, double t, const std::string& frame,
                         const perception::DepthImage& depth, bool metres) {
  sensor_msgs::Image msg;
  msg.header = Header(t, frame);
  msg.width = static_cast<uint32_t>(depth.width);
  msg.height = static_cast<uint32_t>(depth.height);
  msg.encoding =
      metres ? sensor_msgs::image_encodings::TYPE_32FC1 : sensor_msgs::image_encodings::TYPE_16UC1;
  msg.step = msg.width * (metres ? 4 : 2);
  msg.data.resize(static_cast<size_t>(msg.step) * msg.height);
  for (size_t k = 0; k < depth.data.size(); ++k) {
    if (metres) {
      // No return is NaN in a metric depth image, as drivers publish it.
      const float m = depth.data[k] == 0 ? NAN : static_cast<float>(depth.data[k]) / 1000.0f;
      Put<float>(msg.data.data() + 4 * k, m);
    } else {
      Put<uint16_t>(msg.data.data() + 2 * k, depth.data[k]);
    }
  }
  impl_->Write(topic, t, msg);
}

void RosBagWriter::Color(const std::string& topic, double t, const std::string& frame,
                         const perception::ColorImage& color, bool bgr) {
  sensor_msgs::Image msg;
  msg.header = Header(t, frame);
  msg.width = static_cast<uint32_t>(color.width);
  msg.height = static_cast<uint32_t>(color.height);
  msg.encoding = bgr ? sensor_msgs::image_encodings::BGR8 : sensor_msgs::image_encodings::RGB8;
  msg.step = 3 * msg.width;
  msg.data = color.data;
  if (bgr) {
    for (size_t k = 0; k + 2 < msg.data.size(); k += 3) std::swap(msg.data[k], msg.data[k + 2]);
  }
  impl_->Write(topic, t, msg);
}

void RosBagWriter::Compressed(const std::string& topic, double t, const std::string& frame,
                              const std::string& format, const std::string& bytes) {
  sensor_msgs::CompressedImage msg;
  msg.header = Header(t, frame);
  msg.format = format;
  msg.data.assign(bytes.begin(), bytes.end());
  impl_->Write(topic, t, msg);
}

void RosBagWriter::CameraInfo(const std::string& topic, double t, const std::string& frame,
                              const perception::CameraIntrinsics& k, int width, int height) {
  sensor_msgs::CameraInfo msg;
  msg.header = Header(t, frame);
  msg.width = static_cast<uint32_t>(width);
  msg.height = static_cast<uint32_t>(height);
  msg.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  msg.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  msg.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  msg.distortion_model = "plumb_bob";
  msg.D = {0, 0, 0, 0, 0};
  impl_->Write(topic, t, msg);
}

}  // namespace cleanmap::recordings
