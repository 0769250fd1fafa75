// calibration.json (written by `radarcal calibrate`, read by `radarcal apply`)
// and truth.json (written by `radarcal simulate`). README, "File formats".
#ifndef RADARCAL_IO_CALIBRATION_IO_H_
#define RADARCAL_IO_CALIBRATION_IO_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal {

// The JSON text of the results, one entry per estimator, with the schema
// version (io/schema.h) and the network's radar positions (ENU, and WGS-84
// when it has an origin). A result that is not usable has null corrections, so
// nothing can be applied from it by mistake.
std::string CalibrationsToJson(const Network& network,
                               const std::vector<Calibration>& results);

bool WriteCalibrations(const std::string& path, const Network& network,
                       const std::vector<Calibration>& results,
                       std::string* error);

// Reads calibration.json: every result with its status and per-radar
// corrections. Reads schema 1 files too ("id", "measurements_used").
bool ReadCalibrations(const std::string& path,
                      std::vector<Calibration>* results, std::string* error);
// ReadCalibrations on the text of a calibration.json; `name` stands for the
// path in messages.
bool ParseCalibrations(std::string text, const std::string& name,
                       std::vector<Calibration>* results, std::string* error);

std::string TruthToJson(const SimulationTruth& truth);

bool WriteTruth(const std::string& path, const SimulationTruth& truth,
                std::string* error);

bool ReadTruth(const std::string& path, SimulationTruth* truth,
               std::string* error);

}  // namespace radarcal

#endif  // RADARCAL_IO_CALIBRATION_IO_H_
