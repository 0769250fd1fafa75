// Simulated drone logs (sim/telemetry_sim.h).
#include "radarcal/sim/telemetry_sim.h"

#include <algorithm>
#include <cmath>

#include "radarcal/sim/random.h"

namespace radarcal {

DroneTelemetry SimulateTelemetry(const FlightPath& path, std::uint64_t seed,
                                 const TelemetrySimOptions& options) {
  DroneTelemetry log;
  Rng rng(DeriveSeed(seed, kTelemetryStreamOffset));
  const double end = options.end_s < 0.0
                         ? path.duration_s()
                         : std::min(options.end_s, path.duration_s());
  const Eigen::Vector3d sigma(options.sigma_h_m, options.sigma_h_m,
                              options.sigma_v_m);
  for (long k = 0;; ++k) {
    const double t = options.start_s + k / options.rate_hz;
    if (t > end) break;
    TelemetryFix fix;
    fix.time_s = t + options.clock_offset_s;
    const Eigen::Vector3d noise(rng.Normal(), rng.Normal(), rng.Normal());
    fix.position_enu_m = path.Position(t) + sigma.cwiseProduct(noise);
    if (options.write_sigmas) fix.sigma_enu_m = sigma;
    log.fixes.push_back(fix);
  }
  return log;
}

}  // namespace radarcal
