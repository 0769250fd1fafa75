// pcap container and Ethernet / SLL / IPv4 / UDP decapsulation from a buffer;
// every length is checked against what is left before it is used.
#include "radarcal/io/pcap.h"

namespace radarcal {
namespace {

constexpr std::uint32_t kMagicMicro = 0xA1B2C3D4u;
constexpr std::uint32_t kMagicNano = 0xA1B23C4Du;
constexpr std::uint32_t kMaxPacketBytes = 256u << 10;

std::uint32_t Load32(const unsigned char* p, bool swap) {
  const std::uint32_t le = std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 |
                           std::uint32_t{p[2]} << 16 |
                           std::uint32_t{p[3]} << 24;
  const std::uint32_t be = std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8 |
                           std::uint32_t{p[1]} << 16 |
                           std::uint32_t{p[0]} << 24;
  return swap ? be : le;
}

unsigned Be16(const unsigned char* p) { return unsigned{p[0]} << 8 | p[1]; }

std::string At(const std::string& name, std::size_t offset,
               const std::string& reason) {
  return name + ":" + std::to_string(offset) + ": " + reason;
}

void Put16Be(std::string* s, unsigned v) {
  s->push_back(static_cast<char>(v >> 8));
  s->push_back(static_cast<char>(v));
}
void Put32Le(std::string* s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>(v >> (8 * i)));
}

}  // namespace

bool LooksLikePcap(std::string_view bytes) {
  if (bytes.size() < 4) return false;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint32_t le = Load32(p, false), be = Load32(p, true);
  return le == kMagicMicro || le == kMagicNano || be == kMagicMicro ||
         be == kMagicNano;
}

namespace {

// What the global header says about every packet record.
struct PcapFormat {
  bool swap = false;   // file byte order differs from little-endian
  bool nanos = false;  // nanosecond timestamps
  std::uint32_t link = 0;
};

bool ReadPcapHeader(std::string_view bytes, const std::string& name,
                    PcapFormat* format, std::string* error) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 24) {
    *error = At(name, 0,
                "truncated pcap header: " + std::to_string(bytes.size()) +
                    " of 24 bytes");
    return false;
  }
  const std::uint32_t le = Load32(data, false);
  format->swap = !(le == kMagicMicro || le == kMagicNano);
  const std::uint32_t magic = Load32(data, format->swap);
  if (magic != kMagicMicro && magic != kMagicNano) {
    *error = At(name, 0, "not a pcap file (bad magic number)");
    return false;
  }
  format->nanos = magic == kMagicNano;
  format->link = Load32(data + 20, format->swap) & 0xFFFFFFF;
  const std::uint32_t link = format->link;
  if (link != 1 && link != 113 && link != 101 && link != 228) {
    *error = At(name, 20,
                "pcap link type " + std::to_string(link) +
                    " is not Ethernet (1), Linux cooked (113) or raw IPv4 "
                    "(101, 228)");
    return false;
  }
  return true;
}

// One packet record's header, checked against what is left of the file.
struct PacketHeader {
  std::uint32_t seconds = 0;
  std::uint32_t fraction = 0;  // micro- or nanoseconds
  std::uint32_t captured = 0;
  std::uint32_t original = 0;
};

bool ReadPacketHeader(std::string_view bytes, std::size_t record,
                      const PcapFormat& format, const std::string& name,
                      PacketHeader* header, std::string* error) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() - record < 16) {
    *error = At(name, record, "truncated pcap packet header");
    return false;
  }
  header->seconds = Load32(data + record, format.swap);
  header->fraction = Load32(data + record + 4, format.swap);
  header->captured = Load32(data + record + 8, format.swap);
  header->original = Load32(data + record + 12, format.swap);
  const std::size_t left = bytes.size() - record - 16;
  if (header->captured > kMaxPacketBytes) {
    *error = At(name, record,
                "pcap packet length " + std::to_string(header->captured) +
                    " exceeds the limit of " + std::to_string(kMaxPacketBytes) +
                    " bytes");
    return false;
  }
  if (header->captured > left) {
    *error = At(name, record,
                "pcap packet of " + std::to_string(header->captured) +
                    " bytes runs past the end (" + std::to_string(left) +
                    " bytes left)");
    return false;
  }
  if ((!format.nanos && header->fraction >= 1000000u) ||
      (format.nanos && header->fraction >= 1000000000u)) {
    *error = At(name, record, "pcap timestamp fraction out of range");
    return false;
  }
  return true;
}

