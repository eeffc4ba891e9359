#include "recordings/velodyne_decoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "common/errors.h"
#include "recordings/pcap_capture.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::recordings {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The shared data folder next to the project root. CTest runs tests from the root and sets
// CLEANMAP_SOURCE_DIR; a build by hand may define the macro instead.
std::string VelodyneData(const std::string& name) {
  const char* env = std::getenv("CLEANMAP_SOURCE_DIR");
#ifdef CLEANMAP_SOURCE_DIR
  const std::string root = env != nullptr ? env : CLEANMAP_SOURCE_DIR;
#else
  const std::string root = env != nullptr ? env : ".";
#endif
  return root + "/../shared/data/velodyne/" + name;
}
const std::string kCapture = VelodyneData("velodyne_vlp16.pcap");
const std::string kCalibration = VelodyneData("vlp16_calibration.yaml");

// Expects `run` to throw InvalidInput whose message contains every fragment.
void ExpectInvalid(const std::function<void()>& run, const std::vector<std::string>& fragments) {
  try {
    run();
    ADD_FAILURE() << "no InvalidInput";
  } catch (const InvalidInput& e) {
    for (const std::string& f : fragments) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << " lacks " << f;
    }
  }
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// ---- generated packets ----

struct PacketBuilder {
  std::vector<uint8_t> bytes = std::vector<uint8_t>(kVlp16PacketBytes, 0);

  explicit PacketBuilder(const std::array<uint16_t, 12>& azimuths, uint32_t stamp_us = 0,
                         uint8_t return_mode = 0x37) {
    for (int b = 0; b < 12; ++b) {
      bytes[b * 100] = 0xFF;
      bytes[b * 100 + 1] = 0xEE;
      bytes[b * 100 + 2] = static_cast<uint8_t>(azimuths[b] & 0xFF);
      bytes[b * 100 + 3] = static_cast<uint8_t>(azimuths[b] >> 8);
    }
    for (int i = 0; i < 4; ++i) bytes[1200 + i] = static_cast<uint8_t>(stamp_us >> (8 * i));
    bytes[1204] = return_mode;
    bytes[1205] = 0x22;
  }
  // A return of `counts` distance units (2 mm) on channel `channel` (0..31) of block `block`.
  PacketBuilder& Return(int block, int channel, uint16_t counts, uint8_t reflectivity = 100) {
    uint8_t* record = bytes.data() + block * 100 + 4 + channel * 3;
    record[0] = static_cast<uint8_t>(counts & 0xFF);
    record[1] = static_cast<uint8_t>(counts >> 8);
    record[2] = reflectivity;
    return *this;
  }
  PacketBuilder& AllReturns(uint16_t counts) {
    for (int b = 0; b < 12; ++b) {
      for (int c = 0; c < 32; ++c) Return(b, c, counts);
    }
    return *this;
  }
};

// Block azimuths first, first + step, ... (centidegrees, wrapping at 36000).
std::array<uint16_t, 12> Azimuths(int first, int step = 40) {
  std::array<uint16_t, 12> out{};
  for (int b = 0; b < 12; ++b) out[b] = static_cast<uint16_t>((first + b * step) % 36000);
  return out;
}

// The capture time that makes a synchronised packet stamped `stamp_us` begin at `hour + stamp`.
double ArrivalTime(double hour, uint32_t stamp_us) { return hour + stamp_us * 1e-6 + 0.0013271; }

const double kHourStart = 1415642400.0;  // 2014-11-10 18:00:00 UTC

std::vector<VelodynePoint> DecodeOne(const PacketBuilder& packet,
                                     VelodyneCalibration calibration = DefaultVlp16Calibration(),
                                     Vlp16DecoderOptions options = {}) {
  Vlp16Decoder decoder(std::move(calibration), options);
  std::vector<VelodynePoint> points;
  for (Revolution& r : decoder.AddPacket(packet.bytes, ArrivalTime(kHourStart, 1'000'000))) {
    points.insert(points.end(), r.points.begin(), r.points.end());
  }
  if (auto last = decoder.Flush())
    points.insert(points.end(), last->points.begin(), last->points.end());
  return points;
}

TEST(Vlp16Decoder, PlacesAReturnInTheSensorFrame) {
  // Laser 0 (-15 degrees) at azimuth 90: clockwise from forward, so to the right (y < 0).
  PacketBuilder packet(Azimuths(9000), 1'000'000);
  packet.Return(0, 0, 2500);  // 5 m
  const std::vector<VelodynePoint> points = DecodeOne(packet);
  ASSERT_EQ(points.size(), 1u);
  const VelodynePoint& p = points[0];
  EXPECT_NEAR(p.x, 0.0, 1e-6);
  EXPECT_NEAR(p.y, -5.0 * std::cos(15 * kDeg), 1e-6);
  EXPECT_NEAR(p.z, 5.0 * std::sin(-15 * kDeg), 1e-6);
  EXPECT_FLOAT_EQ(p.range, 5.0f);
  EXPECT_FLOAT_EQ(p.azimuth_deg, 90.0f);
  EXPECT_EQ(p.ring, 0);
  EXPECT_FLOAT_EQ(p.intensity, 100.0f);
  EXPECT_NEAR(p.t, kHourStart + 1.0, 1e-6);
}

