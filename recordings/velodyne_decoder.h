// Decoding raw Velodyne VLP-16 data packets (the 1206-byte UDP payloads the sensor sends to port
// 2368) into points in the sensor frame, grouped into revolutions, so recorded captures can be
// replayed through the lidar pipeline without ROS. Also reads the ROS velodyne_pointcloud
// calibration YAML. Geometry and timing follow the VLP-16 user manual:
//  - a packet holds 12 blocks; a block is one azimuth and two firing sequences of the 16 lasers
//    (laser ids 0..15, interleaved elevations -15, +1, -13, +3, ... +15 degrees);
//  - a sequence takes 55.296 us, lasers fire 2.304 us apart, and the azimuth of each firing is
//    interpolated from the block azimuths by its time offset;
//  - the manual's frame (Y forward, X right, azimuth clockwise from Y) is turned into the
//    project's sensor frame (x forward, y left, z up, ROS REP 103).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::recordings {

inline constexpr int kVlp16Lasers = 16;
inline constexpr size_t kVlp16PacketBytes = 1206;

// Per-laser corrections as in the ROS velodyne_pointcloud calibration files (angles in radians,
// lengths in metres). The VLP-16 is factory-calibrated: its files carry only vert_correction;
// the other terms are applied as ROS applies them, so any ROS VLP-16 file gives ROS's points.
struct VelodyneCalibration {
  struct Laser {
    int id = 0;
    double vert_correction = 0.0;  // elevation of the beam, up positive
    double rot_correction = 0.0;   // subtracted from the azimuth (clockwise positive)
    double dist_correction = 0.0;  // added to the measured range
    double vert_offset_correction = 0.0;
    double horiz_offset_correction = 0.0;
  };
  std::array<Laser, kVlp16Lasers> lasers{};  // lasers[i].id == i
  double distance_resolution = 0.002;        // metres per distance count
};

// Reads a ROS velodyne_pointcloud calibration YAML (`lasers:` list of maps with laser_id,
// vert_correction, ...; optional distance_resolution). Throws InvalidInput naming the file
// unless it lists each of the laser ids 0..15 exactly once with a vert_correction.
VelodyneCalibration ReadVelodyneCalibration(const std::string& path);

// The VLP-16 manual's nominal angles: laser id i points at -15 + i degrees for even i and at
// i degrees for odd i; no other corrections.
VelodyneCalibration DefaultVlp16Calibration();

struct VelodynePoint {
  float x = 0.0f, y = 0.0f, z = 0.0f;  // sensor frame: x forward, y left, z up, metres
  float intensity = 0.0f;              // calibrated reflectivity, 0..255
  uint8_t ring = 0;                    // laser id 0..15 (not ROS's elevation-ordered ring)
  double t = 0.0;                      // UTC seconds of this laser's firing
  float azimuth_deg = 0.0f;            // corrected azimuth, clockwise from forward, [0, 360)
  float range = 0.0f;                  // metres, dist_correction applied
};

// One turn of the head, cut where the encoder azimuth passes Vlp16DecoderOptions::cut_azimuth_deg.
// The first revolution of a capture usually starts mid-turn and the last one is cut off by the
// capture's end: `complete` tells them apart from whole turns.
struct Revolution {
  double t_start = 0.0, t_end = 0.0;  // UTC seconds of its first and last firing (returns or not)
  double azimuth_start_deg = 0.0;     // encoder azimuth of its first and last firing, [0, 360)
  double azimuth_end_deg = 0.0;
  double azimuth_span_deg = 0.0;      // swept from the first firing to the last, [0, 360)
  bool complete = false;              // began and ended at the cut azimuth: a whole turn
  std::vector<VelodynePoint> points;  // in firing order
};

struct Vlp16DecoderOptions {
  double min_range = 0.4;  // returns outside [min_range, max_range] metres are dropped
  double max_range = 100.0;
  double cut_azimuth_deg = 0.0;  // where one revolution ends and the next begins
};

struct Vlp16Counters {
  int64_t packets = 0;
  int64_t points = 0;           // returns kept
  int64_t dropped_returns = 0;  // firings with no return or a range outside the limits
  // Factory bytes of the last packet. Return mode: 0x37 strongest, 0x38 last, 0x39 dual. Product:
  // 0x22 VLP-16; early VLP-16 firmware reports 0x21 (which the manual gives the HDL-32E), so it
  // is not checked.
  uint8_t return_mode = 0;
  uint8_t product_id = 0;
  double last_packet_t = 0.0;        // UTC seconds of the last packet's first firing
  bool sensor_clock_synced = false;  // the last packet's stamp matched the capture's clock
  // Times a free-running sensor clock was anchored to the capture's (1: at the start).
  int64_t clock_resets = 0;
};

// Turns a stream of packets into revolutions. In dual-return mode (factory byte 0x39) the blocks
// come in pairs for the same firings (last return, then strongest or second strongest); one point
// per firing is kept, the return with the higher reflectivity (ROS does the same), so a dual-mode
// capture gives the same clouds as a strongest-return one.
//
// Time: a packet's stamp counts microseconds past the hour of its first firing. When it agrees
// with the capture's clock (a GPS-synchronised sensor) it gives the sub-hour time and
// `packet_time` the date and hour, taking the hour nearest packet_time so a packet just across an
// hour boundary lands right. A free-running sensor clock (counting from power-on) is anchored to
// the capture clock at the first packet and then keeps its own precise spacing (anchored again
// should the two disagree by more than a second: a sensor restart).
class Vlp16Decoder {
 public:
  explicit Vlp16Decoder(VelodyneCalibration calibration, Vlp16DecoderOptions options = {});

  // Decodes one payload; `packet_time`: the capture's UTC time of the packet, seconds. Returns the
  // revolutions this packet completed (usually none or one). InvalidInput for a payload that is
  // not a VLP-16 data packet (size, block flag, azimuth or stamp out of range).
  std::vector<Revolution> AddPacket(std::span<const uint8_t> payload, double packet_time);

  // The revolution in progress, if any firing since the last one (it is not complete); the next
  // packet starts a new one. Call at the end of a capture.
  std::optional<Revolution> Flush();

  const Vlp16Counters& counters() const { return counters_; }

 private:
  struct LaserTable {
    double sin_vert, cos_vert, rot_deg, dist, vert_offset, horiz_offset;
  };
  struct Firing {
    double t, azimuth_deg;  // encoder azimuth, interpolated
    int laser;
    uint16_t distance;
    uint8_t reflectivity;
  };

  double FirstFiringTime(uint32_t stamp_us, double packet_time, double packet_duration);
  void AddFiring(const Firing& firing, std::vector<Revolution>* done);
  Revolution Close(bool at_cut);

  VelodyneCalibration calibration_;
  Vlp16DecoderOptions options_;
  std::array<LaserTable, kVlp16Lasers> lasers_{};
  Vlp16Counters counters_;
  std::optional<double> clock_offset_;  // capture clock minus free-running sensor clock, seconds
  double last_gap_ = 0.0;               // last plausible block-to-block azimuth step, centidegrees
  Revolution current_;
  bool open_ = false;                        // current_ has had a firing
  bool from_cut_ = false;                    // current_ began at the cut azimuth
  double first_rel_ = 0.0, last_rel_ = 0.0;  // azimuths past the cut of current_'s firings
};

// The revolution's points as a pipeline cloud (intensity = reflectivity).
perception::LidarCloud ToLidarCloud(const Revolution& revolution);

}  // namespace cleanmap::recordings
