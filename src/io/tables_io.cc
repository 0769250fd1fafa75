// Trajectory and residual tables.
#include "radarcal/io/tables_io.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/io/format.h"

namespace radarcal {

std::string TrajectoryToCsv(const std::vector<TrajectorySample>& samples) {
  const bool sigmas = std::any_of(
      samples.begin(), samples.end(),
      [](const auto& s) { return std::isfinite(s.sigma_enu_m.x()); });
  std::string csv = "time_s,east_m,north_m,up_m";
  if (sigmas) csv += ",sigma_east_m,sigma_north_m,sigma_up_m";
  csv += "\n";
  for (const TrajectorySample& s : samples) {
    csv += FormatFixed(s.time_s, 6);
    for (int k = 0; k < 3; ++k)
      csv += "," + FormatFixed(s.position_enu_m[k], 4);
    if (sigmas) {
      for (int k = 0; k < 3; ++k) csv += "," + FormatCell(s.sigma_enu_m[k], 4);
    }
    csv += "\n";
  }
  return csv;
}

std::string ResidualsToCsv(const Network& network,
                           const std::vector<ResidualRecord>& residuals) {
  std::string csv =
      "time_s,radar_id,range_residual_m,azimuth_residual_deg,elevation_"
      "residual_deg,"
      "robust_weight,outlier\n";
  for (const ResidualRecord& r : residuals) {
    csv += FormatFixed(r.time_s, 6) + "," + network.radars[r.radar].id + "," +
           FormatCell(r.range_residual_m, 4) + "," +
           FormatCell(RadToDeg(r.azimuth_residual_rad), 6) + ",";
    if (std::isfinite(r.elevation_residual_rad)) {
      csv += FormatFixed(RadToDeg(r.elevation_residual_rad), 6);
    }
    csv += "," + FormatFixed(r.robust_weight, 4) + "," +
           (r.outlier ? "1" : "0") + "\n";
  }
  return csv;
}

std::string EpochDeltasToCsv(const Network& network,
                             const std::vector<EpochSolution>& epochs) {
  std::string csv = "time_s,radar_id,delta_deg,east_m,north_m,iterations\n";
  for (const EpochSolution& e : epochs) {
    for (size_t r = 0; r < e.delta_rad.size(); ++r) {
      csv += FormatFixed(e.time_s, 6) + "," + network.radars[r].id + "," +
             FormatFixed(RadToDeg(e.delta_rad[r]), 6) + "," +
             FormatFixed(e.position_en_m.x(), 3) + "," +
             FormatFixed(e.position_en_m.y(), 3) + "," +
             std::to_string(e.iterations) + "\n";
    }
  }
  return csv;
}

}  // namespace radarcal
