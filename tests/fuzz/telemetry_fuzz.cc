// libFuzzer harness of the drone telemetry CSV reader (ParseDroneLog, the
// `calibrate --drone_log` input) against a fixed network with an origin, with
// the default column names: any bytes give at least two fixes in strictly
// increasing time with finite positions and positive sigmas (or none), or one
// error line naming the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "radarcal/core/limits.h"
#include "radarcal/io/telemetry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  static const Network network = [] {
    Network n = FuzzSquareNetwork();
    n.origin = GeodeticPoint{54.3520, 18.6466, 0.0};
    return n;
  }();
  static const TelemetryColumns columns;
  const std::string name = "drone_log.csv";
  DroneTelemetry telemetry;
  std::string error;
  const bool ok =
      ParseDroneLog(std::string_view(reinterpret_cast<const char*>(data), size),
                    name, columns, network, &telemetry, &error);
  CheckOutcome(ok, error, name);
  if (!ok) return 0;
  FuzzAssert(telemetry.fixes.size() >= 2, "accepted fewer than 2 fixes");
  for (std::size_t i = 0; i < telemetry.fixes.size(); ++i) {
    const TelemetryFix& f = telemetry.fixes[i];
    FuzzAssert(std::abs(f.time_s) <= limits::kMaxAbsTimeS,
               "time outside its limit");
    FuzzAssert(i == 0 || telemetry.fixes[i - 1].time_s < f.time_s,
               "times do not increase");
    FuzzAssert(f.position_enu_m.allFinite(), "position not finite");
    FuzzAssert(f.position_enu_m.head<2>().lpNorm<Eigen::Infinity>() <=
                       limits::kMaxHorizontalM &&
                   std::abs(f.position_enu_m.z()) <= limits::kMaxAbsHeightM,
               "position outside its limits (core/limits.h)");
    for (int k = 0; k < 3; ++k) {
      const double s = f.sigma_enu_m[k];
      FuzzAssert(std::isnan(s) || (s > 0.0 && s < 1e4),
                 "sigma neither absent nor in (0, 1e4)");
    }
  }
  return 0;
}
