// The friend drone's own GNSS log (calibrate --drone_log): fixes of its
// position in the network's ENU frame at the log's own clock.
#ifndef RADARCAL_CORE_TELEMETRY_H_
#define RADARCAL_CORE_TELEMETRY_H_

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace radarcal {

// One fix: stamped time = true time + the log's clock offset.
struct TelemetryFix {
  double time_s = 0.0;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  // 1-sigma per axis; NaN when the log gives none.
  Eigen::Vector3d sigma_enu_m =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int line = 0;  // 1-based line in the log, 0 if synthetic
};

// A drone log, fixes sorted by time; empty: no log.
struct DroneTelemetry {
  std::vector<TelemetryFix> fixes;

  bool empty() const { return fixes.empty(); }
};

}  // namespace radarcal

#endif  // RADARCAL_CORE_TELEMETRY_H_
