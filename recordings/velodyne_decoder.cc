#include "recordings/velodyne_decoder.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "common/errors.h"
#include "common/input_files.h"

namespace cleanmap::recordings {
namespace {

constexpr int kBlocks = 12;
constexpr size_t kBlockBytes = 100;
constexpr int kChannelsPerBlock = 32;  // two firing sequences of the 16 lasers
constexpr double kSequenceUs = 55.296;
constexpr double kLaserUs = 2.304;
constexpr double kBlockUs = 2 * kSequenceUs;  // the azimuth advances one block step in this time
constexpr uint8_t kDualReturn = 0x39;
constexpr uint32_t kMicrosPerHour = 3'600'000'000u;
constexpr double kHour = 3600.0;
// A sensor stamp this close to the capture's clock (modulo the hour) is taken as synchronised:
// capture latency and NTP error are milliseconds, and an unsynchronised clock agrees this well
// only by chance (and then is right to within this much anyway).
constexpr double kClockTolerance = 1.0;
// At most 20 Hz: 0.8 degrees per block. A larger step between neighbouring blocks is an encoder
// glitch, not rotation, and is not used to interpolate.
constexpr int kMaxBlockStep = 150;  // centidegrees
constexpr double kDegToRad = std::numbers::pi / 180.0;

uint16_t U16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t U32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

std::string Hex(unsigned value) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string out = "0x";
  for (int shift = 12; shift >= 0; shift -= 4) out += kDigits[(value >> shift) & 0xF];
  return out;
}

struct PacketHeader {
  std::array<uint16_t, kBlocks> azimuth;  // centidegrees
  uint32_t stamp_us;
  uint8_t return_mode, product_id;
};

PacketHeader ParseHeader(std::span<const uint8_t> payload) {
  if (payload.size() != kVlp16PacketBytes) {
    throw InvalidInput("not a VLP-16 data packet: " + std::to_string(payload.size()) +
                       " bytes, expected " + std::to_string(kVlp16PacketBytes));
  }
  PacketHeader h{};
  for (int b = 0; b < kBlocks; ++b) {
    const uint8_t* block = payload.data() + b * kBlockBytes;
    if (block[0] != 0xFF || block[1] != 0xEE) {
      throw InvalidInput("not a VLP-16 data packet: block " + std::to_string(b) + " starts with " +
                         Hex(static_cast<unsigned>(block[0] << 8 | block[1])) +
                         ", expected the flag 0xFFEE");
    }
    h.azimuth[b] = U16(block + 2);
    if (h.azimuth[b] >= 36000) {
      throw InvalidInput("corrupt VLP-16 data packet: block " + std::to_string(b) + " azimuth " +
                         std::to_string(h.azimuth[b]) + " is beyond 359.99 degrees");
    }
  }
  const uint8_t* tail = payload.data() + kBlocks * kBlockBytes;
  h.stamp_us = U32(tail);
  if (h.stamp_us >= kMicrosPerHour) {
    throw InvalidInput("corrupt VLP-16 data packet: time stamp " + std::to_string(h.stamp_us) +
                       " us is more than an hour");
  }
  h.return_mode = tail[4];
  h.product_id = tail[5];
  return h;
}

// The angle in [0, 360) degrees (a tiny negative one would otherwise round to 360).
double Wrap360(double degrees) {
  degrees -= 360.0 * std::floor(degrees / 360.0);
  return degrees >= 360.0 ? degrees - 360.0 : degrees;
}

// x + k hours for the k that puts it nearest `target`.
double NearestHourAlias(double x, double target) {
  return x + kHour * std::round((target - x) / kHour);
}

}  // namespace

