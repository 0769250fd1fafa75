// One Monte Carlo run's outcome, and its serialisations: a JSON line in
// records.jsonl (the checkpoint, one complete line per run), and the tidy rows
// of runs.csv and timings.csv. Everything but the wall times is a deterministic
// function of (problem, study seed, run index, options), so runs.csv is
// byte-identical whatever the threads, shards or resumes; the wall times live
// in timings.csv.
#ifndef RADARCAL_STUDY_RECORDS_H_
#define RADARCAL_STUDY_RECORDS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal {

// One residual test of one radar on one run (estimators/diagnostics.h).
struct DiagnosticOutcome {
  std::string test;
  double p_value = kNaN;
  double conditional_p_value = kNaN;
  bool failed = false;
  double effect = kNaN;  // in the test's unit
  double effect_sigma = kNaN;
};

// One estimator's result on one run. Angles in degrees, as in the files.
struct EstimatorOutcome {
  std::string estimator;
  bool converged = false;
  // Solver iterations, and the file key that says what they count
  // (Calibration::iterations_key).
  std::string iterations_key = "iterations";
  int iterations = 0;
  double solve_ms = 0.0;  // wall time (not deterministic)
  // Per radar: the estimated correction, error_deg = estimated - true
  // correction (wrapped; the constant azimuth error left after applying the
  // correction) and the reported 1-sigma; NaN if failed or none.
  std::vector<double> azimuth_correction_deg;
  std::vector<double> error_deg;
  std::vector<double> azimuth_correction_sigma_deg;
  // Per radar: detections in the flight, used, and rejected as outliers
  // (RadarCalibration).
  std::vector<int> detections;
  std::vector<int> detections_used;
  std::vector<int> outliers;
  // Per radar: the azimuth model it was fitted with ("constant", "harmonic",
  // ...; --azimuth_model=auto chooses it); empty when the estimator has none.
  std::vector<std::string> azimuth_models;
  // The drone height model it was fitted with (Calibration::height_model:
  // "constant", "profile", "auto: ..."); empty when the estimator has none.
  std::string height_model;
  // Per radar: the range bias and clock offset it was fitted with
  // ("constant", "range_bias", "clock_offset", "range_bias+clock_offset";
  // --model=auto chooses them); empty when the estimator has none.
  std::vector<std::string> nuisance_models;
  // Per radar: its residual tests that ran (batch); empty when none did.
  std::vector<std::vector<DiagnosticOutcome>> diagnostics;
};

struct RunRecord {
  long run = 0;  // index within the study
  // The flight's seed: radarcal simulate --seed reproduces it.
  std::uint64_t seed = 0;
  std::vector<RadarTruth> truth;
  std::vector<double> crlb_deg;  // per radar (NaN when not computed)
  std::vector<EstimatorOutcome> outcomes;
};

// One JSON object on one line (no newline). Doubles round-trip exactly.
std::string RecordToJsonLine(const RunRecord& record);

// Parses a line; false for a malformed or incomplete line (a torn checkpoint
// tail).
bool RecordFromJsonLine(const std::string& line, RunRecord* record);

// improvement_pct: the paper's measure, (|before| - |after|) / |before| * 100.
double ImprovementPercent(double before, double after);  // one unit

// The columns of runs.csv (README, "Output files").
const std::vector<std::string>& RunsColumns();

// runs.csv: one row per run x radar x estimator, sorted as given.
std::string RunsCsv(const std::vector<RunRecord>& records);

// timings.csv: run, estimator, solve_ms, lm_iterations,
// gauss_newton_iterations (the one that is not the estimator's empty), status.
std::string TimingsCsv(const std::vector<RunRecord>& records);

// diagnostics.csv: one row per run x radar x estimator x residual test that
// ran: run, seed, radar_id, estimator, test, p_value, conditional_p_value,
// failed, effect, effect_sigma (deterministic, like runs.csv).
std::string DiagnosticsCsv(const std::vector<RunRecord>& records);

}  // namespace radarcal

#endif  // RADARCAL_STUDY_RECORDS_H_
