// libFuzzer harness of the measurements.csv reader (ParseMeasurements) against
// a fixed valid network of radars R1..R4: any bytes give finite measurements
// of known radars in time order, or one error line naming the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.h"
#include "radarcal/core/limits.h"
#include "radarcal/io/measurements_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  static const Network network = radarcal::FuzzSquareNetwork();
  const std::string name = "measurements.csv";
  std::vector<Measurement> rows;
  std::string error;
  const bool ok = ParseMeasurements(
      std::string_view(reinterpret_cast<const char*>(data), size), name,
      network, &rows, &error);
  CheckOutcome(ok, error, name);
  if (!ok) return 0;
  FuzzAssert(!rows.empty(), "accepted no rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Measurement& m = rows[i];
    FuzzAssert(m.radar >= 0 && m.radar < 4, "radar index out of range");
    FuzzAssert(std::abs(m.time_s) <= limits::kMaxAbsTimeS && m.range_m > 0.0 &&
                   m.range_m <= limits::kMaxRangeM &&
                   std::isfinite(m.azimuth_rad),
               "value outside its limits (core/limits.h)");
    FuzzAssert(i == 0 || rows[i - 1].time_s <= m.time_s, "rows not sorted");
  }
  return 0;
}