// The UDP datagram in the `n` captured bytes at `p` (ports, payload and the
// payload's offset from `p`); the reason it is skipped, or nullptr.
const char* Decapsulate(const unsigned char* p, std::size_t n,
                        std::uint32_t link, UdpDatagram* datagram) {
  std::size_t ip = 0;
  unsigned ethertype = 0x0800;
  if (link == 1) {
    if (n < 14) return "runt Ethernet frame";
    ethertype = Be16(p + 12);
    ip = 14;
    if (ethertype == 0x8100 && n >= 18) {
      ethertype = Be16(p + 16);
      ip = 18;
    }
  } else if (link == 113) {
    if (n < 16) return "runt Linux cooked frame";
    ethertype = Be16(p + 14);
    ip = 16;
  }
  if (ethertype != 0x0800 || n - ip < 20 || (p[ip] >> 4) != 4)
    return "not an IPv4 packet";
  const std::size_t ihl = 4u * (p[ip] & 0x0F);
  const std::size_t total = Be16(p + ip + 2);
  if (ihl < 20 || total < ihl + 8 || total > n - ip)
    return "malformed IPv4 header";
  if (p[ip + 9] != 17) return "not a UDP packet";
  if ((Be16(p + ip + 6) & 0x3FFF) != 0)
    return "IPv4 fragment (not reassembled)";
  const std::size_t udp = ip + ihl;
  const std::size_t udp_length = Be16(p + udp + 4);
  if (udp_length < 8 || udp_length > total - ihl) return "malformed UDP header";
  datagram->source_port = static_cast<int>(Be16(p + udp));
  datagram->destination_port = static_cast<int>(Be16(p + udp + 2));
  datagram->payload = std::string_view(
      reinterpret_cast<const char*>(p + udp + 8), udp_length - 8);
  datagram->payload_offset = udp + 8;
  return nullptr;
}

}  // namespace

bool ParsePcap(
    std::string_view bytes, const std::string& name,
    const std::function<bool(const UdpDatagram&, std::string*)>& on_datagram,
    std::map<std::string, std::int64_t>* skipped, std::int64_t* packets,
    std::string* error) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  PcapFormat format;
  if (!ReadPcapHeader(bytes, name, &format, error)) return false;
  std::size_t at = 24;
  while (at < bytes.size()) {
    PacketHeader header;
    if (!ReadPacketHeader(bytes, at, format, name, &header, error))
      return false;
    ++*packets;
    const std::size_t packet_offset = at + 16;
    at = packet_offset + header.captured;
    if (header.captured < header.original) {
      ++(*skipped)["packet cut short by the capture's snap length"];
      continue;
    }
    UdpDatagram datagram;
    const char* skip = Decapsulate(data + packet_offset, header.captured,
                                   format.link, &datagram);
    if (skip != nullptr) {
      ++(*skipped)[skip];
      continue;
    }
    datagram.unix_ns =
        static_cast<std::int64_t>(header.seconds) * 1000000000 +
        static_cast<std::int64_t>(header.fraction) * (format.nanos ? 1 : 1000);
    datagram.payload_offset += packet_offset;
    if (!on_datagram(datagram, error)) return false;
  }
  return true;
}

std::string PcapFromUdp(const std::vector<UdpPacket>& packets) {
  std::string out;
  Put32Le(&out, kMagicMicro);
  out += std::string("\x02\x00\x04\x00", 4);  // version 2.4
  Put32Le(&out, 0);                           // thiszone
  Put32Le(&out, 0);                           // sigfigs
  Put32Le(&out, 65535);                       // snaplen
  Put32Le(&out, 1);                           // Ethernet
  for (const UdpPacket& packet : packets) {
    std::string frame("\x02\x00\x00\x00\x00\x02\x02\x00\x00\x00\x00\x01", 12);
    Put16Be(&frame, 0x0800);
    std::string ip;
    const unsigned total =
        20 + 8 + static_cast<unsigned>(packet.payload.size());
    ip += '\x45';
    ip += '\x00';
    Put16Be(&ip, total);
    Put16Be(&ip, 0);       // identification
    Put16Be(&ip, 0x4000);  // don't fragment
    ip += '\x40';          // TTL
    ip += '\x11';          // UDP
    Put16Be(&ip, 0);       // checksum, below
    ip += std::string("\x0A\x00\x00\x01\x0A\x00\x00\x02", 8);
    std::uint32_t sum = 0;
    for (size_t i = 0; i < 20; i += 2)
      sum += Be16(reinterpret_cast<const unsigned char*>(ip.data()) + i);
    while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
    const unsigned checksum = ~sum & 0xFFFF;
    ip[10] = static_cast<char>(checksum >> 8);
    ip[11] = static_cast<char>(checksum);
    Put16Be(&ip, static_cast<unsigned>(packet.source_port));
    Put16Be(&ip, static_cast<unsigned>(packet.destination_port));
    Put16Be(&ip, 8 + static_cast<unsigned>(packet.payload.size()));
    Put16Be(&ip, 0);  // no UDP checksum (allowed over IPv4)
    frame += ip;
    frame += packet.payload;
    const std::int64_t seconds = packet.unix_ns / 1000000000;
    Put32Le(&out, static_cast<std::uint32_t>(seconds));
    Put32Le(&out,
            static_cast<std::uint32_t>((packet.unix_ns % 1000000000) / 1000));
    Put32Le(&out, static_cast<std::uint32_t>(frame.size()));
    Put32Le(&out, static_cast<std::uint32_t>(frame.size()));
    out += frame;
  }
  return out;
}

}  // namespace radarcal
