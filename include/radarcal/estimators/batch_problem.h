// The batch calibration problem as a Ceres problem: where the unknowns live
// (BatchParameters) and how the residual blocks are built from a BatchModel
// (batch_model.h), into a ceres::Problem or any TermSink (terms.h). Shared by
// the batch estimator and by the Cramer-Rao bound, which evaluates the same
// model at the truth (into a TermList). Internal: not installed.
#ifndef RADARCAL_ESTIMATORS_BATCH_PROBLEM_H_
#define RADARCAL_ESTIMATORS_BATCH_PROBLEM_H_

#include <ceres/ceres.h>

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "radarcal/core/azimuth_model.h"
#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"
#include "radarcal/estimators/terms.h"

namespace radarcal {

// All unknowns in one contiguous vector. Memory layout:
// clang-format off
//   [knot 0 | knot 1 | ... | knot K-1]  K blocks of D = knot_dim doubles
//                                       (D = 2: east, north; D = 3: + up,
//                                       3D radars or a height profile)
//   [height]                            1 double: drone ENU up (when D = 2)
//   [azimuth bias 0 .. n-1]             n blocks of 1 (rad)
//   [range bias 0 .. n-1]               n blocks of 1 (m)
//   [time offset 0 .. n-1]              n blocks of 1 (s)
//   [azimuth terms 0 .. n-1]            n x kNumAzimuthTerms blocks of 1
//                                       (rad, rad/m; core/azimuth_model.h)
// clang-format on
class BatchParameters {
 public:
  BatchParameters() = default;
  BatchParameters(int num_knots, int knot_dim, int num_radars);

  int num_knots() const { return num_knots_; }
  int knot_dim() const { return knot_dim_; }
  int num_radars() const { return num_radars_; }

  double* knot(int k) { return values_.data() + k * knot_dim_; }
  const double* knot(int k) const { return values_.data() + k * knot_dim_; }
  double* height() { return values_.data() + HeightOffset(); }
  const double* height() const { return values_.data() + HeightOffset(); }
  double* azimuth_bias(int r) {
    return values_.data() + HeightOffset() + 1 + r;
  }
  const double* azimuth_bias(int r) const {
    return values_.data() + HeightOffset() + 1 + r;
  }
  double* range_bias(int r) { return azimuth_bias(r) + num_radars_; }
  const double* range_bias(int r) const {
    return azimuth_bias(r) + num_radars_;
  }
  double* time_offset(int r) { return azimuth_bias(r) + 2 * num_radars_; }
  const double* time_offset(int r) const {
    return azimuth_bias(r) + 2 * num_radars_;
  }

  double* azimuth_term(int r, int term) {
    return azimuth_bias(0) + 3 * num_radars_ + r * kNumAzimuthTerms + term;
  }
  const double* azimuth_term(int r, int term) const {
    return azimuth_bias(0) + 3 * num_radars_ + r * kNumAzimuthTerms + term;
  }
  // The drone log's unknowns (estimators/telemetry.cc): [0] clock offset (s,
  // NaN until the clock search set it), [1..3] position offset east, north,
  // up (m), [4] the number of fixes in the problem, [5], [6] the horizontal
  // and vertical sigma of the fixes that state none (m; NaN: all do), [7] 1
  // when that sigma was estimated from the log, 0 when it is the default.
  double* telemetry() { return telemetry_; }
  const double* telemetry() const { return telemetry_; }

  // True when `block` is one of the knots.
  bool IsKnot(const double* block) const {
    return num_knots_ > 0 && block >= knot(0) && block <= knot(num_knots_ - 1);
  }

  // Drone position (ENU) at knot k; for 2D knots the up coordinate is the
  // height.
  Eigen::Vector3d KnotPosition(int k) const;

 private:
  int HeightOffset() const { return num_knots_ * knot_dim_; }

  int num_knots_ = 0;
  int knot_dim_ = 2;
  int num_radars_ = 0;
  std::vector<double> values_;
  double telemetry_[8] = {std::numeric_limits<double>::quiet_NaN(),
                          0.0,
                          0.0,
                          0.0,
                          0.0,
                          std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::quiet_NaN(),
                          0.0};
};

// Residual block ids of a built problem, for evaluation and bookkeeping.
struct BatchBlocks {
  // Aligned with the log's rows.
  std::vector<ceres::ResidualBlockId> measurements;
  std::vector<ceres::ResidualBlockId> priors;  // motion and nuisance priors
  // Parameter blocks that are estimated (not held constant), in layout order.
  std::vector<double*> variable_parameters;
};

// Adds every residual of `log` (measurements, motion prior, nuisance priors) to
// `problem`, over the blocks of `parameters`. `losses[r]` (may be null) is
// applied to radar r's measurement blocks (an empty `losses`: none); the
// problem must not own them. Radars without
// measurements keep their blocks out of the problem. `sigmas`, `grid` and
// `parameters` must outlive `problem`. The measurement residuals read
// `sigmas` at every evaluation: an entry changed in place (the vector not
// resized) rewhitens them without a rebuild.
void BuildBatchProblem(const FlightLog& log, const BatchModel& model,
                       const std::vector<NoiseSigmas>& sigmas,
                       const KnotGrid& grid,
                       const std::vector<ceres::LossFunction*>& losses,
                       BatchParameters* parameters, ceres::Problem* problem,
                       BatchBlocks* blocks);
// The same into any sink: a TermList for terms that are only evaluated.
void BuildBatchProblem(const FlightLog& log, const BatchModel& model,
                       const std::vector<NoiseSigmas>& sigmas,
                       const KnotGrid& grid,
                       const std::vector<ceres::LossFunction*>& losses,
                       BatchParameters* parameters, TermSink* problem,
                       BatchBlocks* blocks);

// The drone log's fixes as measurements of the knots, its clock offset and
// position offset (estimators/telemetry.cc); nothing without a log.
void AddTelemetry(const FlightLog& log, const TelemetryModel& model,
                  const KnotGrid& grid, BatchParameters* parameters,
                  TermSink* problem, BatchBlocks* blocks);

// Problem options for BuildBatchProblem: the problem owns the cost functions
// but not the loss functions.
ceres::Problem::Options BatchProblemOptions();

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_BATCH_PROBLEM_H_