Vlp16Decoder::Vlp16Decoder(VelodyneCalibration calibration, Vlp16DecoderOptions options)
    : calibration_(std::move(calibration)), options_(options) {
  for (int i = 0; i < kVlp16Lasers; ++i) {
    const VelodyneCalibration::Laser& laser = calibration_.lasers[i];
    if (laser.id != i) {
      throw InvalidInput("calibration lists laser " + std::to_string(laser.id) + " in place " +
                         std::to_string(i) + "; lasers must be in id order 0..15");
    }
    lasers_[i] = {std::sin(laser.vert_correction),  std::cos(laser.vert_correction),
                  laser.rot_correction / kDegToRad, laser.dist_correction,
                  laser.vert_offset_correction,     laser.horiz_offset_correction};
  }
  if (!(calibration_.distance_resolution > 0.0)) {
    throw InvalidInput("calibration distance_resolution must be positive");
  }
  if (!(options_.min_range >= 0.0 && options_.max_range > options_.min_range) ||
      !std::isfinite(options_.cut_azimuth_deg)) {
    throw InvalidInput(
        "VLP-16 decoder options: need 0 <= min_range < max_range and a finite cut "
        "azimuth");
  }
}

// The sensor stamps the first firing; the capture stamps the packet on arrival, after its last.
double Vlp16Decoder::FirstFiringTime(uint32_t stamp_us, double packet_time,
                                     double packet_duration) {
  const double sensor = stamp_us * 1e-6;
  const double expected = packet_time - packet_duration;
  const double synced = NearestHourAlias(sensor, expected);
  if (std::abs(synced - expected) <= kClockTolerance) {
    counters_.sensor_clock_synced = true;
    clock_offset_.reset();
    return synced;
  }
  counters_.sensor_clock_synced = false;
  if (clock_offset_) {
    // The sensor's count rolls over every hour like a synchronised one; the alias handles it.
    const double t = NearestHourAlias(sensor + *clock_offset_, expected);
    if (std::abs(t - expected) <= kClockTolerance) return t;
  }
  // The first packet, or the sensor clock jumped (a restart): anchor it to the capture's clock.
  clock_offset_ = expected - sensor;
  ++counters_.clock_resets;
  return expected;
}

std::vector<Revolution> Vlp16Decoder::AddPacket(std::span<const uint8_t> payload,
                                                double packet_time) {
  const PacketHeader h = ParseHeader(payload);
  if (!std::isfinite(packet_time)) throw InvalidInput("VLP-16 packet time is not a finite number");
  ++counters_.packets;
  counters_.return_mode = h.return_mode;
  counters_.product_id = h.product_id;
  // Dual return: blocks 2k and 2k+1 are the same firings, so time and azimuth step per pair.
  const bool dual = h.return_mode == kDualReturn;
  const int step = dual ? 2 : 1;
  const double t0 = FirstFiringTime(h.stamp_us, packet_time, kBlocks / step * kBlockUs * 1e-6);
  counters_.last_packet_t = t0;

  std::array<double, kBlocks> gap{};  // azimuth step from block b to the next firing group
  for (int b = 0; b + step < kBlocks; b += step) {
    const int d = (h.azimuth[b + step] - h.azimuth[b] + 36000) % 36000;
    if (d <= kMaxBlockStep) last_gap_ = d;
    gap[b] = last_gap_;
  }
  gap[kBlocks - step] = last_gap_;  // the last block extrapolates the step before it

  std::vector<Revolution> done;
  for (int b = 0; b < kBlocks; b += step) {
    const uint8_t* block = payload.data() + b * kBlockBytes + 4;
    const uint8_t* other = dual ? block + kBlockBytes : block;
    for (int c = 0; c < kChannelsPerBlock; ++c) {
      const int laser = c % kVlp16Lasers;
      // Offset of this firing from the block's first one; the block azimuth is that firing's.
      const double offset_us = (c / kVlp16Lasers) * kSequenceUs + laser * kLaserUs;
      const uint8_t* record = other[3 * c + 2] > block[3 * c + 2] ? other : block;
      Firing firing;
      firing.t = t0 + ((b / step) * kBlockUs + offset_us) * 1e-6;
      firing.azimuth_deg = std::fmod(h.azimuth[b] + gap[b] * offset_us / kBlockUs, 36000.0) / 100.0;
      firing.laser = laser;
      firing.distance = U16(record + 3 * c);
      firing.reflectivity = record[3 * c + 2];
      AddFiring(firing, &done);
    }
  }
  return done;
}

