// Trajectory and residual tables.
#include "radarcal/io/tables_io.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/io/format.h"
#include "radarcal/io/measurements_io.h"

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

const std::vector<std::string>& ResidualColumns() {
  static const std::vector<std::string> columns = {
      "estimator",
      "input_row",
      "input_line",
      "time_s",
      "radar_id",
      "track_id",
      "range_m",
      "range_predicted_m",
      "range_residual_m",
      "range_residual_whitened",
      "azimuth_deg",
      "azimuth_predicted_deg",
      "azimuth_residual_deg",
      "azimuth_residual_whitened",
      "elevation_deg",
      "elevation_predicted_deg",
      "elevation_residual_deg",
      "elevation_residual_whitened",
      "robust_weight",
      "outlier",
      "excluded"};
  return columns;
}

std::string ResidualsToCsv(const FlightLog& log, const std::string& estimator,
                           const std::vector<ResidualRecord>& residuals,
                           bool header) {
  std::string csv = header ? CsvHeader(ResidualColumns()) : "";
  CsvLine line;
  for (size_t i = 0; i < residuals.size(); ++i) {
    const ResidualRecord& r = residuals[i];
    const Measurement* m =
        i < log.measurements.size() ? &log.measurements[i] : nullptr;
    line.Text(estimator);
    if (m != nullptr && m->row >= 0) {
      line.Integer(m->row).Integer(m->line);
    } else {
      line.Text("").Text("");
    }
    line.Fixed(r.time_s, 6)
        .Text(log.network.radars[r.radar].id)
        .Text(m != nullptr ? m->track_id : "");
    // Predicted = measured - residual: the model's value of the reading,
    // the estimated bias (and range bias) included.
    const double range = m != nullptr ? m->range_m : kNaN;
    line.Cell(range, 6)
        .Cell(range - r.range_residual_m, 6)
        .Cell(r.range_residual_m, 6)
        .Cell(r.range_whitened, 6);
    if (m != nullptr) {
      line.Text(FormatAzimuthDeg(m->azimuth_rad));
      line.Text(std::isfinite(r.azimuth_residual_rad)
                    ? FormatAzimuthDeg(m->azimuth_rad - r.azimuth_residual_rad)
                    : "");
    } else {
      line.Text("").Text("");
    }
    line.Cell(RadToDeg(r.azimuth_residual_rad), 6).Cell(r.azimuth_whitened, 6);
    const double elevation = m != nullptr ? m->elevation_rad : kNaN;
    line.Cell(RadToDeg(elevation), 9)
        .Cell(RadToDeg(elevation - r.elevation_residual_rad), 9)
        .Cell(RadToDeg(r.elevation_residual_rad), 6)
        .Cell(r.elevation_whitened, 6)
        .Fixed(r.robust_weight, 4)
        .Flag(r.outlier)
        .Flag(r.excluded)
        .AppendTo(&csv);
  }
  return csv;
}

std::string EpochDeltasToCsv(const Network& network,
                             const std::vector<EpochSolution>& epochs) {
  std::string csv = CsvHeader({"time_s", "radar_id", "delta_deg", "east_m",
                               "north_m", "gauss_newton_iterations"});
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