TEST(Vlp16Decoder, FrameIsRightHandedWithYLeft) {
  // Forward, left and up returns: azimuth 0 is +x, azimuth 270 (a quarter turn anticlockwise) is
  // +y, and laser 15 (+15 degrees) rises; x cross y must point up.
  PacketBuilder packet(Azimuths(0, 0));
  packet.Return(0, 1, 1000);  // laser 1 (+1 degree) forward, 2 m
  PacketBuilder left(Azimuths(27000, 0));
  left.Return(0, 1, 1000);
  const VelodynePoint f = DecodeOne(packet).at(0), l = DecodeOne(left).at(0);
  EXPECT_NEAR(f.x, 2.0 * std::cos(1 * kDeg), 1e-6);
  EXPECT_NEAR(f.y, 0.0, 1e-6);
  EXPECT_NEAR(l.x, 0.0, 1e-5);
  EXPECT_NEAR(l.y, 2.0 * std::cos(1 * kDeg), 1e-6);
  EXPECT_GT(f.x * l.y - f.y * l.x, 0.0);  // z of forward x left: up
  EXPECT_NEAR(f.z, 2.0 * std::sin(1 * kDeg), 1e-6);
}

TEST(Vlp16Decoder, InterpolatesAzimuthAndTimeByFiringOffset) {
  PacketBuilder packet(Azimuths(9000, 40), 1'000'000);
  packet.Return(3, 16 + 4, 1500);   // block 3, second sequence, laser 4 (-11 degrees), 3 m
  packet.Return(11, 16 + 0, 1500);  // the last block: extrapolated with the previous step
  const std::vector<VelodynePoint> points = DecodeOne(packet);
  ASSERT_EQ(points.size(), 2u);
  const double offset_us = 55.296 + 4 * 2.304;
  const double azimuth = 91.20 + 0.40 * offset_us / 110.592;
  EXPECT_NEAR(points[0].azimuth_deg, azimuth, 1e-4);
  EXPECT_NEAR(points[0].x, 3.0 * std::cos(-11 * kDeg) * std::cos(azimuth * kDeg), 1e-5);
  EXPECT_NEAR(points[0].y, -3.0 * std::cos(-11 * kDeg) * std::sin(azimuth * kDeg), 1e-5);
  EXPECT_NEAR(points[0].z, 3.0 * std::sin(-11 * kDeg), 1e-5);
  EXPECT_EQ(points[0].ring, 4);
  EXPECT_NEAR(points[0].t - kHourStart, 1.0 + (3 * 110.592 + offset_us) * 1e-6, 1e-7);
  EXPECT_NEAR(points[1].azimuth_deg, 94.40 + 0.20, 1e-4);
  EXPECT_NEAR(points[1].t - kHourStart, 1.0 + (11 * 110.592 + 55.296) * 1e-6, 1e-7);
}

TEST(Vlp16Decoder, AppliesRotationAndDistanceCorrections) {
  VelodyneCalibration calibration = DefaultVlp16Calibration();
  calibration.lasers[0].rot_correction = 0.1;
  calibration.lasers[0].dist_correction = 0.05;
  PacketBuilder packet(Azimuths(9000));
  packet.Return(0, 0, 2500);
  const VelodynePoint p = DecodeOne(packet, calibration).at(0);
  const double azimuth = 90.0 - 0.1 / kDeg;  // ROS: the correction is subtracted
  EXPECT_NEAR(p.azimuth_deg, azimuth, 1e-4);
  EXPECT_NEAR(p.range, 5.05, 1e-6);
  EXPECT_NEAR(p.x, 5.05 * std::cos(15 * kDeg) * std::cos(azimuth * kDeg), 1e-5);
  EXPECT_NEAR(p.y, -5.05 * std::cos(15 * kDeg) * std::sin(azimuth * kDeg), 1e-5);
}

