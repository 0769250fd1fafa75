// libFuzzer harness of the pcap capture reader (ParsePcap): every datagram it
// passes on must lie inside the capture (each payload byte is read, so ASan
// sees an overrun), and a refusal is one error line naming the input.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "radarcal/io/pcap.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  const std::string name = "capture.pcap";
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::map<std::string, std::int64_t> skipped;
  std::int64_t packets = 0;
  std::string error;
  volatile unsigned sum = 0;
  const bool ok = ParsePcap(
      bytes, name,
      [&](const UdpDatagram& datagram, std::string*) {
        FuzzAssert(datagram.payload_offset + datagram.payload.size() <= size &&
                       datagram.payload.data() ==
                           bytes.data() + datagram.payload_offset,
                   "payload outside the capture");
        for (char c : datagram.payload) sum += static_cast<unsigned char>(c);
        return true;
      },
      &skipped, &packets, &error);
  CheckOutcome(ok, error, name);
  return 0;
}
