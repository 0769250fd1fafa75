// Per-radar tables printed by calibrate and demo.
#ifndef RADARCAL_TOOLS_REPORT_H_
#define RADARCAL_TOOLS_REPORT_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal::cli {

// One column group per estimator: correction +- sigma, used/outliers; with
// `truth`, the true correction and each estimator's error. Warnings follow the
// table.
std::string CalibrationTable(const Network& network,
                             const std::vector<Calibration>& results,
                             const SimulationTruth* truth,
                             const std::vector<double>* crlb_rad = nullptr);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_REPORT_H_
