// libFuzzer harness of the SAPIENT stream reader: the bytes are read with each
// framing (auto, 4-byte little-endian prefix, varint) into a fresh import
// without --network, and a stream that reads is finished. Each step gives a
// log that measurements.csv would accept or one error line (the read's names
// the input).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "radarcal/io/sapient.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  const std::string name = "flight.sapient";
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (SapientFraming framing :
       {SapientFraming::kAuto, SapientFraming::kPrefix32Le,
        SapientFraming::kVarint}) {
    ImportBuilder builder(ImportOptions(), "sapient");
    std::string error;
    const bool ok = ParseSapient(bytes, name, framing, &builder, &error);
    CheckOutcome(ok, error, name);
    if (!ok) continue;
    ImportedLog log;
    const bool finished = FinishSapient(&builder, &log, &error);
    CheckOutcome(finished, error, name, /*named=*/false);
    if (!finished) continue;
    CheckImportedLog(log);
  }
  return 0;
}
