// Reading recorded Velodyne traffic from libpcap capture files (.pcap, and .pcapng where libpcap
// reads it), offline: the UDP payloads of the sensor's data packets with their capture times, the
// rest of the traffic (the 512-byte position packets on port 8308, anything else) skipped. Data
// packets are recognised by content, not port, since replays and recorders often remap ports:
// a UDP payload of exactly 1206 bytes starting with the block flag 0xFF 0xEE.
// Link types: Ethernet (with 802.1Q/802.1ad VLAN tags), raw IP, Linux cooked (SLL, SLL2) and BSD
// loopback; IPv4 (unfragmented) and IPv6 (without extension headers).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "recordings/velodyne_decoder.h"

namespace cleanmap::recordings {

struct CapturedPacket {
  double t = 0.0;  // capture time, UTC seconds (nanosecond resolution where the file has it)
  std::vector<uint8_t> payload;
};

class PcapReader {
 public:
  // InvalidInput naming the file if it is missing, not a capture, or of an unsupported link type.
  explicit PcapReader(const std::string& path);
  ~PcapReader();
  PcapReader(PcapReader&&) noexcept;
  PcapReader& operator=(PcapReader&&) noexcept;

  // The next Velodyne data packet, or nullopt at the end of the file. InvalidInput naming the
  // file (and the record) if the file is cut short or corrupt.
  std::optional<CapturedPacket> NextVelodynePacket();

  int velodyne_packets() const;  // returned so far
  int skipped_packets() const;   // records read so far that were not Velodyne data packets
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct CaptureSummary {
  int velodyne_packets = 0;
  int skipped_packets = 0;
  int revolutions = 0;
  Vlp16Counters decoder;
};

// Decodes every data packet of a capture, calling `on_revolution` for each revolution in order,
// the partial first and last ones included (see Revolution::complete). Streams: memory stays at
// one revolution however long the capture. InvalidInput naming the file (and the packet).
CaptureSummary DecodeVlp16Capture(const std::string& path, const VelodyneCalibration& calibration,
                                  const Vlp16DecoderOptions& options,
                                  const std::function<void(Revolution&&)>& on_revolution);

}  // namespace cleanmap::recordings
