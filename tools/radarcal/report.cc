// Plain-text per-radar tables.
#include "report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli.h"
#include "radarcal/core/angles.h"

namespace radarcal::cli {
namespace {

std::string Printf(const char* format, double a, double b = 0.0) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

std::string Pad(const std::string& s, size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

}  // namespace

int IdColumnWidth(const Network& network) {
  size_t width = 8;
  for (const RadarSite& site : network.radars)
    width = std::max(width, site.id.size() + 2);
  return static_cast<int>(width);
}

std::string CalibrationTable(const Network& network,
                             const std::vector<Calibration>& results,
                             const SimulationTruth* truth,
                             const std::vector<double>* crlb_rad) {
  const size_t id_width = IdColumnWidth(network);
  std::string out = Pad("radar", id_width);
  if (truth != nullptr) out += Pad("true corr", 12);
  if (crlb_rad != nullptr) out += Pad("CRLB", 9);
  for (const Calibration& c : results) {
    out += "  | " + Pad(c.estimator + " corr +- sigma", 28);
    if (truth != nullptr) out += Pad("error", 9);
    out += Pad("used/outl", 12);
  }
  out += "\n";
  for (size_t r = 0; r < network.radars.size(); ++r) {
    out += Pad(network.radars[r].id, id_width);
    double expected = kNaN;
    if (truth != nullptr) {
      expected =
          RadToDeg(CorrectionFromBias(truth->radars[r].azimuth_bias_rad));
      out += Pad(Printf("%.4f", expected), 12);
    }
    if (crlb_rad != nullptr) {
      out += Pad(Printf("%.4f", RadToDeg((*crlb_rad)[r])), 9);
    }
    for (const Calibration& c : results) {
      const RadarCalibration& rc = c.radars[r];
      const double corr = RadToDeg(rc.azimuth_correction_rad);
      const double sigma = RadToDeg(rc.azimuth_correction_sigma_rad);
      std::string cell = "--";
      if (c.IsUsable() && std::isfinite(corr)) {
        cell = Printf("%.4f", corr) +
               (std::isfinite(sigma) ? Printf(" +- %.4f deg", sigma) : " deg");
      }
      out += "  | " + Pad(cell, 28);
      if (truth != nullptr) {
        out += Pad(
            c.IsUsable() && std::isfinite(corr)
                ? Printf("%+.4f", RadToDeg(WrapToPi(DegToRad(corr - expected))))
                : "--",
            9);
      }
      out += Pad(std::to_string(rc.detections_used) + "/" +
                     std::to_string(rc.outliers),
                 12);
    }
    out += "\n";
  }
  for (const Calibration& c : results) {
    if (!c.IsUsable()) continue;
    if (c.azimuth_model != "constant" && !c.azimuth_model.empty())
      out += c.estimator + " azimuth model: " + c.azimuth_model + "\n";
    if (c.height_model != "constant" && !c.height_model.empty())
      out += c.estimator + " height model: " + c.height_model + "\n";
    if (c.nuisance_model != "constant" && !c.nuisance_model.empty()) {
      out += c.estimator + " range bias and clock offset: " + c.nuisance_model +
             "\n";
    }
    for (const ModelTest& t : c.model_tests) {
      out += c.estimator + " " + t.radar + " " + t.term +
             Printf(": Wald %.1f, p = %.2g", t.statistic, t.p_value) +
             (std::isfinite(t.inflation)
                  ? Printf(", sigma growth %.2fx", t.inflation)
                  : std::string()) +
             (t.kept ? ": kept" : ": dropped, " + t.reason) + "\n";
    }
    for (const RadarCalibration& rc : c.radars) {
      if (!rc.HasAzimuthTerms()) continue;
      out += c.estimator + " " + rc.id + " azimuth model:";
      for (int k = 0; k < kNumAzimuthTerms; ++k) {
        if (std::isnan(rc.azimuth_terms[k])) continue;
        const double scale = AzimuthTermUnitScale(k);
        out += std::string(" ") + AzimuthTermName(k) +
               Printf(" %+.4f +- %.4f", rc.azimuth_terms[k] * scale,
                      rc.azimuth_term_sigmas[k] * scale) +
               (k == kRangeSlope ? " deg/km" : " deg");
      }
      if (HasTilt(rc.azimuth_terms)) {
        const double east = rc.azimuth_terms[kTiltEast];
        const double north = rc.azimuth_terms[kTiltNorth];
        out += Printf(" (tilt %.4f deg toward %.1f deg)",
                      RadToDeg(std::hypot(east, north)),
                      RadToDeg(WrapToTwoPi(std::atan2(east, north))));
      }
      out += "\n";
    }
  }
  for (const Calibration& c : results) {
    out += c.estimator + ": " + CalibrationStatusName(c.status) +
           (c.message.empty() ? "" : " (" + c.message + ")");
    if (c.solve_time_s > 0.0) out += Printf(", %.1f ms", 1e3 * c.solve_time_s);
    out += "\n";
  }
  return out;
}

std::string CalibrationWarnings(const std::vector<Calibration>& results) {
  std::string out;
  for (const Calibration& c : results) {
    for (const std::string& w : c.warnings)
      out += "radarcal: warning: " + c.estimator + ": " + w + "\n";
  }
  return out;
}

int ExitCodeOf(const std::vector<Calibration>& results) {
  if (results.empty()) return kExitOk;
  const Calibration* relied_on = &results.front();
  for (const Calibration& c : results) {
    if (c.estimator == "batch") relied_on = &c;
  }
  for (const Calibration& c : results) {
    if (c.IsUsable()) continue;
    const std::string note =
        &c == relied_on ? ""
                        : " (a comparison only: the exit code follows " +
                              relied_on->estimator + ")";
    std::fprintf(stderr, "radarcal: %s failed: %s%s\n", c.estimator.c_str(),
                 c.message.c_str(), note.c_str());
  }
  return relied_on->IsUsable() ? kExitOk : kExitEstimationFailed;
}

}  // namespace radarcal::cli
