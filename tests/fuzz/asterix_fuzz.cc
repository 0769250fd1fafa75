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
  radarcal::ImportOptions options;
  options.network = radarcal::FuzzSquareNetwork();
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
