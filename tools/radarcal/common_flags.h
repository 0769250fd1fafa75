// Flags shared by several commands, and the estimator options they build. Each
// command's own flags live at the top of its file.
#ifndef RADARCAL_TOOLS_COMMON_FLAGS_H_
#define RADARCAL_TOOLS_COMMON_FLAGS_H_

#include <gflags/gflags.h>

#include <string>
#include <vector>

#include "output_folder.h"
#include "radarcal/core/types.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/sim/simulator.h"

DECLARE_string(problem);
DECLARE_string(data_dir);
DECLARE_uint64(seed);
DECLARE_string(output_dir);
DECLARE_string(network);
DECLARE_string(measurements);
DECLARE_string(estimator);
DECLARE_string(track_id);

namespace radarcal::cli {

// The batch estimator's flags and the baseline's flags (for command tables):
// one gflags flag per field of the option tables (estimators/option_table.h),
// registered at start-up with the struct's default.
extern const std::vector<std::string> kBatchFlags;
extern const std::vector<std::string> kBaselineFlags;

// Options from the flags; false with a reason on a bad value. `known_height_m`
// is the drone height a simulated problem knows (NaN for a log);
// --target_height_m wins.
bool BatchOptionsFromFlags(BatchOptions* options, std::string* why);
bool EpochAverageOptionsFromFlags(const Network& network, double known_height_m,
                                  EpochAverageOptions* options,
                                  std::string* why);

// `relative` (e.g. "data/paper_reference.json") in the bundled data folder
// (io/data_dir.h: --data_dir, $RADARCAL_DATA_DIR, or share/radarcal of the
// binary's prefix); false with a reason when the folder is not found.
bool BundledDataPath(const std::string& relative, std::string* path,
                     std::string* why);

// --problem, or the default: the bundled paper 4-radar network.
bool ProblemPathFromFlags(std::string* path, std::string* why);

// Writes a simulated flight's truth.json and trajectory_truth.csv (the true
// path every `trajectory_step_s` seconds).
bool WriteTruthFiles(const SimulatedFlight& flight, double trajectory_step_s,
                     OutputFolder* out, std::string* error);

// Writes a simulated flight as simulate does: network.json, measurements.csv
// and the truth files.
bool WriteSimulatedFlight(const SimulatedFlight& flight,
                          double trajectory_step_s, OutputFolder* out,
                          std::string* error);

// Keeps only the rows of one track (no-op for an empty id); fails when nothing
// is left or fewer than 2 radars remain.
bool FilterTrack(const std::string& track_id, FlightLog* log, std::string* why);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_COMMON_FLAGS_H_
