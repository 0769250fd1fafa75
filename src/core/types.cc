// Small helpers on the shared types.
#include "radarcal/core/types.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"

namespace radarcal {

int Network::FindRadar(const std::string& id) const {
  for (size_t i = 0; i < radars.size(); ++i) {
    if (radars[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> FlightLog::CountPerRadar() const {
  std::vector<int> counts(network.radars.size(), 0);
  for (const Measurement& m : measurements) ++counts[m.radar];
  return counts;
}

int FlightLog::RadarsSeen() const {
  const std::vector<int> counts = CountPerRadar();
  return static_cast<int>(
      std::count_if(counts.begin(), counts.end(), [](int c) { return c > 0; }));
}

bool FlightLog::HasElevation() const {
  return std::any_of(measurements.begin(), measurements.end(),
                     [](const Measurement& m) { return m.HasElevation(); });
}

bool IsKnownNorthDatum(const std::string& datum) {
  return datum == "true" || datum == "magnetic" || datum == "grid" ||
         datum == "platform";
}

std::vector<std::string> NorthDatumWarnings(const Network& network) {
  std::vector<std::string> warnings;
  for (const RadarSite& radar : network.radars) {
    if (radar.north_datum == "magnetic") {
      warnings.push_back("radar " + radar.id +
                         ": north datum is magnetic, so the correction "
                         "includes the magnetic declination (and deviation) "
                         "at the radar");
    } else if (radar.north_datum == "grid") {
      warnings.push_back("radar " + radar.id +
                         ": north datum is grid, so the correction includes "
                         "the grid convergence at the radar");
    } else if (radar.north_datum == "platform") {
      warnings.push_back("radar " + radar.id +
                         ": north datum is the platform heading, so the "
                         "correction holds only while the vehicle keeps the "
                         "heading it had during this flight");
    }
  }
  return warnings;
}

double CorrectionFromBias(double bias_rad) { return WrapToPi(-bias_rad); }

double BiasFromCorrection(double correction_rad) {
  return WrapToPi(-correction_rad);
}

Calibration FailedCalibration(const Network& network,
                              const std::string& estimator,
                              const std::string& message) {
  Calibration c;
  c.estimator = estimator;
  c.status = CalibrationStatus::kFailed;
  c.message = message;
  for (const RadarSite& radar : network.radars) {
    RadarCalibration r;
    r.id = radar.id;
    c.radars.push_back(r);
  }
  return c;
}

const char* CalibrationStatusName(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kConverged:
      return "converged";
    case CalibrationStatus::kFailed:
      return "failed";
  }
  return "failed";
}

const DiagnosticTest* RadarDiagnostics::Find(const std::string& name) const {
  for (const DiagnosticTest& test : tests) {
    if (test.name == name) return &test;
  }
  return nullptr;
}

AzimuthTerms RadarTruth::Terms() const {
  AzimuthTerms terms;
  terms[kHarmonic1Cos] = azimuth_harmonic1_cos_rad;
  terms[kHarmonic1Sin] = azimuth_harmonic1_sin_rad;
  terms[kHarmonic2Cos] = azimuth_harmonic2_cos_rad;
  terms[kHarmonic2Sin] = azimuth_harmonic2_sin_rad;
  terms[kRangeSlope] = azimuth_range_slope_rad_per_m;
  terms[kTiltEast] = tilt_rad * std::sin(tilt_direction_rad);
  terms[kTiltNorth] = tilt_rad * std::cos(tilt_direction_rad);
  return terms;
}

bool RadarCalibration::HasAzimuthTerms() const {
  for (double c : azimuth_terms) {
    if (!std::isnan(c)) return true;
  }
  return false;
}

}  // namespace radarcal