void Vlp16Decoder::AddFiring(const Firing& f, std::vector<Revolution>* done) {
  const double rel = Wrap360(f.azimuth_deg - options_.cut_azimuth_deg);
  // A drop of more than half a turn is the head passing the cut; small steps back are jitter.
  if (open_ && last_rel_ - rel > 180.0) done->push_back(Close(true));
  if (!open_) {
    open_ = true;
    current_.t_start = f.t;
    current_.azimuth_start_deg = f.azimuth_deg;
    first_rel_ = rel;
  }
  current_.t_end = f.t;
  current_.azimuth_end_deg = f.azimuth_deg;
  last_rel_ = std::max(last_rel_, rel);

  const LaserTable& laser = lasers_[f.laser];
  const double range = f.distance * calibration_.distance_resolution + laser.dist;
  if (f.distance == 0 || range < options_.min_range || range > options_.max_range) {
    ++counters_.dropped_returns;
    return;
  }
  const double azimuth = Wrap360(f.azimuth_deg - laser.rot_deg);
  const double sin_a = std::sin(azimuth * kDegToRad), cos_a = std::cos(azimuth * kDegToRad);
  // The manual's frame (X right, Y forward), with ROS's offset terms; then x = Y, y = -X.
  const double xy = range * laser.cos_vert - laser.vert_offset * laser.sin_vert;
  const double right = xy * sin_a - laser.horiz_offset * cos_a;
  const double forward = xy * cos_a + laser.horiz_offset * sin_a;
  VelodynePoint p;
  p.x = static_cast<float>(forward);
  p.y = static_cast<float>(-right);
  p.z = static_cast<float>(range * laser.sin_vert + laser.vert_offset * laser.cos_vert);
  p.intensity = f.reflectivity;
  p.ring = static_cast<uint8_t>(f.laser);
  p.t = f.t;
  p.azimuth_deg = static_cast<float>(azimuth);
  p.range = static_cast<float>(range);
  current_.points.push_back(p);
  ++counters_.points;
}

Revolution Vlp16Decoder::Close(bool at_cut) {
  Revolution r = std::move(current_);
  r.complete = from_cut_ && at_cut;
  r.azimuth_span_deg = last_rel_ - first_rel_;
  current_ = Revolution{};
  current_.points.reserve(r.points.size());
  open_ = false;
  from_cut_ = at_cut;
  last_rel_ = 0.0;
  return r;
}

std::optional<Revolution> Vlp16Decoder::Flush() {
  if (!open_) return std::nullopt;
  return Close(false);
}

perception::LidarCloud ToLidarCloud(const Revolution& revolution) {
  perception::LidarCloud cloud;
  cloud.reserve(revolution.points.size());
  for (const VelodynePoint& p : revolution.points) cloud.push_back({p.x, p.y, p.z, p.intensity});
  return cloud;
}

// ---- calibration ----

namespace {

double Number(const YAML::Node& node, const std::string& what, const std::string& path) {
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InvalidInput(path + ": " + what + " is not a number");
  }
  if (!std::isfinite(value)) throw InvalidInput(path + ": " + what + " is not finite");
  return value;
}

double Optional(const YAML::Node& map, const char* key, const std::string& what,
                const std::string& path) {
  const YAML::Node node = map[key];
  return node ? Number(node, what + " " + key, path) : 0.0;
}

