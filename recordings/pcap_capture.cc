#include "recordings/pcap_capture.h"

#include <pcap/pcap.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <span>
#include <utility>

#include "common/errors.h"
#include "common/input_files.h"

namespace cleanmap::recordings {
namespace {

using Bytes = std::span<const uint8_t>;

constexpr uint16_t kEtherIpv4 = 0x0800;
constexpr uint16_t kEtherIpv6 = 0x86DD;
constexpr uint16_t kEtherVlan = 0x8100;  // 802.1Q
constexpr uint16_t kEtherQinQ = 0x88A8;  // 802.1ad, the outer tag of a double-tagged frame
constexpr uint8_t kProtocolUdp = 17;

uint16_t Be16(const uint8_t* p) { return static_cast<uint16_t>(p[0] << 8 | p[1]); }

// The UDP payload of an IPv4 or IPv6 packet, or nullopt for other protocols, fragments and
// packets the capture cut short (its snap length).
std::optional<Bytes> UdpPayload(Bytes ip) {
  if (ip.empty()) return std::nullopt;
  Bytes udp;
  if (ip[0] >> 4 == 4) {
    const size_t header = static_cast<size_t>(ip[0] & 0x0F) * 4;
    if (header < 20 || ip.size() < header || ip[9] != kProtocolUdp) return std::nullopt;
    const uint16_t fragment = Be16(ip.data() + 6);
    if ((fragment & 0x3FFF) != 0) return std::nullopt;  // more fragments, or not the first
    udp = ip.subspan(header);
  } else if (ip[0] >> 4 == 6) {
    if (ip.size() < 40 || ip[6] != kProtocolUdp) return std::nullopt;
    udp = ip.subspan(40);
  } else {
    return std::nullopt;
  }
  if (udp.size() < 8) return std::nullopt;
  const size_t length = Be16(udp.data() + 4);  // header included
  if (length < 8 || length > udp.size()) return std::nullopt;
  return udp.subspan(8, length - 8);
}

// The IP packet in a link-layer frame, or an empty span for non-IP frames.
Bytes IpPacket(int link_type, Bytes frame) {
  size_t offset = 0;
  uint16_t ether_type = 0;
  if (link_type == DLT_EN10MB) {
    offset = 12;
    while (frame.size() >= offset + 2) {
      ether_type = Be16(frame.data() + offset);
      offset += 2;
      if (ether_type != kEtherVlan && ether_type != kEtherQinQ) break;
      offset += 2;  // the tag's priority and VLAN id; the real type follows
    }
  } else if (link_type == DLT_LINUX_SLL) {
    if (frame.size() >= 16) ether_type = Be16(frame.data() + 14);
    offset = 16;
  } else if (link_type == DLT_LINUX_SLL2) {
    if (frame.size() >= 20) ether_type = Be16(frame.data() + 0);
    offset = 20;
  } else if (link_type == DLT_NULL || link_type == DLT_LOOP) {
    ether_type = kEtherIpv4;  // a 4-byte address family; UdpPayload checks the IP version
    offset = 4;
  } else {  // DLT_RAW, DLT_IPV4, DLT_IPV6
    ether_type = kEtherIpv4;
  }
  if ((ether_type != kEtherIpv4 && ether_type != kEtherIpv6) || frame.size() < offset) return {};
  return frame.subspan(offset);
}

bool SupportedLinkType(int link_type) {
  return link_type == DLT_EN10MB || link_type == DLT_LINUX_SLL || link_type == DLT_LINUX_SLL2 ||
         link_type == DLT_NULL || link_type == DLT_LOOP || link_type == DLT_RAW ||
         link_type == DLT_IPV4 || link_type == DLT_IPV6;
}

bool IsVelodyneData(Bytes payload) {
  return payload.size() == kVlp16PacketBytes && payload[0] == 0xFF && payload[1] == 0xEE;
}

}  // namespace

struct PcapReader::Impl {
  std::string path;
  pcap_t* pcap = nullptr;
  int link_type = 0;
  int64_t records = 0;
  int velodyne = 0;
  int skipped = 0;