TEST(Vlp16Decoder, DropsMissingAndOutOfRangeReturns) {
  PacketBuilder packet(Azimuths(0));
  packet.Return(0, 0, 100);    // 0.2 m: inside the housing's blind zone
  packet.Return(0, 1, 60000);  // 120 m
  packet.Return(0, 2, 1000);   // 2 m, kept
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  decoder.AddPacket(packet.bytes, ArrivalTime(kHourStart, 0));
  const std::optional<Revolution> r = decoder.Flush();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->points.size(), 1u);
  EXPECT_EQ(r->points[0].ring, 2);
  EXPECT_EQ(decoder.counters().points, 1);
  EXPECT_EQ(decoder.counters().dropped_returns, 12 * 32 - 1);
  EXPECT_EQ(decoder.counters().return_mode, 0x37);
  EXPECT_EQ(decoder.counters().product_id, 0x22);
}

TEST(Vlp16Decoder, DualReturnKeepsTheStrongerReturnOfEachFiring) {
  // Pairs of blocks with the same azimuth: the last return, then the strongest.
  std::array<uint16_t, 12> azimuths{};
  for (int b = 0; b < 12; ++b) azimuths[b] = static_cast<uint16_t>(1000 + (b / 2) * 40);
  PacketBuilder packet(azimuths, 1'000'000, 0x39);
  packet.Return(0, 0, 1000, 10).Return(1, 0, 2000, 50);    // strongest is farther
  packet.Return(2, 16, 1500, 80).Return(3, 16, 1400, 30);  // last is strongest
  const std::vector<VelodynePoint> points = DecodeOne(packet);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_FLOAT_EQ(points[0].range, 4.0f);
  EXPECT_FLOAT_EQ(points[0].intensity, 50.0f);
  EXPECT_NEAR(points[0].t - kHourStart, 1.0, 1e-7);
  EXPECT_FLOAT_EQ(points[1].range, 3.0f);
  EXPECT_FLOAT_EQ(points[1].intensity, 80.0f);
  // Pair 1, second sequence: 110.592 + 55.296 us in, half way to pair 2's azimuth.
  EXPECT_NEAR(points[1].t - kHourStart, 1.0 + (110.592 + 55.296) * 1e-6, 1e-7);
  EXPECT_NEAR(points[1].azimuth_deg, 10.40 + 0.20, 1e-4);
}

TEST(Vlp16Decoder, RejectsMalformedPackets) {
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  PacketBuilder packet(Azimuths(0));
  std::vector<uint8_t> short_packet(packet.bytes.begin(), packet.bytes.end() - 1);
  ExpectInvalid([&] { decoder.AddPacket(short_packet, 0.0); }, {"1205 bytes", "1206"});
  std::vector<uint8_t> bad_flag = packet.bytes;
  bad_flag[5 * 100 + 1] = 0xDD;
  ExpectInvalid([&] { decoder.AddPacket(bad_flag, 0.0); }, {"block 5", "0xFFDD", "0xFFEE"});
  std::vector<uint8_t> bad_azimuth = packet.bytes;
  bad_azimuth[2 * 100 + 2] = 0xA0;  // 36000 = 0x8CA0
  bad_azimuth[2 * 100 + 3] = 0x8C;
  ExpectInvalid([&] { decoder.AddPacket(bad_azimuth, 0.0); }, {"block 2 azimuth 36000"});
  PacketBuilder bad_stamp(Azimuths(0), 3'600'000'000u);
  ExpectInvalid([&] { decoder.AddPacket(bad_stamp.bytes, 0.0); }, {"time stamp"});
  EXPECT_EQ(decoder.counters().packets, 0);
}

TEST(Vlp16Decoder, AzimuthWrapEndsARevolution) {
  // Block 0 at 359.80, the rest past 0: the wrap falls inside block 0's second sequence.
  PacketBuilder packet(Azimuths(35980, 40));
  packet.AllReturns(1000);
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  const std::vector<Revolution> done = decoder.AddPacket(packet.bytes, 1e9);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_FALSE(done[0].complete);         // the decoder started mid-turn
  EXPECT_EQ(done[0].points.size(), 16u);  // block 0's first sequence; its second is at 0.00
  EXPECT_NEAR(done[0].azimuth_start_deg, 359.80, 1e-9);
  const std::optional<Revolution> rest = decoder.Flush();
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->points.size(), 12u * 32 - 16);
  EXPECT_NEAR(rest->azimuth_start_deg, 0.0, 1e-9);
  EXPECT_FALSE(decoder.Flush());
}