VelodyneCalibration::Laser ReadLaser(const YAML::Node& node, size_t index,
                                     const std::string& path) {
  const std::string entry = "lasers[" + std::to_string(index) + "]";
  if (!node.IsMap()) throw InvalidInput(path + ": " + entry + " is not a map");
  if (!node["laser_id"]) throw InvalidInput(path + ": " + entry + " has no laser_id");
  const double id = Number(node["laser_id"], entry + " laser_id", path);
  if (id != std::floor(id) || id < 0 || id >= kVlp16Lasers) {
    throw InvalidInput(path + ": " + entry + " has laser_id " + node["laser_id"].Scalar() +
                       "; a VLP-16 has lasers 0..15");
  }
  VelodyneCalibration::Laser laser;
  laser.id = static_cast<int>(id);
  const std::string name = "laser " + std::to_string(laser.id);
  if (!node["vert_correction"]) throw InvalidInput(path + ": " + name + " has no vert_correction");
  laser.vert_correction = Number(node["vert_correction"], name + " vert_correction", path);
  if (std::abs(laser.vert_correction) > std::numbers::pi / 2) {
    throw InvalidInput(path + ": " + name + " vert_correction " + node["vert_correction"].Scalar() +
                       " is beyond 90 degrees (in radians?)");
  }
  laser.rot_correction = Optional(node, "rot_correction", name, path);
  laser.dist_correction = Optional(node, "dist_correction", name, path);
  laser.vert_offset_correction = Optional(node, "vert_offset_correction", name, path);
  laser.horiz_offset_correction = Optional(node, "horiz_offset_correction", name, path);
  return laser;
}

YAML::Node LoadYaml(const std::string& path) {
  RequireInputFile(path, kMaxFrameFileBytes);
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InvalidInput(path + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw InvalidInput(path + ": not YAML (" + e.msg + ", line " + std::to_string(e.mark.line + 1) +
                       ")");
  }
}

std::string MissingIds(const std::array<bool, kVlp16Lasers>& seen) {
  std::string out;
  for (int i = 0; i < kVlp16Lasers; ++i) {
    if (!seen[i]) out += (out.empty() ? "" : ", ") + std::to_string(i);
  }
  return out;
}

}  // namespace

VelodyneCalibration ReadVelodyneCalibration(const std::string& path) {
  const YAML::Node root = LoadYaml(path);
  if (!root.IsMap() || !root["lasers"] || !root["lasers"].IsSequence()) {
    throw InvalidInput(path + ": not a Velodyne calibration (expected a map with a `lasers` list)");
  }
  VelodyneCalibration calibration;
  if (root["distance_resolution"]) {
    calibration.distance_resolution =
        Number(root["distance_resolution"], "distance_resolution", path);
    if (calibration.distance_resolution <= 0.0 || calibration.distance_resolution > 1.0) {
      throw InvalidInput(path + ": distance_resolution must be in (0, 1] metres");
    }
  }
  const YAML::Node lasers = root["lasers"];
  std::array<bool, kVlp16Lasers> seen{};
  for (size_t i = 0; i < lasers.size(); ++i) {
    const VelodyneCalibration::Laser laser = ReadLaser(lasers[i], i, path);
    if (seen[laser.id]) {
      throw InvalidInput(path + ": laser " + std::to_string(laser.id) + " is listed twice");
    }
    seen[laser.id] = true;
    calibration.lasers[laser.id] = laser;
  }
  if (lasers.size() != kVlp16Lasers) {
    throw InvalidInput(path + ": " + std::to_string(lasers.size()) +
                       " lasers listed; a VLP-16 calibration has 16 (missing: " + MissingIds(seen) +
                       ")");
  }
  return calibration;
}

VelodyneCalibration DefaultVlp16Calibration() {
  VelodyneCalibration calibration;
  for (int i = 0; i < kVlp16Lasers; ++i) {
    const int degrees = i % 2 == 0 ? -15 + i : i;
    calibration.lasers[i].id = i;
    calibration.lasers[i].vert_correction = degrees * kDegToRad;
  }
  return calibration;
}

}  // namespace cleanmap::recordings
