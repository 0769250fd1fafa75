// The joint batch estimator: every knot of the drone's trajectory and every
// radar's constant azimuth bias (optionally range bias, clock offset, drone
// height) in one robust sparse nonlinear least-squares problem, solved by Ceres
// on SuiteSparse. Measurements are used at their own timestamps; nothing is
// resampled or averaged.
#ifndef RADARCAL_ESTIMATORS_BATCH_H_
#define RADARCAL_ESTIMATORS_BATCH_H_

#include <ceres/ceres.h>

#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"
#include "radarcal/estimators/diagnostics.h"
#include "radarcal/estimators/robust_loss.h"

namespace radarcal {

// Which covariance a correction's sigma comes from (README, "Honest sigmas").
enum class CovarianceKind {
  kModel,     // S^-1: the noise model taken as true
  kSandwich,  // S^-1 B S^-1: from the actual residuals (information.h)
  kLarger,    // the larger of the two, per unknown
};

// "model", "sandwich", "larger" <-> CovarianceKind.
bool ParseCovarianceKind(const std::string& name, CovarianceKind* kind);
const char* CovarianceKindName(CovarianceKind kind);

// Which solver runs the Levenberg-Marquardt iterations (README, "Speed").
enum class SolverKind {
  kCeres,   // ceres::Solve with `BatchOptions::solver`
  kBanded,  // SolveBanded (banded_solver.h): the same steps on the arrowhead
};

// "ceres", "banded" <-> SolverKind.
bool ParseSolverKind(const std::string& name, SolverKind* kind);
const char* SolverKindName(SolverKind kind);

// How the batch problem is solved (what is estimated lives in `model`).
struct BatchOptions {
  BatchOptions();

  BatchModel model;
  // Robust loss on each measurement's whitened residual norm. mixture, the
  // measured choice (README, "Choosing the loss"): a first solve with quad_log
  // at loss_scale, then each radar's inlier/clutter mixture fitted by EM and
  // the maximum-likelihood refit with it (clutter_mixture.h).
  LossKind loss = LossKind::kMixture;
  // In sigmas; beyond it a measurement counts as an outlier (with mixture:
  // for the first solve; then an outlier is a measurement more likely clutter
  // than not).
  double loss_scale = 3.0;
  // Ceres settings; defaults: SPARSE_NORMAL_CHOLESKY on SuiteSparse, LM, 1
  // thread, stop at a relative cost change below 1e-8 (see also below).
  ceres::Solver::Options solver;
  // kBanded takes the same options and stopping rules; where it refuses a
  // problem (banded_solver.h) the solve falls back to Ceres
  // (BatchResult::solver_used says which ran).
  SolverKind solver_kind = SolverKind::kCeres;
  // Also stop once an iteration moves no bias (nor estimated range bias, clock
  // offset, height) beyond a tolerance far below its uncertainty (see
  // batch.cc).
  bool stop_on_reported_unknowns = true;
  bool compute_uncertainty = true;  // sigma of each bias (Schur complement)
  // With it, also each knot's east/north/up sigma (the trajectory's).
  bool trajectory_sigmas = true;
  CovarianceKind covariance = CovarianceKind::kSandwich;
  double warn_sigma_deg = 1.0;     // warn when a bias's sigma exceeds this
  DiagnosticsOptions diagnostics;  // residual tests after the fit

  bool Check(std::string* why) const;
};

// Wall time of each stage of one calibration (seconds).
struct BatchTimings {
  double initialization_s = 0.0;  // noise sigmas, knot grid, multilateration
  double build_s = 0.0;           // Ceres problem construction
  double solve_s = 0.0;           // ceres::Solve
  double uncertainty_s = 0.0;  // residual classification and Schur complement
  double diagnostics_s = 0.0;  // the residual tests (diagnostics.h)
  double total_s = 0.0;
};

struct BatchResult {
  Calibration calibration;
  BatchTimings timings;
  KnotGrid grid;                             // the knots of the fit
  std::vector<TrajectorySample> trajectory;  // one per knot
  std::vector<ResidualRecord> residuals;  // one per measurement, in log order
  ceres::Solver::Summary summary;
  // The solver of the last solve, and why the banded one was refused (empty
  // when it was not).
  SolverKind solver_used = SolverKind::kCeres;
  std::string banded_refusal;
};

// Calibrates every radar of the log. Never throws; a failure is reported in
// result.calibration.status with a message and no usable numbers.
BatchResult CalibrateBatch(const FlightLog& log, const BatchOptions& options);

// The model a calibration was fitted with: `model` with the height model the
// automatic choice took (--height_model=auto; Calibration::height_model).
BatchModel FittedModel(const BatchModel& model, const Calibration& c);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_BATCH_H_
