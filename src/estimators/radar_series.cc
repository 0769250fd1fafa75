// Per-radar series and Eq. (25) interpolation.
#include "radarcal/estimators/radar_series.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radarcal/core/angles.h"
#include "radarcal/core/median.h"

namespace radarcal {

std::vector<RadarSeries> RadarSeries::FromLog(const FlightLog& log) {
  std::vector<RadarSeries> series(log.network.radars.size());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const Measurement& m = log.measurements[i];
    RadarSeries& s = series[m.radar];
    if (!s.time_s.empty() && m.time_s <= s.time_s.back()) continue;
    const double azimuth =
        s.azimuth_rad.empty()
            ? m.azimuth_rad
            : s.azimuth_rad.back() +
                  WrapToPi(m.azimuth_rad - s.azimuth_rad.back());
    s.time_s.push_back(m.time_s);
    s.range_m.push_back(m.range_m);
    s.azimuth_rad.push_back(azimuth);
    s.elevation_rad.push_back(m.elevation_rad);
    s.rows.push_back(static_cast<int>(i));
  }
  return series;
}

bool RadarSeries::InterpolateAt(double time_s, double max_gap_s,
                                InterpolatedReading* out) const {
  const auto after =
      std::lower_bound(this->time_s.begin(), this->time_s.end(), time_s);
  if (after == this->time_s.end()) return false;
  const int i1 = static_cast<int>(after - this->time_s.begin());
  if (*after == time_s) {
    *out = {range_m[i1], azimuth_rad[i1], elevation_rad[i1], i1, i1};
    return true;
  }
  if (i1 == 0) return false;
  const int i0 = i1 - 1;
  const double t0 = this->time_s[i0], t1 = this->time_s[i1];
  if (t1 - t0 > max_gap_s) return false;
  // Eq. (25): X(t_e) = X(t0) + (t_e - t0) / (t1 - t0) * (X(t1) - X(t0)).
  const double w = (time_s - t0) / (t1 - t0);
  out->range_m = range_m[i0] + w * (range_m[i1] - range_m[i0]);
  out->azimuth_rad = azimuth_rad[i0] + w * (azimuth_rad[i1] - azimuth_rad[i0]);
  out->elevation_rad =
      elevation_rad[i0] + w * (elevation_rad[i1] - elevation_rad[i0]);
  out->before = i0;
  out->after = i1;
  return true;
}

double RadarSeries::MedianInterval() const {
  if (time_s.size() < 2) return std::numeric_limits<double>::infinity();
  std::vector<double> gaps(time_s.size() - 1);
  for (size_t i = 1; i < time_s.size(); ++i)
    gaps[i - 1] = time_s[i] - time_s[i - 1];
  return Median(std::move(gaps));
}

}  // namespace radarcal
