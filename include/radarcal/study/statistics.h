// Monte Carlo statistics in the layout of the paper's Section 4: per estimator
// and radar, the constant error after calibration (mean, standard deviation,
// smallest and largest |error|: Tables 1-2), the share of radars above 6 deg
// before and after, the share of runs in which a radar got worse and the
// improvement histogram (Figs 8-14); plus what the paper did not have: RMS
// against the Cramer-Rao bound (efficiency) and the consistency of the reported
// sigmas (NEES).
#ifndef RADARCAL_STUDY_STATISTICS_H_
#define RADARCAL_STUDY_STATISTICS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "radarcal/study/records.h"

namespace radarcal {

struct RadarSummary {
  std::string id;
  int runs = 0;    // converged runs
  int failed = 0;  // runs where the estimator failed (no numbers)
  double mean_deg = 0.0, std_deg = 0.0, rms_deg = 0.0;
  double min_abs_deg = 0.0,
         max_abs_deg = 0.0;  // the paper's "best" and "worst"
  double share_above_6_before = 0.0, share_above_6_after = 0.0;
  double share_worse = 0.0;  // |after| > |before|
  double rms_crlb_deg = kNaN;
  double efficiency = kNaN;  // rms / rms_crlb
  double nees = kNaN;        // mean of (error / reported sigma)^2
  // Over the converged runs: the mean estimated correction, the mean counts of
  // detections, of those used and of outliers, and the outliers in all.
  double azimuth_correction_mean_deg = kNaN;
  double detections_mean = kNaN;
  double detections_used_mean = kNaN;
  double outliers_mean = kNaN;
  long long outliers_total = 0;
};

struct EstimatorSummary {
  std::string estimator;
  int runs = 0;
  int failed_runs = 0;  // runs where the estimator failed
  std::vector<RadarSummary> radars;
  RadarSummary all;  // pooled over radars
};

struct StudySummary {
  std::string problem;
  long runs = 0;
  std::vector<EstimatorSummary> estimators;
};

StudySummary Summarize(const std::string& problem,
                       const std::vector<RunRecord>& records);

// summary.json and summary.md; `paper` is the problem's entry of
// data/paper_reference.json (null when the paper has none), shown beside ours.
std::string SummaryToJson(const StudySummary& summary,
                          const nlohmann::json& paper);
std::string SummaryToMarkdown(const StudySummary& summary,
                              const nlohmann::json& paper);

// histograms.csv (tidy): estimator,radar_id,quantity,bin_low,bin_high,count
// for true_bias_deg / error_deg (1 deg bins, Figs 8-11), error_fine_deg (0.01
// deg), improvement_pct (10 % bins, Fig 12), and the initial |error| of runs
// that got worse by > 0/50/100 % (Fig 13) or better by > 0/50/80 % (Fig 14).
// Every bin is written, empty ones too, with an underflow row (bin_low -inf)
// before them and an overflow row (bin_high inf) after: no value is clamped.
std::string HistogramsCsv(const std::vector<RunRecord>& records);

}  // namespace radarcal

#endif  // RADARCAL_STUDY_STATISTICS_H_
