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
  std::vector<std::string> header = {"time_s", "east_m", "north_m", "up_m"};
  if (sigmas) {
    header.insert(header.end(),
                  {"sigma_east_m", "sigma_north_m", "sigma_up_m"});
  }
  std::string csv = CsvHeader(header);
  CsvLine line;
  for (const TrajectorySample& s : samples) {
    line.Fixed(s.time_s, 6);
    for (int k = 0; k < 3; ++k) line.Fixed(s.position_enu_m[k], 4);
    if (sigmas) {
      for (int k = 0; k < 3; ++k) line.Cell(s.sigma_enu_m[k], 4);
    }
    line.AppendTo(&csv);
  }
  return csv;
}

std::string ResidualsToCsv(const Network& network,
                           const std::vector<ResidualRecord>& residuals) {
  std::string csv = CsvHeader({"time_s", "radar_id", "range_residual_m",
                               "azimuth_residual_deg", "elevation_residual_deg",
                               "robust_weight", "outlier"});
  CsvLine line;
  for (const ResidualRecord& r : residuals) {
    line.Fixed(r.time_s, 6)
        .Text(network.radars[r.radar].id)
        .Cell(r.range_residual_m, 4)
        .Cell(RadToDeg(r.azimuth_residual_rad), 6)
        .Cell(RadToDeg(r.elevation_residual_rad), 6)
        .Fixed(r.robust_weight, 4)
        .Flag(r.outlier)
        .AppendTo(&csv);
  }
  return csv;
}

std::string EpochDeltasToCsv(const Network& network,
                             const std::vector<EpochSolution>& epochs) {
  std::string csv = CsvHeader(
      {"time_s", "radar_id", "delta_deg", "east_m", "north_m", "iterations"});
  CsvLine line;
  for (const EpochSolution& e : epochs) {
    for (size_t r = 0; r < e.delta_rad.size(); ++r) {
      line.Fixed(e.time_s, 6)
          .Text(network.radars[r].id)
          .Fixed(RadToDeg(e.delta_rad[r]), 6)
          .Fixed(e.position_en_m.x(), 3)
          .Fixed(e.position_en_m.y(), 3)
          .Integer(e.iterations)
          .AppendTo(&csv);
    }
  }
  return csv;
}

}  // namespace radarcal