  ~Impl() {
    if (pcap != nullptr) pcap_close(pcap);  // closes the FILE too
  }
};

PcapReader::PcapReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // Captures are streamed record by record, so no size limit; but not a folder or a device.
  RequireInputFile(path, std::numeric_limits<uintmax_t>::max());
  FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw InvalidInput(path + ": cannot open the file (" + std::strerror(errno) + ")");
  }
  char error[PCAP_ERRBUF_SIZE] = "";
  impl_->pcap = pcap_fopen_offline_with_tstamp_precision(file, PCAP_TSTAMP_PRECISION_NANO, error);
  if (impl_->pcap == nullptr) {
    std::fclose(file);  // libpcap leaves it open when it fails
    throw InvalidInput(path + ": not a pcap capture (" + error + ")");
  }
  impl_->link_type = pcap_datalink(impl_->pcap);
  if (!SupportedLinkType(impl_->link_type)) {
    const char* name = pcap_datalink_val_to_name(impl_->link_type);
    throw InvalidInput(path + ": unsupported link type " + std::to_string(impl_->link_type) +
                       (name != nullptr ? std::string(" (") + name + ")" : std::string()) +
                       "; Ethernet, raw IP, Linux cooked or loopback captures are read");
  }
}

PcapReader::~PcapReader() = default;
PcapReader::PcapReader(PcapReader&&) noexcept = default;
PcapReader& PcapReader::operator=(PcapReader&&) noexcept = default;

std::optional<CapturedPacket> PcapReader::NextVelodynePacket() {
  for (;;) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    const int status = pcap_next_ex(impl_->pcap, &header, &data);
    if (status == PCAP_ERROR_BREAK) return std::nullopt;  // the end of the file
    if (status != 1) {
      throw InvalidInput(impl_->path + ": record " + std::to_string(impl_->records + 1) +
                         " is unreadable, the file is cut short or corrupt (" +
                         pcap_geterr(impl_->pcap) + ")");
    }
    ++impl_->records;
    const Bytes frame(data, header->caplen);
    const std::optional<Bytes> payload = UdpPayload(IpPacket(impl_->link_type, frame));
    if (payload && IsVelodyneData(*payload)) {
      ++impl_->velodyne;
      // Nanosecond precision was asked for, so tv_usec holds nanoseconds.
      const double t =
          static_cast<double>(header->ts.tv_sec) + static_cast<double>(header->ts.tv_usec) * 1e-9;
      return CapturedPacket{t, std::vector<uint8_t>(payload->begin(), payload->end())};
    }
    ++impl_->skipped;
  }
}

int PcapReader::velodyne_packets() const { return impl_->velodyne; }
int PcapReader::skipped_packets() const { return impl_->skipped; }
const std::string& PcapReader::path() const { return impl_->path; }

CaptureSummary DecodeVlp16Capture(const std::string& path, const VelodyneCalibration& calibration,
                                  const Vlp16DecoderOptions& options,
                                  const std::function<void(Revolution&&)>& on_revolution) {
  PcapReader reader(path);
  Vlp16Decoder decoder(calibration, options);
  CaptureSummary summary;
  auto emit = [&](Revolution&& revolution) {
    ++summary.revolutions;
    on_revolution(std::move(revolution));
  };
  while (std::optional<CapturedPacket> packet = reader.NextVelodynePacket()) {
    std::vector<Revolution> done;
    try {
      done = decoder.AddPacket(packet->payload, packet->t);
    } catch (const InvalidInput& e) {
      throw InvalidInput(path + ": Velodyne packet " + std::to_string(reader.velodyne_packets()) +
                         ": " + e.what());
    }
    for (Revolution& revolution : done) emit(std::move(revolution));
  }
  if (std::optional<Revolution> last = decoder.Flush()) emit(std::move(*last));
  summary.velodyne_packets = reader.velodyne_packets();
  summary.skipped_packets = reader.skipped_packets();
  summary.decoder = decoder.counters();
  return summary;
}

}  // namespace cleanmap::recordings
