// The association study: N simulated flights of a scene problem, each run
// through AssociateFriend and calibrated by batch twice, on the association's
// rows and on the clean single-target flight of the same seed (the friend's
// rows alone: the same problem without its scene). Run i flies seed
// DeriveSeed(study seed, i), as the Monte Carlo study does.
#ifndef RADARCAL_STUDY_ASSOCIATION_STUDY_H_
#define RADARCAL_STUDY_ASSOCIATION_STUDY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "radarcal/estimators/association.h"
#include "radarcal/sim/problem.h"

namespace radarcal {

// One run's outcome.
struct AssociationRun {
  long run = 0;
  std::uint64_t seed = 0;
  std::string status;  // "ok", "ambiguous", "failed"
  int friend_rows = 0, friend_kept = 0;
  int other_rows = 0, other_taken = 0;
  int warnings = 0;
  // Batch: sum over radars of the squared correction error (rad^2) and the
  // radars counted; NaN sums when a batch failed.
  double clean_sq_error = 0.0, associated_sq_error = 0.0;
  int radars = 0;
  bool clean_ok = false, associated_ok = false;
};

// Runs [0, runs) on `threads` threads (0: one per core), in run order. With
// drone_log_sigma_m > 0 every flight also has a drone log (5 Hz, that GNSS
// sigma, a 10 s clock offset), so the association matches against it.
std::vector<AssociationRun> RunAssociationStudy(
    const Problem& problem, long runs, std::uint64_t seed, int threads,
    const AssociationOptions& options, double drone_log_sigma_m = 0.0);

// runs.csv of the study (one line per run) and its summary in Markdown: kept
// and taken shares with Wilson 95% intervals, statuses, silent wrong
// associations (more than 1% of the friend lost or 0.5% of the others taken
// without a warning or a failure), and the batch RMS error ratio.
std::string AssociationRunsCsv(const std::vector<AssociationRun>& runs);
std::string AssociationSummaryMarkdown(const std::string& problem,
                                       const std::vector<AssociationRun>& runs);

}  // namespace radarcal

#endif  // RADARCAL_STUDY_ASSOCIATION_STUDY_H_
