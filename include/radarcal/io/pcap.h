// The classic libpcap capture file (both byte orders, microsecond and
// nanosecond timestamps) holding Ethernet (optionally VLAN-tagged), Linux
// cooked (SLL) or raw IPv4 frames: the UDP datagrams in it, read from a byte
// buffer, and a writer of such a file. IP fragments and non-UDP packets are
// counted and skipped.
#ifndef RADARCAL_IO_PCAP_H_
#define RADARCAL_IO_PCAP_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace radarcal {

// True when the bytes start with one of the four pcap magic numbers.
bool LooksLikePcap(std::string_view bytes);

struct UdpDatagram {
  std::int64_t unix_ns = 0;  // capture time
  int source_port = 0;
  int destination_port = 0;
  std::string_view payload;
  std::size_t payload_offset = 0;  // in the capture file
};

// Calls `on_datagram` for every UDP datagram, in file order; counts skipped
// packets by reason in `skipped`. Errors read "name:offset: reason".
bool ParsePcap(
    std::string_view bytes, const std::string& name,
    const std::function<bool(const UdpDatagram&, std::string*)>& on_datagram,
    std::map<std::string, std::int64_t>* skipped, std::int64_t* packets,
    std::string* error);

// A datagram to write: Ethernet / IPv4 / UDP from 10.0.0.1 to 10.0.0.2.
struct UdpPacket {
  std::int64_t unix_ns = 0;
  int source_port = 0;
  int destination_port = 0;
  std::string payload;
};

// A little-endian, microsecond pcap file of Ethernet frames.
std::string PcapFromUdp(const std::vector<UdpPacket>& packets);

}  // namespace radarcal

#endif  // RADARCAL_IO_PCAP_H_