TEST(Vlp16Decoder, TurnsAStreamIntoRevolutions) {
  // 0.4 degrees a block, 75 packets a turn, from 100 degrees for 2.9 turns.
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  std::vector<Revolution> revolutions;
  for (int k = 0; k < 220; ++k) {
    const uint32_t stamp = static_cast<uint32_t>(k * 1327.104);
    PacketBuilder packet(Azimuths(10000 + k * 480), stamp);
    packet.AllReturns(5000);
    for (Revolution& r : decoder.AddPacket(packet.bytes, ArrivalTime(kHourStart, stamp))) {
      revolutions.push_back(std::move(r));
    }
  }
  if (auto last = decoder.Flush()) revolutions.push_back(std::move(*last));
  ASSERT_EQ(revolutions.size(), 4u);
  EXPECT_FALSE(revolutions[0].complete);
  EXPECT_NEAR(revolutions[0].azimuth_span_deg, 260.0 - 0.4 * 0.1875, 1e-6);
  for (int i : {1, 2}) {
    EXPECT_TRUE(revolutions[i].complete);
    EXPECT_EQ(revolutions[i].points.size(), 28800u);  // 900 blocks of 32 firings
    EXPECT_NEAR(revolutions[i].azimuth_span_deg, 360.0 - 0.4 * 0.1875, 1e-6);
    EXPECT_NEAR(revolutions[i].t_end - revolutions[i].t_start, (900 * 110.592 - 20.736) * 1e-6,
                2e-6);
  }
  EXPECT_FALSE(revolutions[3].complete);
  EXPECT_TRUE(decoder.counters().sensor_clock_synced);
  EXPECT_EQ(decoder.counters().packets, 220);
  const perception::LidarCloud cloud = ToLidarCloud(revolutions[1]);
  ASSERT_EQ(cloud.size(), 28800u);
  EXPECT_EQ(cloud[5].x, revolutions[1].points[5].x);
  EXPECT_EQ(cloud[5].intensity, 100.0f);
}

TEST(Vlp16Decoder, CutAzimuthIsConfigurable) {
  Vlp16DecoderOptions options;
  options.cut_azimuth_deg = 180.0;
  Vlp16Decoder decoder(DefaultVlp16Calibration(), options);
  // Across 0: no cut. Across 180: a cut.
  EXPECT_TRUE(decoder.AddPacket(PacketBuilder(Azimuths(35900)).bytes, 1e9).empty());
  EXPECT_EQ(decoder.AddPacket(PacketBuilder(Azimuths(17900)).bytes, 1e9).size(), 1u);
}

// ---- time ----

double FirstFiring(Vlp16Decoder& decoder, uint32_t stamp_us, double packet_time) {
  decoder.AddPacket(PacketBuilder(Azimuths(0), stamp_us).bytes, packet_time);
  return decoder.counters().last_packet_t;
}

TEST(Vlp16Time, SynchronisedStampGivesTheSubHourTime) {
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  // Capture clock 0.3 ms late: the sensor's stamp wins.
  EXPECT_NEAR(
      FirstFiring(decoder, 1'234'567, ArrivalTime(kHourStart, 1'234'567) + 3e-4) - kHourStart,
      1.234567, 1e-7);
  EXPECT_TRUE(decoder.counters().sensor_clock_synced);
}

