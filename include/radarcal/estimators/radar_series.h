// One radar's measurements as time series with the azimuth unwrapped
// (continuous across 0/360), and the paper's linear interpolation to a common
// moment (Eq. 25).
#ifndef RADARCAL_ESTIMATORS_RADAR_SERIES_H_
#define RADARCAL_ESTIMATORS_RADAR_SERIES_H_

#include <vector>

#include "radarcal/core/types.h"

namespace radarcal {

// A radar's reading brought to one moment.
struct InterpolatedReading {
  double range_m = 0.0;
  double azimuth_rad = 0.0;     // unwrapped; wrap before use in a residual
  double elevation_rad = kNaN;  // NaN when either neighbour has none
  int before = -1;              // series indices of the bracketing measurements
  int after = -1;
};

struct RadarSeries {
  std::vector<double> time_s;
  std::vector<double> range_m;
  // Unwrapped: consecutive values differ by < pi.
  std::vector<double> azimuth_rad;
  std::vector<double> elevation_rad;
  std::vector<int> rows;  // index of each sample in FlightLog::measurements

  // One series per radar of the network (empty for radars without
  // measurements). Rows with the same time as the previous row of that radar
  // are skipped.
  static std::vector<RadarSeries> FromLog(const FlightLog& log);

  int size() const { return static_cast<int>(time_s.size()); }

  // Eq. (25): linear interpolation between the measurements immediately
  // preceding (t0 <= t) and following (t1 >= t) the moment t, for range and
  // (unwrapped) azimuth, and for elevation when both have one. Fails when t
  // lies outside the series or t1 - t0 exceeds max_gap_s. At a measurement's
  // own time it returns it.
  bool InterpolateAt(double time_s, double max_gap_s,
                     InterpolatedReading* out) const;

  // Median spacing between consecutive samples (s); +inf with fewer than 2
  // samples.
  double MedianInterval() const;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_RADAR_SERIES_H_
