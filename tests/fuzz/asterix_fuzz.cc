// libFuzzer harness of the ASTERIX CAT048 reader (raw data blocks, or a pcap
// capture when the bytes start with a pcap magic) with a fixed --network of
// SAC/SIC 25/1..25/4: any bytes give detections that measurements.csv would
// accept, of known radars, or one
// error line (the read's names the input).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "radarcal/io/asterix048.h"

namespace {

radarcal::ImportOptions FixedOptions() {
  radarcal::Network network;
  const double corners[4][2] = {{-1000.0, -1000.0},
                                {1000.0, -1000.0},
                                {1000.0, 1000.0},
                                {-1000.0, 1000.0}};
  for (int i = 0; i < 4; ++i) {
    radarcal::RadarSite radar;
    radar.id = "R" + std::to_string(i + 1);
    radar.position_enu_m = Eigen::Vector3d(corners[i][0], corners[i][1], 2.0);
    radar.asterix_sac = 25;
    radar.asterix_sic = i + 1;
    network.radars.push_back(radar);
  }
  radarcal::ImportOptions options;
  options.network = network;
  return options;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  static const ImportOptions options = FixedOptions();
  const std::string name = "capture.ast";
  ImportBuilder builder(options, "asterix048");
  std::string error;
  const bool ok = ParseAsterix048(
      std::string_view(reinterpret_cast<const char*>(data), size), name,
      &builder, &error);
  CheckOutcome(ok, error, name);
  if (!ok) return 0;
  ImportedLog log;
  const bool finished = FinishAsterix048(&builder, &log, &error);
  CheckOutcome(finished, error, name, /*named=*/false);
  if (!finished) return 0;
  CheckImportedLog(log);
  return 0;
}