TEST(Vlp16Time, HourBoundaryIsReconciledWithTheCaptureClock) {
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  // Fired 1 ms before the hour, captured after it: the previous hour.
  EXPECT_NEAR(FirstFiring(decoder, 3'599'999'000u, kHourStart + 5e-4) - kHourStart, -1e-3, 1e-7);
  // Fired just after the hour, with a capture clock running slightly behind the sensor's.
  EXPECT_NEAR(FirstFiring(decoder, 500, kHourStart - 2e-4 + 1.327104e-3) - kHourStart, 5e-4, 1e-7);
  EXPECT_TRUE(decoder.counters().sensor_clock_synced);
}

TEST(Vlp16Time, FreeRunningClockKeepsItsSpacingAcrossItsHourRollover) {
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  const double p0 = kHourStart + 1234.5;  // nowhere near the sensor's count
  const double t0 = FirstFiring(decoder, 3'599'999'000u, p0);
  EXPECT_NEAR(t0, p0 - 1.327104e-3, 1e-7);  // anchored: the packet arrived after its firings
  // The next packet: the sensor's count rolled over; the capture clock jittered by 0.4 ms.
  const double t1 = FirstFiring(decoder, 327, p0 + 1.327e-3 + 4e-4);
  EXPECT_NEAR(t1 - t0, 1.327e-3, 5e-7);  // a double's resolution at 1.4e9 s
  EXPECT_FALSE(decoder.counters().sensor_clock_synced);
  EXPECT_EQ(decoder.counters().clock_resets, 1);
  // A sensor restart (its count jumps back 10 minutes): anchored again.
  const double t2 = FirstFiring(decoder, 5'000'000, p0 + 0.1);
  EXPECT_NEAR(t2, p0 + 0.1 - 1.327104e-3, 1e-7);
  EXPECT_EQ(decoder.counters().clock_resets, 2);
}

// ---- calibration ----

TEST(VelodyneCalibration, ReadsTheRosFile) {
  const VelodyneCalibration c = ReadVelodyneCalibration(kCalibration);
  const VelodyneCalibration d = DefaultVlp16Calibration();
  EXPECT_DOUBLE_EQ(c.distance_resolution, 0.002);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(c.lasers[i].id, i);
    EXPECT_NEAR(c.lasers[i].vert_correction, d.lasers[i].vert_correction, 1e-12) << i;
    EXPECT_EQ(c.lasers[i].rot_correction, 0.0);
    EXPECT_EQ(c.lasers[i].dist_correction, 0.0);
  }
  EXPECT_NEAR(d.lasers[0].vert_correction, -15 * kDeg, 1e-12);
  EXPECT_NEAR(d.lasers[1].vert_correction, 1 * kDeg, 1e-12);
  EXPECT_NEAR(d.lasers[14].vert_correction, -1 * kDeg, 1e-12);
  EXPECT_NEAR(d.lasers[15].vert_correction, 15 * kDeg, 1e-12);
}

// A calibration of `count` lasers (ids 0..count-1, with `id_of` remapping), the given extra text
// appended to laser 3's map.
std::string CalibrationText(
    int count, const std::function<int(int)>& id_of = [](int i) { return i; },
    const std::string& laser3 = "vert_correction: 0.05") {
  std::string text = "distance_resolution: 0.004\nlasers:\n";
  for (int i = 0; i < count; ++i) {
    text += "- {laser_id: " + std::to_string(id_of(i)) + ", " +
            (i == 3 ? laser3 : "vert_correction: 0.01, rot_correction: 0.02") + "}\n";
  }
  return text + "num_lasers: 16\n";
}

TEST(VelodyneCalibration, ReadsOptionalTerms) {
  testing::TempDir dir("vlp16_calibration");
  const std::string path = dir.File("ok.yaml");
  WriteFile(path, CalibrationText(16));
  const VelodyneCalibration c = ReadVelodyneCalibration(path);
  EXPECT_DOUBLE_EQ(c.distance_resolution, 0.004);
  EXPECT_DOUBLE_EQ(c.lasers[3].vert_correction, 0.05);
  EXPECT_DOUBLE_EQ(c.lasers[3].rot_correction, 0.0);
  EXPECT_DOUBLE_EQ(c.lasers[4].rot_correction, 0.02);
}

TEST(VelodyneCalibration, RejectsBadFilesNamingThem) {
  testing::TempDir dir("vlp16_calibration");
  auto expect = [&](const std::string& name, const std::string& text,
                    const std::vector<std::string>& fragments) {
    const std::string path = dir.File(name);
    WriteFile(path, text);
    std::vector<std::string> all = fragments;
    all.push_back(path);
    ExpectInvalid([&] { ReadVelodyneCalibration(path); }, all);
  };
  expect("missing.yaml", CalibrationText(15), {"15 lasers", "missing: 15"});
  expect("duplicate.yaml", CalibrationText(16, [](int i) { return i == 9 ? 3 : i; }),
         {"laser 3 is listed twice"});
  expect("no_vert.yaml",
         CalibrationText(
             16, [](int i) { return i; }, "rot_correction: 0"),
         {"laser 3 has no vert_correction"});
  expect("degrees.yaml",
         CalibrationText(
             16, [](int i) { return i; }, "vert_correction: -15"),
         {"laser 3 vert_correction -15", "radians"});
  expect("text.yaml",
         CalibrationText(
             16, [](int i) { return i; }, "vert_correction: up"),
         {"laser 3 vert_correction is not a number"});
  expect("id.yaml", CalibrationText(16, [](int i) { return i == 5 ? 16 : i; }),
         {"lasers[5] has laser_id 16"});
  expect("not_yaml.yaml", "lasers: [ {laser_id: 0, vert_correction: 0.1\n", {"not YAML"});
  expect("scalar.yaml", "hello\n", {"not a Velodyne calibration"});
  ExpectInvalid([&] { ReadVelodyneCalibration(dir.File("absent.yaml")); },
                {dir.File("absent.yaml"), "does not exist"});
}

// ---- pcap ----

std::string Le(uint32_t value, int bytes) {
  std::string out;
  for (int i = 0; i < bytes; ++i) out += static_cast<char>(value >> (8 * i));
  return out;
}
std::string Be(uint32_t value, int bytes) {
  std::string out;
  for (int i = bytes - 1; i >= 0; --i) out += static_cast<char>(value >> (8 * i));
  return out;
}

std::string PcapHeader(int link_type) {
  return Le(0xA1B2C3D4, 4) + Le(2, 2) + Le(4, 2) + Le(0, 4) + Le(0, 4) + Le(65535, 4) +
         Le(static_cast<uint32_t>(link_type), 4);
}
std::string PcapRecord(uint32_t seconds, uint32_t micros, const std::string& frame) {
  const uint32_t n = static_cast<uint32_t>(frame.size());
  return Le(seconds, 4) + Le(micros, 4) + Le(n, 4) + Le(n, 4) + frame;
}
// IPv4 + UDP around a payload; `fragment` is the flags-and-offset field.
std::string Ipv4Udp(const std::string& payload, uint16_t port, uint16_t fragment = 0x4000) {
  const uint32_t udp_length = static_cast<uint32_t>(payload.size() + 8);
  return std::string("\x45\x00", 2) + Be(udp_length + 20, 2) + Be(0, 2) + Be(fragment, 2) +
         "\x40\x11" + Be(0, 2) + Be(0xC0A801C9, 4) + Be(0xFFFFFFFF, 4) + Be(port, 2) + Be(port, 2) +
         Be(udp_length, 2) + Be(0, 2) + payload;
}
std::string Ethernet(const std::string& ip, bool vlan) {
  std::string frame(12, '\x11');
  if (vlan) frame += Be(0x8100, 2) + Be(7, 2);
  return frame + Be(0x0800, 2) + ip;
}
std::string Bytes(const std::vector<uint8_t>& v) { return std::string(v.begin(), v.end()); }

TEST(PcapReader, ReadsTheRealCapture) {
  PcapReader reader(kCapture);
  std::vector<CapturedPacket> packets;
  while (auto packet = reader.NextVelodynePacket()) packets.push_back(std::move(*packet));
  ASSERT_EQ(packets.size(), 84u);
  EXPECT_EQ(reader.velodyne_packets(), 84);
  EXPECT_EQ(reader.skipped_packets(), 16);  // the position packets
  EXPECT_NEAR(packets[0].t, 1415644617.383637, 1e-6);
  for (size_t i = 0; i < packets.size(); ++i) {
    EXPECT_EQ(packets[i].payload.size(), 1206u);
    if (i > 0) {
      EXPECT_GT(packets[i].t, packets[i - 1].t);
    }
  }
  EXPECT_FALSE(reader.NextVelodynePacket());
}

TEST(PcapReader, FindsVelodynePacketsByContentOnAnyLink) {
  testing::TempDir dir("vlp16_pcap");
  const std::string data = Bytes(PacketBuilder(Azimuths(0)).bytes);
  std::string not_velodyne = data;
  not_velodyne[1] = '\xEF';
  const std::string ethernet =
      PcapHeader(1) + PcapRecord(100, 5, Ethernet(Ipv4Udp(data, 2368), true)) +
      PcapRecord(101, 0, Ethernet(Ipv4Udp(std::string(512, '\0'), 8308), false)) +
      PcapRecord(102, 0, Ethernet(Ipv4Udp(not_velodyne, 2368), false)) +
      PcapRecord(103, 0, Ethernet(Ipv4Udp(data, 2368, 0x2000), false)) +  // a fragment
      PcapRecord(104, 250000, Ethernet(Ipv4Udp(data, 9999), false));      // any port
  WriteFile(dir.File("ethernet.pcap"), ethernet);
  PcapReader reader(dir.File("ethernet.pcap"));
  const auto first = reader.NextVelodynePacket(), second = reader.NextVelodynePacket();
  ASSERT_TRUE(first && second);
  EXPECT_DOUBLE_EQ(first->t, 100.000005);
  EXPECT_DOUBLE_EQ(second->t, 104.25);
  EXPECT_EQ(Bytes(second->payload), data);
  EXPECT_FALSE(reader.NextVelodynePacket());
  EXPECT_EQ(reader.skipped_packets(), 3);

  const std::string sll = std::string(14, '\0') + Be(0x0800, 2);
  WriteFile(dir.File("raw.pcap"), PcapHeader(101) + PcapRecord(1, 0, Ipv4Udp(data, 2368)));
  WriteFile(dir.File("sll.pcap"), PcapHeader(113) + PcapRecord(1, 0, sll + Ipv4Udp(data, 2368)));
  for (const char* name : {"raw.pcap", "sll.pcap"}) {
    PcapReader other(dir.File(name));
    EXPECT_TRUE(other.NextVelodynePacket()) << name;
  }
}

TEST(PcapReader, RejectsFilesThatAreNotUsableCaptures) {
  testing::TempDir dir("vlp16_pcap");
  std::ifstream in(kCapture, std::ios::binary);
  const std::string real((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(real.size(), 2000u);
  const std::string truncated = dir.File("truncated.pcap");
  WriteFile(truncated, real.substr(0, 24 + 16 + 1248 + 16 + 500));
  PcapReader reader(truncated);
  EXPECT_TRUE(reader.NextVelodynePacket());
  ExpectInvalid([&] { reader.NextVelodynePacket(); }, {truncated, "record 2", "cut short"});

  const std::string header_only = dir.File("header.pcap");
  WriteFile(header_only, real.substr(0, 10));
  ExpectInvalid([&] { PcapReader r(header_only); }, {header_only, "not a pcap capture"});
  const std::string text = dir.File("notes.pcap");
  WriteFile(text, "these are not the packets you are looking for\n");
  ExpectInvalid([&] { PcapReader r(text); }, {text, "not a pcap capture"});
  const std::string wifi = dir.File("wifi.pcap");
  WriteFile(wifi, PcapHeader(105));
  ExpectInvalid([&] { PcapReader r(wifi); }, {wifi, "unsupported link type 105"});
  ExpectInvalid([&] { PcapReader r(dir.File("absent.pcap")); }, {"absent.pcap", "does not exist"});
  ExpectInvalid([&] { PcapReader r(dir.path().string()); }, {"not a regular file"});
}

TEST(DecodeVlp16Capture, NamesTheFileAndPacketOfACorruptPacket) {
  testing::TempDir dir("vlp16_pcap");
  std::vector<uint8_t> bad = PacketBuilder(Azimuths(0)).bytes;
  bad[700] = 0;  // block 7's flag
  const std::string path = dir.File("bad.pcap");
  WriteFile(path,
            PcapHeader(1) +
                PcapRecord(
                    1, 0, Ethernet(Ipv4Udp(Bytes(PacketBuilder(Azimuths(0)).bytes), 2368), false)) +
                PcapRecord(1, 1000, Ethernet(Ipv4Udp(Bytes(bad), 2368), false)));
  ExpectInvalid(
      [&] { DecodeVlp16Capture(path, DefaultVlp16Calibration(), {}, [](Revolution&&) {}); },
      {path, "packet 2", "block 7"});
}

// ---- the real capture ----

struct DecodedCapture {
  CaptureSummary summary;
  std::vector<Revolution> revolutions;
  std::vector<double> packet_times;  // first firing of each packet
};

// Cut at 270 degrees: the capture runs from 250 degrees round to 290, so one whole turn fits.
const DecodedCapture& RealCapture() {
  static const DecodedCapture decoded = [] {
    DecodedCapture d;
    Vlp16DecoderOptions options;
    options.cut_azimuth_deg = 270.0;
    d.summary = DecodeVlp16Capture(kCapture, ReadVelodyneCalibration(kCalibration), options,
                                   [&](Revolution&& r) { d.revolutions.push_back(std::move(r)); });
    Vlp16Decoder decoder(ReadVelodyneCalibration(kCalibration), options);
    PcapReader reader(kCapture);
    while (auto packet = reader.NextVelodynePacket()) {
      decoder.AddPacket(packet->payload, packet->t);
      d.packet_times.push_back(decoder.counters().last_packet_t);
    }
    return d;
  }();
  return decoded;
}

std::vector<VelodynePoint> AllPoints(const DecodedCapture& d) {
  std::vector<VelodynePoint> all;
  for (const Revolution& r : d.revolutions) all.insert(all.end(), r.points.begin(), r.points.end());
  return all;
}

TEST(Vlp16RealCapture, HasOneWholeRevolution) {
  const DecodedCapture& d = RealCapture();
  EXPECT_EQ(d.summary.velodyne_packets, 84);
  EXPECT_EQ(d.summary.skipped_packets, 16);
  EXPECT_EQ(d.summary.decoder.return_mode, 0x37);
  EXPECT_EQ(d.summary.decoder.product_id, 0x21);
  ASSERT_EQ(d.revolutions.size(), 3u);
  EXPECT_FALSE(d.revolutions[0].complete);
  EXPECT_NEAR(d.revolutions[0].azimuth_start_deg, 250.35, 1e-9);
  EXPECT_NEAR(d.revolutions[0].azimuth_span_deg, 19.6, 0.1);
  const Revolution& whole = d.revolutions[1];
  EXPECT_TRUE(whole.complete);
  EXPECT_GT(whole.azimuth_span_deg, 359.5);
  EXPECT_NEAR(whole.t_end - whole.t_start, 0.1, 0.002);
  // 75 packets of 384 firings, less the firings that saw nothing.
  EXPECT_GT(whole.points.size(), 15000u);
  EXPECT_LE(whole.points.size(), 28800u);
  EXPECT_FALSE(d.revolutions[2].complete);
  EXPECT_EQ(d.summary.decoder.points + d.summary.decoder.dropped_returns, 84 * 384);
  std::cout << "revolution points:";
  for (const Revolution& r : d.revolutions) std::cout << " " << r.points.size();
  std::cout << " (" << d.summary.decoder.dropped_returns << " firings dropped)\n";
}

TEST(Vlp16RealCapture, WithTheDefaultCutBothRevolutionsArePartial) {
  Vlp16Decoder decoder(DefaultVlp16Calibration());
  PcapReader reader(kCapture);
  std::vector<Revolution> revolutions;
  while (auto packet = reader.NextVelodynePacket()) {
    for (Revolution& r : decoder.AddPacket(packet->payload, packet->t)) {
      revolutions.push_back(std::move(r));
    }
  }
  revolutions.push_back(*decoder.Flush());
  ASSERT_EQ(revolutions.size(), 2u);
  EXPECT_NEAR(revolutions[0].azimuth_span_deg, 109.6, 0.2);  // 250.35 .. 359.9
  EXPECT_NEAR(revolutions[1].azimuth_start_deg, 0.0, 0.2);
  EXPECT_NEAR(revolutions[1].azimuth_span_deg, 290.9, 0.3);
  EXPECT_FALSE(revolutions[0].complete || revolutions[1].complete);
}

TEST(Vlp16RealCapture, RingsAndElevationsMatchTheCalibration) {
  const DecodedCapture& d = RealCapture();
  const VelodyneCalibration calibration = ReadVelodyneCalibration(kCalibration);
  std::set<int> rings;
  double worst = 0.0;
  for (const VelodynePoint& p : AllPoints(d)) {
    rings.insert(p.ring);
    ASSERT_LT(p.ring, 16);
    const double elevation = std::atan2(p.z, std::hypot(p.x, p.y));
    worst = std::max(worst, std::abs(elevation - calibration.lasers[p.ring].vert_correction));
    const double azimuth = std::atan2(-p.y, p.x) / kDeg;  // clockwise from forward
    const double da = std::remainder(azimuth - p.azimuth_deg, 360.0);
    ASSERT_LT(std::abs(da), 1e-3) << p.azimuth_deg;
    ASSERT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), p.range, 1e-4);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(rings.size(), 16u);
  EXPECT_EQ(*rings.begin(), 0);
  EXPECT_EQ(*rings.rbegin(), 15);
}

TEST(Vlp16RealCapture, RangesArePlausible) {
  std::vector<float> ranges;
  for (const VelodynePoint& p : AllPoints(RealCapture())) ranges.push_back(p.range);
  ASSERT_FALSE(ranges.empty());
  for (float r : ranges) {
    ASSERT_GE(r, 0.4f);
    ASSERT_LE(r, 100.0f);
  }
  std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
  const float median = ranges[ranges.size() / 2];
  std::cout << "median range " << median << " m of " << ranges.size() << " points\n";
  EXPECT_GT(median, 2.0f);
  EXPECT_LT(median, 30.0f);
}

TEST(Vlp16RealCapture, FiringTimesFollowTheSensorTiming) {
  const DecodedCapture& d = RealCapture();
  const std::vector<VelodynePoint> all = AllPoints(d);
  for (size_t i = 1; i < all.size(); ++i) ASSERT_GT(all[i].t, all[i - 1].t) << i;
  EXPECT_NEAR(all.back().t - all.front().t, 0.111, 0.002);
  ASSERT_EQ(d.packet_times.size(), 84u);
  for (size_t k = 1; k < d.packet_times.size(); ++k) {
    // The sensor's clock: 24 firing sequences a packet (the capture's own stamps jitter).
    EXPECT_NEAR(d.packet_times[k] - d.packet_times[k - 1], 1.327e-3, 2e-6) << k;
  }
  // A free-running sensor clock, anchored to the capture's at the first packet.
  EXPECT_FALSE(d.summary.decoder.sensor_clock_synced);
  EXPECT_EQ(d.summary.decoder.clock_resets, 1);
  EXPECT_NEAR(d.packet_times[0], 1415644617.383637 - 1.327104e-3, 1e-6);
}

TEST(Vlp16RealCapture, ConsecutiveFiringsOfARingAreAFifthOfADegreeApart) {
  std::map<int, std::vector<const VelodynePoint*>> by_ring;
  const Revolution& whole = RealCapture().revolutions.at(1);
  for (const VelodynePoint& p : whole.points) by_ring[p.ring].push_back(&p);
  int pairs = 0;
  for (const auto& [ring, points] : by_ring) {
    for (size_t i = 1; i < points.size(); ++i) {
      const double dt = points[i]->t - points[i - 1]->t;
      if (std::abs(dt - 55.296e-6) > 1e-7) continue;  // a firing without a return between
      const double step =
          std::remainder(points[i]->azimuth_deg - points[i - 1]->azimuth_deg, 360.0);
      ASSERT_GT(step, 0.17) << "ring " << ring;
      ASSERT_LT(step, 0.23) << "ring " << ring;
      ++pairs;
    }
  }
  EXPECT_GT(pairs, 10000);
}

}  // namespace
}  // namespace cleanmap::recordings
