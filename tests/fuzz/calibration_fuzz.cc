// libFuzzer harness of the calibration.json reader (ParseCalibrations): any
// bytes give results whose corrections are null (NaN: a radar without one) or
// in [-360, 360] degrees, or one error line naming the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.h"
#include "radarcal/io/calibration_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  const std::string name = "calibration.json";
  std::vector<Calibration> results;
  std::string error;
  const bool ok =
      ParseCalibrations(std::string(reinterpret_cast<const char*>(data), size),
                        name, &results, &error);
  CheckOutcome(ok, error, name);
  if (!ok) return 0;
  for (const Calibration& c : results) {
    for (const RadarCalibration& r : c.radars) {
      const double c_rad = r.azimuth_correction_rad;
      FuzzAssert(std::isnan(c_rad) || std::abs(c_rad) <= 2.0 * M_PI + 1e-12,
                 "correction outside [-360, 360] degrees", r.id);
    }
  }
  return 0;
}
