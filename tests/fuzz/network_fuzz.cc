// libFuzzer harness of the network.json reader (ParseNetwork): any bytes give
// a network whose radars have finite positions and valid ids, or one error
// line naming the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.h"
#include "radarcal/io/network_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  const std::string name = "network.json";
  Network network;
  std::string error;
  const bool ok =
      ParseNetwork(std::string(reinterpret_cast<const char*>(data), size), name,
                   &network, &error);
  CheckOutcome(ok, error, name);
  if (!ok) return 0;
  FuzzAssert(!network.radars.empty(), "accepted a network without radars");
  for (const RadarSite& radar : network.radars) {
    FuzzAssert(radar.position_enu_m.allFinite(), "non-finite position",
               radar.id);
    FuzzAssert(!radar.id.empty() && radar.id.size() <= 64, "bad id", radar.id);
    FuzzAssert(network.FindRadar(radar.id) >= 0, "id not found", radar.id);
  }
  return 0;
}
