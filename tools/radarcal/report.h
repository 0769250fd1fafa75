// Per-radar tables printed by calibrate and demo, and the exit code their
// results give.
#ifndef RADARCAL_TOOLS_REPORT_H_
#define RADARCAL_TOOLS_REPORT_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal::cli {

// One column group per estimator: correction +- sigma, used/outliers; with
// `truth`, the true correction and each estimator's error (estimated - true
// correction). The radar column is as wide as the longest id.
std::string CalibrationTable(const Network& network,
                             const std::vector<Calibration>& results,
                             const SimulationTruth* truth,
                             const std::vector<double>* crlb_rad = nullptr);

// The width of a right-aligned radar column that fits every id of `network`
// (at least 8), so that ids of any length keep a table aligned.
int IdColumnWidth(const Network& network);

// One "radarcal: warning: <estimator>: <warning>" line per warning of each
// result, for stderr.
std::string CalibrationWarnings(const std::vector<Calibration>& results);

// Prints one "radarcal: <estimator> failed: <why>" line on stderr per failed
// result and returns the exit code. It follows the estimator the user relies
// on: batch whenever it ran (a baseline beside it is for comparison, and its
// failure is reported but exits 0), else the only result (epoch_average
// alone). kExitEstimationFailed when that one failed, kExitOk otherwise.
int ExitCodeOf(const std::vector<Calibration>& results);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_REPORT_H_
