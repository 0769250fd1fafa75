// The version of the files radarcal writes (README, "Output files"): one number
// for the whole set, the "schema_version" key of every JSON file it writes. A
// CSV file is described by the JSON file written beside it: calibration.json
// for trajectory.csv, residuals.csv and epoch_deltas.csv; study.json for
// records.jsonl, runs.csv, timings.csv, diagnostics.csv and histograms.csv;
// truth.json for trajectory_truth.csv and tracks_truth.csv. A change of any
// key, column, unit or meaning bumps it. The inputs network.json and
// measurements.csv are not versioned: their format does not change.
//
// Version 1: files without "schema_version" (calibration.json and study.json
// had "format_version"). Version 2: one vocabulary (radar_id, units in names,
// error_deg = estimated - true correction, degrees in records.jsonl), counts
// named by what they count, residuals with their input row and predictions,
// trajectory sigmas, the network in calibration.json, full histograms.
#ifndef RADARCAL_IO_SCHEMA_H_
#define RADARCAL_IO_SCHEMA_H_

namespace radarcal {

inline constexpr int kSchemaVersion = 2;

}  // namespace radarcal

#endif  // RADARCAL_IO_SCHEMA_H_
