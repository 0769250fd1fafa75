// Batch calibration in named steps (CalibrateBatch at the end reads as the
// list): select the rows and the knot grid, initialise without the compass,
// build the problem, solve robustly, refine estimated azimuth sigmas and
// classify outliers, take each unknown's sigma from the Schur complement of
// the inlier information, report per radar and for the flight.
#include "radarcal/estimators/batch.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "radarcal/core/angles.h"
#include "radarcal/core/median.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/azimuth_model_choice.h"
#include "radarcal/estimators/banded_solver.h"
#include "radarcal/estimators/clutter_mixture.h"
#include "radarcal/estimators/diagnostics.h"
#include "radarcal/estimators/information.h"
#include "radarcal/estimators/initialization.h"
#include "radarcal/estimators/model_choice.h"
#include "radarcal/estimators/noise.h"
#include "radarcal/estimators/radar_series.h"
#include "radarcal/estimators/telemetry.h"
#include "radarcal/estimators/terms.h"

namespace radarcal {
namespace {

// An estimated azimuth sigma is re-estimated from the fit; the problem is
// solved again with it when it moves by more than this fraction (clutter
// inflates the fit-free estimate).
constexpr double kSigmaRefitThreshold = 0.05;
// Clutter-mixture solves at most (each after an EM fit); another follows when
// a share moved by more than this (or a sigma by kSigmaRefitThreshold).
constexpr int kMaxMixtureSolves = 3;
constexpr double kShareRefitThreshold = 0.01;
// See PoorStart.
constexpr double kPoorStartSigmaRatio = 1.5;
constexpr double kPoorStartShare = 0.01;
constexpr int kMinResidualsForSigma = 20;
// Iteration steps below these count as converged: 1e-5 rad (6e-4 deg) is ~1.5%
// of the paper network's bound and, with the ~5x per-iteration contraction of
// the robust steps, leaves an error below 0.5% of it; noise-free data converge
// quadratically.
constexpr double kBiasToleranceRad = 1e-5;
constexpr double kRangeBiasToleranceM = 1e-3;
constexpr double kTimeOffsetToleranceS = 1e-4;
constexpr double kHeightToleranceM = 1e-2;
// A segment of the trajectory with fewer measurements than this cannot fix the
// drone there on its own (the motion prior does not bridge the gap to it): its
// rows are left out, with a warning.
constexpr int kMinSegmentMeasurements = 10;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

std::string FormatDeg(double angle_rad) {
  ClassicOStringStream out;
  out.precision(3);
  out << RadToDeg(angle_rad) << " deg";
  return out.str();
}

// `value` with `decimals` fixed decimals.
std::string Fixed(double value, int decimals) {
  ClassicOStringStream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

// The fit's terms over `parameters`, with their residual block ids: a
// TermList (no Problem's bookkeeping), which the classification, the
// uncertainty and the banded solver read. Ceres solves a Problem replayed from
// it with each knot interval's residual blocks grouped into one, made when
// first asked for.
struct BuiltProblem {
  BatchBlocks blocks;
  std::unique_ptr<TermList> list;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<std::unique_ptr<ceres::CostFunction>> grouped;  // problem's

  const TermSource& terms() const { return *list; }
  ceres::Problem* CeresProblem(const BatchParameters& parameters) {
    if (problem == nullptr) {
      problem = std::make_unique<ceres::Problem>(ReplayedProblemOptions());
      ProblemTerms sink(problem.get());
      list->ReplayGrouped(
          &sink,
          [&parameters](const double* b) { return parameters.IsKnot(b); },
          &grouped);
    }
    return problem.get();
  }
  // The terms' memory (the blocks' ids stay, never read again).
  void Release() {
    problem.reset();
    grouped.clear();
    list.reset();
  }
};

BuiltProblem Build(const FlightLog& log, const BatchModel& model,
                   const std::vector<NoiseSigmas>& sigmas, const KnotGrid& grid,
                   const std::vector<ceres::LossFunction*>& losses,
                   BatchParameters* parameters) {
  BuiltProblem built;
  built.list = std::make_unique<TermList>();
  built.list->Reserve(log.measurements.size() + grid.count);
  BuildBatchProblem(log, model, sigmas, grid, losses, parameters,
                    built.list.get(), &built.blocks);
  return built;
}

// Per-measurement residuals (measured - model) without the loss, robust weights
// and outlier flags; `inliers` gets the blocks that are not outliers: within
// the scale, or with a mixture loss more likely inliers than clutter.
std::vector<ResidualRecord> ClassifyResiduals(
    const FlightLog& log, const std::vector<NoiseSigmas>& sigmas,
    const BuiltProblem& built, const std::vector<ceres::LossFunction*>& losses,
    bool mixture, double loss_scale,
    std::vector<ceres::ResidualBlockId>* inliers) {
  std::vector<ResidualRecord> records;
  records.reserve(log.measurements.size());
  inliers->clear();
  std::vector<double*> blocks;
  const TermSource& terms = built.terms();
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const Measurement& m = log.measurements[i];
    const NoiseSigmas& sigma = sigmas[m.radar];
    double whitened[3] = {0.0, 0.0, 0.0};
    // The cost function directly: EvaluateResidualBlock without its per-call
    // bookkeeping (the same residuals).
    const ceres::ResidualBlockId id = built.blocks.measurements[i];
    terms.ParameterBlocks(id, &blocks);
    terms.Cost(id)->Evaluate(blocks.data(), whitened, nullptr);
    const double norm2 = whitened[0] * whitened[0] + whitened[1] * whitened[1] +
                         whitened[2] * whitened[2];
    ResidualRecord record;
    record.time_s = m.time_s;
    record.radar = m.radar;
    record.range_residual_m = -whitened[0] * sigma.range_m;
    record.azimuth_residual_rad = -whitened[1] * sigma.azimuth_rad;
    record.range_whitened = -whitened[0];
    record.azimuth_whitened = -whitened[1];
    if (m.HasElevation()) {
      record.elevation_residual_rad = -whitened[2] * sigma.elevation_rad;
      record.elevation_whitened = -whitened[2];
    }
    const ceres::LossFunction* loss = losses[m.radar];
    if (loss != nullptr) {
      double rho[3];
      loss->Evaluate(norm2, rho);
      record.robust_weight = rho[1];
    }
    record.outlier =
        mixture
            ? static_cast<const MixtureLoss*>(loss)->InlierProbability(norm2) <
                  0.5
            : std::sqrt(norm2) > loss_scale;
    if (!record.outlier) inliers->push_back(built.blocks.measurements[i]);
    records.push_back(record);
  }
  return records;
}

// Estimated azimuth sigmas re-estimated from the inlier azimuth residuals
// (their fit leverage is negligible: positions come from the ranges). True when
// any moved by more than kSigmaRefitThreshold.
bool RefineAzimuthSigmas(const std::vector<ResidualRecord>& residuals,
                         std::vector<NoiseSigmas>* sigmas) {
  std::vector<std::vector<double>> per_radar(sigmas->size());
  for (const ResidualRecord& r : residuals) {
    if (!r.outlier) per_radar[r.radar].push_back(r.azimuth_residual_rad);
  }
  bool changed = false;
  for (size_t r = 0; r < sigmas->size(); ++r) {
    NoiseSigmas& sigma = (*sigmas)[r];
    if (!sigma.estimated || per_radar[r].size() < kMinResidualsForSigma)
      continue;
    const double refined = RobustSigma(per_radar[r]);
    if (!(refined > 0.0)) continue;
    if (std::abs(refined / sigma.azimuth_rad - 1.0) > kSigmaRefitThreshold)
      changed = true;
    sigma.azimuth_rad = refined;
  }
  return changed;
}

// Ends a solve once an iteration moves none of the reported unknowns by more
// than its tolerance. Later iterations only polish knots next to outliers,
// which the robust loss refines by slowly converging reweighted steps. Needs
// Solver::Options::update_state_every_iteration.
class ReportedUnknownsConverged : public ceres::IterationCallback {
 public:
  // Each watched value with the change below which it counts as converged.
  void Watch(const double* value, double tolerance) {
    watched_.push_back({value, tolerance, *value});
  }

  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override {
    bool converged = summary.iteration > 0 && summary.step_is_successful;
    for (Watched& w : watched_) {
      if (std::abs(*w.value - w.last) > w.tolerance) converged = false;
      w.last = *w.value;
    }
    return converged ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                     : ceres::SOLVER_CONTINUE;
  }

 private:
  struct Watched {
    const double* value;
    double tolerance;
    double last;
  };
  std::vector<Watched> watched_;
};

// The rows the fit uses, in time order (a FlightLog is sorted, but a caller's
// may not be): every row but those isolated in segments with fewer than
// kMinSegmentMeasurements rows. `kept` gets their indices in `log`; false when
// no knot grid can hold the rows.
bool FitRows(const FlightLog& log, const BatchModel& model,
             std::vector<int>* kept, std::string* why) {
  const int n = static_cast<int>(log.measurements.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return log.measurements[a].time_s < log.measurements[b].time_s;
  });
  std::vector<double> times(n);
  for (int i = 0; i < n; ++i) times[i] = log.measurements[order[i]].time_s;
  KnotGrid grid;
  if (!KnotGrid::ForTimes(times, model.knot_interval_s, model.segment_gap_s,
                          &grid, why)) {
    return false;
  }
  kept->clear();
  int row = 0;
  for (const KnotGrid::Segment& segment : grid.segments) {
    for (int i = 0; i < segment.measurements; ++i, ++row) {
      if (segment.measurements >= kMinSegmentMeasurements)
        kept->push_back(order[row]);
    }
  }
  return true;
}

// The residual records of the working log in the order of the full log, with
// the rows left out marked as excluded outliers.
std::vector<ResidualRecord> InLogOrder(const FlightLog& log,
                                       const std::vector<int>& kept,
                                       std::vector<ResidualRecord> residuals) {
  std::vector<ResidualRecord> all(log.measurements.size());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    ResidualRecord& r = all[i];
    r.time_s = log.measurements[i].time_s;
    r.radar = log.measurements[i].radar;
    r.range_residual_m = r.azimuth_residual_rad = kNaN;
    r.robust_weight = 0.0;
    r.outlier = r.excluded = true;
  }
  for (size_t i = 0; i < kept.size(); ++i) all[kept[i]] = residuals[i];
  return all;
}

std::string FormatSeconds(double seconds) {
  ClassicOStringStream out;
  out << seconds << " s";
  return out.str();
}

// Counts the rows left out as their radars' outliers and warns about them.
void ReportExcludedRows(const FlightLog& log, Calibration* c,
                        const std::vector<ResidualRecord>& residuals) {
  const Measurement* first = nullptr;
  for (size_t i = 0; i < residuals.size(); ++i) {
    if (!residuals[i].excluded) continue;
    ++c->excluded;
    ++c->radars[residuals[i].radar].outliers;
    if (first == nullptr) first = &log.measurements[i];
  }
  if (first == nullptr) return;
  ClassicOStringStream warning;
  warning.precision(12);
  warning << c->excluded
          << " measurement(s) left out: isolated in stretches of fewer than "
          << kMinSegmentMeasurements
          << " measurements, away from the rest of the flight (the first at "
             "time_s "
          << first->time_s;
  if (first->line > 0) warning << ", line " << first->line;
  warning << "); counted as outliers";
  c->warnings.push_back(warning.str());
}

// One calibration's state, as its steps build it up.
struct BatchFit {
  const FlightLog* log = nullptr;  // the rows the fit uses, in time order
  FlightLog working;               // their storage when not the caller's log
  std::vector<int> kept;           // their indices in the caller's log
  bool reordered = false;          // `kept` is not the identity
  KnotGrid grid;
  std::vector<NoiseSigmas> sigmas;
  std::vector<int> counts;  // measurements per radar
  int knot_dim = 2;
  InitialGuess guess;
  BatchParameters parameters;
  // Each radar's loss: the shared one of options.loss, or (loss mixture, once
  // fitted) its own MixtureLoss.
  std::vector<ceres::LossFunction*> losses;
  std::unique_ptr<ceres::LossFunction> shared_loss;
  std::vector<MixtureLoss> mixture_losses;
  std::vector<ClutterMixture> mixtures;
  // What the problem's measurement blocks hold: one per radar, pointing at
  // its entry of `losses` (UseLosses).
  std::vector<std::unique_ptr<ceres::LossFunctionWrapper>> problem_losses;
  bool mixture_fitted = false;
  int iterations = 0;  // solver iterations, all solves
  SolverKind solver_used = SolverKind::kCeres;
  std::string banded_refusal;  // why SolveBanded refused, if it did
  BuiltProblem built;
  // For --solver=banded: set up at the first solve of `built`.
  std::unique_ptr<BandedSolver> banded;
  // The measurement blocks that are not outliers.
  std::vector<ceres::ResidualBlockId> inliers;

  int num_radars() const {
    return static_cast<int>(log->network.radars.size());
  }
  // The problem is built once: its residuals read `sigmas` in place and apply
  // each radar's loss through `problem_losses`, which these two update.
  void SetSigmas(const std::vector<NoiseSigmas>& values) {
    CHECK_EQ(values.size(), sigmas.size());
    std::copy(values.begin(), values.end(), sigmas.begin());
  }
  void UseLosses() {
    for (size_t r = 0; r < problem_losses.size(); ++r)
      problem_losses[r]->Reset(losses[r], ceres::DO_NOT_TAKE_OWNERSHIP);
  }
};

// Step 1: the rows and the knot grid. Rows isolated in segments too short to
// fix the drone are left out; the fit works on a copy only when rows are left
// out or out of order.
bool SelectRows(const FlightLog& log, const BatchModel& model, BatchFit* fit,
                std::string* why) {
  if (!FitRows(log, model, &fit->kept, why)) return false;
  fit->reordered = fit->kept.size() != log.measurements.size();
  for (size_t i = 0; !fit->reordered && i < fit->kept.size(); ++i)
    fit->reordered = fit->kept[i] != static_cast<int>(i);
  fit->log = &log;
  if (fit->reordered) {
    fit->working.network = log.network;
    fit->working.telemetry = log.telemetry;
    fit->working.measurements.reserve(fit->kept.size());
    for (int i : fit->kept)
      fit->working.measurements.push_back(log.measurements[i]);
    fit->log = &fit->working;
  }
  if (fit->log->RadarsSeen() < 2 &&
      !OneRadarWithDroneLog(*fit->log, model.telemetry, why)) {
    *why = "no stretch of the flight (between gaps longer than " +
           FormatSeconds(model.segment_gap_s) +
           ") holds 10 measurements of 2 radars or more";
    return false;
  }
  return BatchGrid(*fit->log, model, &fit->grid, why);
}

// Step 2: noise sigmas and a compass-free starting point in `parameters`.
bool Initialize(const BatchModel& model, BatchFit* fit, std::string* why) {
  const FlightLog& log = *fit->log;
  const std::vector<RadarSeries> series = RadarSeries::FromLog(log);
  fit->sigmas = NoiseSigmasFor(log, series);
  fit->counts = log.CountPerRadar();
  fit->knot_dim = KnotDim(log, model);
  const double height_guess =
      model.target_height_m.value_or(HeightPriorMean(log.network, model));
  double clock_offset_s = kNaN;
  const std::vector<Eigen::Vector3d> known =
      KnotsFromDroneLog(log, model.telemetry, fit->grid, &clock_offset_s);
  if (!InitializeBatch(log, series, fit->grid, height_guess, &fit->guess, why,
                       known)) {
    *why = "initialisation failed: " + *why;
    return false;
  }
  BatchParameters& p = fit->parameters;
  p = BatchParameters(fit->grid.count, fit->knot_dim, fit->num_radars());
  p.telemetry()[0] = clock_offset_s;  // NaN: AddTelemetry searches
  for (int k = 0; k < fit->grid.count; ++k) {
    for (int c = 0; c < fit->knot_dim; ++c)
      p.knot(k)[c] = fit->guess.knots[k][c];
  }
  *p.height() = fit->knot_dim == 2 ? height_guess : fit->guess.height_m;
  for (int r = 0; r < fit->num_radars(); ++r)
    *p.azimuth_bias(r) = fit->guess.azimuth_bias_rad[r];
  return true;
}

// Step 3: the Ceres problem over `parameters`, with the robust loss.
void BuildProblem(const BatchOptions& options, BatchFit* fit) {
  fit->shared_loss = MakeLoss(options.loss, options.loss_scale);
  fit->losses.assign(fit->num_radars(), fit->shared_loss.get());
  std::vector<ceres::LossFunction*> problem_losses;
  fit->problem_losses.clear();
  for (ceres::LossFunction* loss : fit->losses) {
    fit->problem_losses.push_back(std::make_unique<ceres::LossFunctionWrapper>(
        loss, ceres::DO_NOT_TAKE_OWNERSHIP));
    problem_losses.push_back(fit->problem_losses.back().get());
  }
  fit->banded.reset();
  fit->built = Build(*fit->log, options.model, fit->sigmas, fit->grid,
                     problem_losses, &fit->parameters);
}

// Step 4: Levenberg-Marquardt, stopped once no reported unknown moves.
void Solve(const BatchOptions& options, BatchFit* fit,
           ceres::Solver::Summary* summary) {
  const BatchModel& model = options.model;
  BatchParameters& p = fit->parameters;
  ceres::Solver::Options solver = options.solver;
  ReportedUnknownsConverged converged;
  if (options.stop_on_reported_unknowns) {
    for (int r = 0; r < fit->num_radars(); ++r) {
      if (fit->counts[r] == 0) continue;
      converged.Watch(p.azimuth_bias(r), kBiasToleranceRad);
      if (model.EstimatesRangeBias(r)) {
        converged.Watch(p.range_bias(r), kRangeBiasToleranceM);
      }
      if (model.EstimatesTimeOffset(r)) {
        converged.Watch(p.time_offset(r), kTimeOffsetToleranceS);
      }
      // Azimuth error terms like the bias, a range slope by its effect at
      // 1 km.
      for (int term : model.AzimuthTermList(r)) {
        converged.Watch(p.azimuth_term(r, term),
                        (term == kRangeSlope ? 1e-3 : 1.0) * kBiasToleranceRad);
      }
    }
    if (fit->knot_dim == 2 && !model.target_height_m)
      converged.Watch(p.height(), kHeightToleranceM);
    solver.callbacks.push_back(&converged);
    solver.update_state_every_iteration = true;
  }
  fit->solver_used = SolverKind::kCeres;
  if (options.solver_kind == SolverKind::kBanded &&
      fit->banded_refusal.empty()) {
    if (fit->banded == nullptr) {
      fit->banded = std::make_unique<BandedSolver>();
      const auto is_knot = [&p](const double* b) { return p.IsKnot(b); };
      fit->banded->Init(fit->built.terms(), is_knot, &fit->banded_refusal);
    }
    if (fit->banded_refusal.empty() &&
        fit->banded->Solve(solver, summary, &fit->banded_refusal)) {
      fit->solver_used = SolverKind::kBanded;
      return;
    }
    VLOG(1) << "banded solver refused: " << fit->banded_refusal;
  }
  ceres::Solve(solver, fit->built.CeresProblem(p), summary);
  VLOG(1) << summary->FullReport();
}

std::vector<ResidualRecord> Classify(const BatchOptions& options,
                                     BatchFit* fit) {
  return ClassifyResiduals(*fit->log, fit->sigmas, fit->built, fit->losses,
                           fit->mixture_fitted, options.loss_scale,
                           &fit->inliers);
}

// A solve whose result can be used; `why` says why not.
bool SolveUsably(const BatchOptions& options, BatchFit* fit,
                 ceres::Solver::Summary* summary, std::string* why) {
  Solve(options, fit, summary);
  fit->iterations += static_cast<int>(summary->iterations.size()) - 1;
  if ((summary->termination_type == ceres::CONVERGENCE ||
       summary->termination_type == ceres::USER_SUCCESS) &&
      summary->IsSolutionUsable()) {
    return true;
  }
  *why = "solver did not converge: " + summary->message;
  return false;
}

// Steps 4 and 5 (losses but mixture): the solve, then each measurement's
// residual and outlier flag. Estimated azimuth sigmas are refined from the
// inlier residuals first: that changes the estimate only to second order in
// their change, but the reported uncertainty and the outlier test to first
// order, so the residuals are classified with them (no second solve; the
// problem reads the sigmas in place).
bool SolveAndClassify(const BatchOptions& options, BatchFit* fit,
                      BatchResult* result, std::string* why) {
  if (!SolveUsably(options, fit, &result->summary, why)) return false;
  result->residuals = Classify(options, fit);
  if (RefineAzimuthSigmas(result->residuals, &fit->sigmas))
    result->residuals = Classify(options, fit);
  return true;
}

// True when the starting point should first be brought in by quad_log, whose
// log tail pulls in gross residuals, where the mixture's influence decays
// fast: EM at the start finds clutter (its rows may be a poorly started stretch
// of the track), or needs an azimuth sigma kPoorStartSigmaRatio times the
// fit-free one.
bool PoorStart(const std::vector<NoiseSigmas>& fit_free,
               const std::vector<NoiseSigmas>& fitted,
               const std::vector<ClutterMixture>& mixtures) {
  for (size_t r = 0; r < fit_free.size(); ++r) {
    if (fitted[r].azimuth_rad >
            kPoorStartSigmaRatio * fit_free[r].azimuth_rad ||
        mixtures[r].clutter_share > kPoorStartShare) {
      return true;
    }
  }
  return false;
}

// EM on the residuals at the current values, from scratch: the radars'
// mixtures, with the refitted sigmas in `fitted`.
void FitMixturesFromScratch(const BatchOptions& options, BatchFit* fit,
                            std::vector<ResidualRecord>* residuals,
                            std::vector<NoiseSigmas>* fitted) {
  *residuals = Classify(options, fit);
  *fitted = fit->sigmas;
  fit->mixtures.clear();
  FitClutterMixtures(*residuals, fitted, &fit->mixtures);
}

// The mixture's solves (see FitMixturesAndSolve); false when one fails.
bool MixtureSolves(const BatchOptions& options, BatchFit* fit,
                   BatchResult* result, std::string* why) {
  fit->mixture_losses.assign(fit->num_radars(), MixtureLoss());
  for (int r = 0; r < fit->num_radars(); ++r)
    fit->losses[r] = &fit->mixture_losses[r];
  fit->UseLosses();
  fit->mixture_fitted = true;
  MixtureChange change;
  for (int pass = 0; pass < kMaxMixtureSolves; ++pass) {
    if (pass > 0) {
      change =
          FitClutterMixtures(result->residuals, &fit->sigmas, &fit->mixtures);
    }
    for (int r = 0; r < fit->num_radars(); ++r) {
      VLOG(1) << "mixture pass " << pass << " radar " << r << ": share "
              << fit->mixtures[r].clutter_share << ", azimuth sigma "
              << RadToDeg(fit->sigmas[r].azimuth_rad) << " deg, window "
              << fit->mixtures[r].range_spread_m << " m x "
              << RadToDeg(fit->mixtures[r].azimuth_spread_rad) << " deg";
      SetMixtureLoss(fit->mixtures[r], fit->sigmas[r], &fit->mixture_losses[r]);
    }
    const bool settled = pass > 0 && change.sigma <= kSigmaRefitThreshold &&
                         change.share <= kShareRefitThreshold;
    if (settled) {
      // The losses moved in place: classify with them.
      result->residuals = Classify(options, fit);
      break;
    }
    if (!SolveUsably(options, fit, &result->summary, why)) return false;
    result->residuals = Classify(options, fit);
  }
  return true;
}

// Steps 4 and 5 (loss mixture): each radar's inlier/clutter mixture by EM on
// the residuals of the starting point, the maximum-likelihood solve with its
// MixtureLoss, EM again on its residuals; solved again only when an azimuth
// sigma moved by more than kSigmaRefitThreshold or a share by more than
// kShareRefitThreshold (as for the other losses, a refined share, window or
// sigma moves the estimate only to second order; the losses are updated in
// place and the residuals classified with them). Residuals with a structure
// the model lacks (a climbing drone, a range bias) look like dense clutter
// near the track, and the mixture's solve may then not converge: it falls back
// to quad_log, with a warning.
bool FitMixturesAndSolve(const BatchOptions& options, BatchFit* fit,
                         BatchResult* result, std::string* why) {
  const std::vector<NoiseSigmas> fit_free = fit->sigmas;
  std::vector<NoiseSigmas> fitted;
  FitMixturesFromScratch(options, fit, &result->residuals, &fitted);
  if (PoorStart(fit->sigmas, fitted, fit->mixtures)) {
    VLOG(1) << "poor start: quad_log first";
    if (!SolveUsably(options, fit, &result->summary, why)) return false;
    FitMixturesFromScratch(options, fit, &result->residuals, &fitted);
  }
  fit->SetSigmas(fitted);
  if (MixtureSolves(options, fit, result, why)) return true;
  result->calibration.warnings.push_back(
      "the clutter mixture did not settle (" + *why +
      "): the residuals have a structure that is not clutter, a deviation the "
      "model lacks; fell back to --loss=quad_log");
  fit->mixture_fitted = false;
  fit->mixtures.clear();
  fit->losses.assign(fit->num_radars(), fit->shared_loss.get());
  fit->UseLosses();
  fit->SetSigmas(fit_free);
  return SolveAndClassify(options, fit, result, why);
}

// Step 6: the Schur complement of the information onto the radar unknowns
// (and the height), the knots eliminated, and the sandwich covariance. With a
// mixture every measurement counts with its loss weight; with another loss the
// inliers count fully and the outliers not at all.
bool ComputeUncertainty(const BatchOptions& options, const BatchFit& fit,
                        ReducedInformation* information) {
  if (!options.compute_uncertainty) return false;
  const BatchParameters& p = fit.parameters;
  MarginalOptions marginal;
  marginal.sandwich = true;
  marginal.nuisance_variance = options.trajectory_sigmas;
  marginal.apply_loss = fit.mixture_fitted;
  std::vector<ceres::ResidualBlockId> blocks =
      fit.mixture_fitted ? fit.built.blocks.measurements : fit.inliers;
  blocks.insert(blocks.end(), fit.built.blocks.priors.begin(),
                fit.built.blocks.priors.end());
  const auto is_knot = [&p](const double* block) { return p.IsKnot(block); };
  if (!information->Compute(fit.built.terms(), blocks,
                            fit.built.blocks.variable_parameters, is_knot,
                            marginal)) {
    return false;
  }
  if (!marginal.apply_loss || !information->marginal().singular) return true;
  // The exact Hessian of the redescending mixture can be singular where clutter
  // dominates; its clamped form cannot.
  marginal.clamp_curvature = true;
  return information->Compute(fit.built.terms(), blocks,
                              fit.built.blocks.variable_parameters, is_knot,
                              marginal);
}

// The reported sigma of a block of interest (BatchOptions::covariance).
double ReportedSigma(const BatchOptions& options,
                     const ReducedInformation& information,
                     const double* block) {
  const double model = information.Sigma(block);
  const double sandwich = information.SandwichSigma(block);
  switch (options.covariance) {
    case CovarianceKind::kModel:
      return model;
    case CovarianceKind::kSandwich:
      return sandwich;
    case CovarianceKind::kLarger:
      return std::isnan(sandwich) ? model : std::max(model, sandwich);
  }
  return model;
}

// The warnings about one radar's correction and data.
void WarnAboutRadar(const BatchOptions& options, const BatchFit& fit, int r,
                    const RadarCalibration& rc,
                    std::vector<std::string>* warnings) {
  const std::string& id = rc.id;
  if (!fit.guess.bias_observed[r]) {
    warnings->push_back("radar " + id +
                        ": never sees the drone together with another radar; "
                        "its correction rests on the motion prior alone");
  }
  if (!options.compute_uncertainty) return;
  if (std::isnan(rc.azimuth_correction_sigma_rad)) {
    warnings->push_back("radar " + id +
                        ": azimuth bias is not observable (singular "
                        "information)");
  } else if (std::max(rc.azimuth_correction_sigma_rad,
                      rc.azimuth_correction_model_sigma_rad) >
             DegToRad(options.warn_sigma_deg)) {
    // The geometry's verdict: the larger of the reported and the model sigma
    // (a sandwich from few informative residuals can read low).
    warnings->push_back(
        "radar " + id + ": azimuth bias poorly observable (sigma " +
        FormatDeg(std::max(rc.azimuth_correction_sigma_rad,
                           rc.azimuth_correction_model_sigma_rad)) +
        ")");
  }
}

// The route as radar r saw it (RouteSpread): the largest arc of bearings to
// the fitted track that holds no measurement is 2 pi less the span; the
// ranges are the measured ones.
RouteSpread MeasureRouteSpread(const BatchFit& fit, int r) {
  RouteSpread spread;
  std::vector<double> bearings;
  double sum = 0.0, sum_squares = 0.0;
  const Eigen::Vector3d& q = fit.log->network.radars[r].position_enu_m;
  for (const Measurement& m : fit.log->measurements) {
    if (m.radar != r) continue;
    const int a = fit.grid.Bracket(m.time_s);
    const double w = (m.time_s - fit.grid.Time(a)) / fit.grid.interval_s;
    const Eigen::Vector3d p = (1.0 - w) * fit.parameters.KnotPosition(a) +
                              w * fit.parameters.KnotPosition(a + 1);
    bearings.push_back(std::atan2(p.x() - q.x(), p.y() - q.y()));
    sum += m.range_m;
    sum_squares += m.range_m * m.range_m;
  }
  if (bearings.size() < 2) return spread;
  std::sort(bearings.begin(), bearings.end());
  double gap = bearings.front() + 2.0 * kPi - bearings.back();
  for (size_t i = 1; i < bearings.size(); ++i)
    gap = std::max(gap, bearings[i] - bearings[i - 1]);
  const double n = static_cast<double>(bearings.size());
  spread.bearing_span_rad = 2.0 * kPi - gap;
  spread.range_mean_m = sum / n;
  spread.range_sd_m = std::sqrt(std::max(
      0.0, sum_squares / n - spread.range_mean_m * spread.range_mean_m));
  return spread;
}

// The azimuth error terms of radar r against its bias: when the route's
// bearings (or ranges) cannot tell them apart, the bias sigma grows many times
// over what it would be with the terms known. Says so, with the spread the
// route would need.
void WarnAboutAzimuthTerms(const BatchOptions& options, int r,
                           const RadarCalibration& rc,
                           std::vector<std::string>* warnings) {
  const double with = rc.azimuth_correction_model_sigma_rad;
  if (!(rc.azimuth_term_inflation > kTermInflationLimit)) return;
  warnings->push_back(
      "radar " + rc.id + ": the route does not separate its azimuth model (" +
      AzimuthModelName(options.model.AzimuthTermsOf(r)) +
      ") from its bias: the bias sigma is " + FormatDeg(with) + ", " +
      Fixed(rc.azimuth_term_inflation, 1) +
      " times what it would be with the terms known; " + SpreadNeededText(rc) +
      "; fly such a route, or drop the terms the diagnostics do not call for");
}

// Step 7: the calibration, radar by radar, with its warnings.
void ReportRadars(const BatchOptions& options, const BatchFit& fit,
                  const ReducedInformation& information,
                  const std::vector<ResidualRecord>& residuals,
                  Calibration* c) {
  const BatchModel& model = options.model;
  const BatchParameters& p = fit.parameters;
  const int n = fit.num_radars();
  std::vector<int> used(n, 0), outliers(n, 0);
  for (const ResidualRecord& r : residuals)
    ++(r.outlier ? outliers : used)[r.radar];
  for (int r = 0; r < n; ++r) {
    RadarCalibration rc;
    rc.id = fit.log->network.radars[r].id;
    rc.detections_used = used[r];
    rc.outliers = outliers[r];
    rc.range_sigma_m = fit.sigmas[r].range_m;
    rc.azimuth_sigma_rad = fit.sigmas[r].azimuth_rad;
    if (fit.knot_dim == 3) rc.elevation_sigma_rad = fit.sigmas[r].elevation_rad;
    rc.sigmas_estimated = fit.sigmas[r].estimated;
    if (fit.counts[r] == 0) {
      c->warnings.push_back("radar " + rc.id +
                            ": no measurements; no correction");
      c->radars.push_back(rc);
      continue;
    }
    rc.azimuth_correction_rad = CorrectionFromBias(*p.azimuth_bias(r));
    rc.azimuth_correction_sigma_rad =
        ReportedSigma(options, information, p.azimuth_bias(r));
    rc.azimuth_correction_model_sigma_rad =
        information.Sigma(p.azimuth_bias(r));
    rc.azimuth_correction_sandwich_sigma_rad =
        information.SandwichSigma(p.azimuth_bias(r));
    if (model.EstimatesRangeBias(r)) {
      rc.range_bias_m = *p.range_bias(r);
      rc.range_bias_sigma_m =
          ReportedSigma(options, information, p.range_bias(r));
    }
    if (model.EstimatesTimeOffset(r)) {
      rc.time_offset_s = *p.time_offset(r);
      rc.time_offset_sigma_s =
          ReportedSigma(options, information, p.time_offset(r));
    }
    std::vector<const double*> terms;
    for (int term : model.AzimuthTermList(r)) {
      rc.azimuth_terms[term] = *p.azimuth_term(r, term);
      rc.azimuth_term_sigmas[term] =
          ReportedSigma(options, information, p.azimuth_term(r, term));
      terms.push_back(p.azimuth_term(r, term));
    }
    if (!terms.empty()) {
      rc.route_spread = MeasureRouteSpread(fit, r);
      AddSpreadNeeded(rc.azimuth_terms, &rc.route_spread);
      rc.azimuth_term_inflation =
          rc.azimuth_correction_model_sigma_rad /
          information.SigmaWithKnown(p.azimuth_bias(r), terms);
      rc.route_spread.separated =
          !(rc.azimuth_term_inflation > kTermInflationLimit);
    }
    if (fit.mixture_fitted) {
      const ClutterMixture& m = fit.mixtures[r];
      rc.clutter_share = m.clutter_share;
      rc.clutter_range_spread_m = m.range_spread_m;
      rc.clutter_azimuth_spread_rad = m.azimuth_spread_rad;
    }
    WarnAboutRadar(options, fit, r, rc, &c->warnings);
    WarnAboutAzimuthTerms(options, r, rc, &c->warnings);
    c->radars.push_back(rc);
  }
}

// Step 7b: the residual diagnostics of every radar (diagnostics.h), with a
// warning for each effect they find; they replace a median-offset check that
// could not tell a range bias from a changing height.
void Diagnose(const BatchOptions& options, const BatchFit& fit,
              const std::vector<ResidualRecord>& residuals, Calibration* c) {
  const BatchParameters& p = fit.parameters;
  FitForDiagnostics d;
  d.log = fit.log;
  d.residuals = &residuals;
  d.grid = &fit.grid;
  for (int k = 0; k < fit.grid.count; ++k) d.knots.push_back(p.KnotPosition(k));
  d.knot_dim = fit.knot_dim;
  d.sigmas = fit.sigmas;
  // The mixture refits every azimuth sigma; the sigma tests judge the one
  // network.json states.
  for (int r = 0; r < fit.num_radars(); ++r) {
    const double stated = fit.log->network.radars[r].azimuth_sigma_rad;
    if (!std::isnan(stated)) d.sigmas[r].azimuth_rad = stated;
  }
  d.model = options.model;
  if (p.telemetry()[4] > 0) d.telemetry = p.telemetry();
  // An estimate held at its bound is not free to absorb a height error.
  d.height_free = fit.knot_dim == 2 && !options.model.target_height_m &&
                  *p.height() > DroneHeightLowerBound(fit.log->network) + 1e-3;
  for (int r = 0; r < fit.num_radars(); ++r) {
    const bool seen = fit.counts[r] > 0;
    d.time_offsets_s.push_back(
        options.model.EstimatesTimeOffset(r) && seen ? *p.time_offset(r) : 0.0);
    d.range_biases_m.push_back(
        options.model.EstimatesRangeBias(r) && seen ? *p.range_bias(r) : 0.0);
  }
  const std::vector<RadarDiagnostics> diagnostics =
      DiagnoseResiduals(d, options.diagnostics);
  for (size_t r = 0; r < diagnostics.size(); ++r)
    c->radars[r].diagnostics = diagnostics[r];
  for (std::string& w : DiagnosticWarnings(fit.log->network, diagnostics,
                                           options.model, d.height_free))
    c->warnings.push_back(std::move(w));
}

// The drone log's clock and position offsets and the clock search's warnings
// (estimators/telemetry.h).
void ReportTelemetry(const BatchOptions& options, const BatchFit& fit,
                     const ReducedInformation& information,
                     bool have_uncertainty, Calibration* c) {
  if (fit.log->telemetry.empty()) return;
  const double* x = fit.parameters.telemetry();
  for (std::string& w :
       CheckTelemetry(*fit.log, options.model.telemetry).warnings) {
    c->warnings.push_back(std::move(w));
  }
  c->telemetry_fixes = static_cast<int>(x[4]);
  if (c->telemetry_fixes == 0) return;
  c->telemetry_clock_offset_s = x[0];
  if (have_uncertainty && options.model.telemetry.estimate_clock_offset)
    c->telemetry_clock_offset_sigma_s = ReportedSigma(options, information, x);
  if (options.model.telemetry.estimate_position_offset)
    c->telemetry_offset_enu_m = Eigen::Vector3d(x[1], x[2], x[3]);
  c->telemetry_fix_sigma_m = Eigen::Vector2d(x[5], x[6]);
  c->telemetry_fix_sigma_estimated = x[7] == 1.0;
}

// Step 8: what concerns the whole flight: the height, the trajectory and its
// segments, and the warnings about them.
void ReportFlight(const BatchOptions& options, const BatchFit& fit,
                  const ReducedInformation& information, bool have_uncertainty,
                  BatchResult* result) {
  const BatchModel& model = options.model;
  const KnotGrid& grid = fit.grid;
  const BatchParameters& p = fit.parameters;
  Calibration& c = result->calibration;
  if (model.AnyTimeOffset()) {
    c.warnings.push_back(
        std::string("clock offsets are relative: an offset common to all "
                    "radars only shifts the drone's track in time and is not "
                    "observable, so ") +
        (model.radar_time_offset.empty()
             ? "their mean is held at 0 s"
             : "the radars without one (0 s) are the reference") +
        " and the track's times carry that common offset");
  }
  if (have_uncertainty && information.marginal().singular) {
    c.warnings.push_back(
        "the information about the radar unknowns is near-singular (scaled "
        "eigenvalue " +
        FixedText(information.marginal().min_scaled_eigenvalue, 6) +
        "): some combination is not determined by this flight");
  }
  if (fit.knot_dim == 2) {
    c.target_height_m = *p.height();
    if (!model.target_height_m)
      c.target_height_sigma_m = ReportedSigma(options, information, p.height());
  } else if (HeightProfileFor(*fit.log, model)) {
    double sum = 0.0;
    for (int k = 0; k < grid.count; ++k) sum += p.knot(k)[2];
    c.target_height_m = sum / grid.count;
  }
  for (std::string& w : NorthDatumWarnings(fit.log->network))
    c.warnings.push_back(std::move(w));
  ReportTelemetry(options, fit, information, have_uncertainty, &c);
  c.knot_interval_s = grid.interval_s;
  result->trajectory.reserve(grid.count);
  // A 2D knot's up coordinate is the one height: its sigma, 0 when given.
  const double height_sigma_m = fit.knot_dim == 3       ? kNaN
                                : model.target_height_m ? 0.0
                                : have_uncertainty
                                    ? information.Sigma(p.height())
                                    : kNaN;
  for (int k = 0; k < grid.count; ++k) {
    TrajectorySample sample{grid.Time(k), p.KnotPosition(k)};
    if (have_uncertainty && options.trajectory_sigmas) {
      const double* knot = p.knot(k);
      sample.sigma_enu_m = {information.NuisanceSigma(knot, 0),
                            information.NuisanceSigma(knot, 1),
                            fit.knot_dim == 3
                                ? information.NuisanceSigma(knot, 2)
                                : height_sigma_m};
    }
    result->trajectory.push_back(sample);
  }
  for (const KnotGrid::Segment& segment : grid.segments) {
    c.segments.push_back({segment.start_s,
                          grid.Time(segment.first_knot + segment.count - 1),
                          segment.count, segment.measurements});
  }
  if (grid.segments.size() > 1) {
    c.warnings.push_back(
        "the flight falls into " + std::to_string(grid.segments.size()) +
        " segments separated by gaps longer than " +
        FormatSeconds(model.segment_gap_s) +
        " in which no radar saw the drone; each has its own trajectory, the "
        "biases are shared (calibration.json: segments)");
  }
  result->grid = grid;
}

}  // namespace

bool ParseSolverKind(const std::string& name, SolverKind* kind) {
  if (name == "ceres") {
    *kind = SolverKind::kCeres;
  } else if (name == "banded") {
    *kind = SolverKind::kBanded;
  } else {
    return false;
  }
  return true;
}

const char* SolverKindName(SolverKind kind) {
  return kind == SolverKind::kBanded ? "banded" : "ceres";
}

bool ParseCovarianceKind(const std::string& name, CovarianceKind* kind) {
  if (name == "model") {
    *kind = CovarianceKind::kModel;
  } else if (name == "sandwich") {
    *kind = CovarianceKind::kSandwich;
  } else if (name == "larger") {
    *kind = CovarianceKind::kLarger;
  } else {
    return false;
  }
  return true;
}

const char* CovarianceKindName(CovarianceKind kind) {
  switch (kind) {
    case CovarianceKind::kModel:
      return "model";
    case CovarianceKind::kSandwich:
      return "sandwich";
    case CovarianceKind::kLarger:
      return "larger";
  }
  return "model";
}

BatchOptions::BatchOptions() {
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-8;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  // Ceres runs a projected line search after each trust-region step of a
  // problem with bounds (the 2D drone height's lower bound). The LM step
  // alone converges here, and the search cost 3 of the 7 Jacobian
  // evaluations of a paper flight.
  solver.max_num_line_search_step_size_iterations = 0;
  solver.jacobi_scaling = false;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
}

bool BatchOptions::Check(std::string* why) const {
  if (!model.Check(why)) return false;
  if (!(loss_scale > 0.0)) {
    *why = "loss_scale must be > 0";
    return false;
  }
  if (!(warn_sigma_deg > 0.0)) {
    *why = "warn_sigma_deg must be > 0";
    return false;
  }
  if (!diagnostics.Check(why)) return false;
  return solver.IsValid(why);
}

namespace {

// The models a fit of `model` (`stated`, less what the radars cannot have)
// reports.
void NameModels(const FlightLog& log, const BatchModel& stated,
                const BatchModel& model, Calibration* c) {
  if (!log.HasElevation()) c->height_model = HeightModelName(model);
  c->height_profile = HeightProfileFor(log, model);
  c->azimuth_model = stated.radar_azimuth_terms.empty()
                         ? AzimuthModelName(stated.azimuth_terms)
                         : "per radar";
  if (model.AnyRangeBias() || model.AnyTimeOffset()) {
    c->nuisance_model =
        model.radar_range_bias.empty() && model.radar_time_offset.empty()
            ? NuisanceModelName(
                  {model.estimate_range_bias, model.estimate_time_offset})
            : "per radar";
  }
}

// One fit of the model `options` states (CalibrateBatch's steps 1-8).
BatchResult FitBatchOnce(const FlightLog& log, const BatchOptions& stated) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> no_tilt;
  BatchOptions options = stated;
  options.model = TiltOnlyWithElevations(log, stated.model, &no_tilt);
  BatchResult result;
  Calibration& c = result.calibration;
  auto fail = [&](const std::string& message) {
    const Calibration failed = FailedCalibration(log.network, "batch", message);
    c.status = failed.status;
    c.message = failed.message;
    c.radars = failed.radars;
    c.warnings.clear();
    result.timings.total_s = c.solve_time_s = SecondsSince(start);
    return result;
  };
  c.estimator = "batch";
  NameModels(log, stated.model, options.model, &c);
  std::string why;
  if (!options.Check(&why)) return fail("invalid options: " + why);
  if (log.RadarsSeen() < 2 &&
      !OneRadarWithDroneLog(log, options.model.telemetry, &why))
    return fail(why);

  BatchFit fit;
  if (!SelectRows(log, options.model, &fit, &why) ||
      !Initialize(options.model, &fit, &why)) {
    return fail(why);
  }
  BatchTimings& timings = result.timings;
  timings.initialization_s = SecondsSince(start);
  BuildProblem(options, &fit);
  timings.build_s = SecondsSince(start) - timings.initialization_s;
  c.knots = fit.grid.count;
  const bool solved = options.loss == LossKind::kMixture
                          ? FitMixturesAndSolve(options, &fit, &result, &why)
                          : SolveAndClassify(options, &fit, &result, &why);
  c.iterations = fit.iterations;
  result.solver_used = fit.solver_used;
  result.banded_refusal = fit.banded_refusal;
  c.termination =
      ceres::TerminationTypeToString(result.summary.termination_type);
  if (!solved) return fail(why);
  timings.solve_s =
      SecondsSince(start) - timings.initialization_s - timings.build_s;

  fit.banded.reset();  // no more solves: its structures are memory now
  ReducedInformation information;
  const bool have_uncertainty = ComputeUncertainty(options, fit, &information);
  c.status = CalibrationStatus::kConverged;
  ReportRadars(options, fit, information, result.residuals, &c);
  for (const std::string& id : no_tilt) {
    c.warnings.push_back("radar " + id +
                         ": no elevations, so no tilt (--azimuth_model=tilt "
                         "is for 3D radars); left out of its model");
  }
  // The problem is not read past here (the diagnostics linearise on their
  // own): its memory goes before theirs is taken.
  fit.built.Release();
  const double before_diagnostics_s = SecondsSince(start);
  Diagnose(options, fit, result.residuals, &c);
  timings.diagnostics_s = SecondsSince(start) - before_diagnostics_s;
  ReportFlight(options, fit, information, have_uncertainty, &result);
  ClassicOStringStream summary;
  summary << fit.grid.count << " knots, " << fit.log->measurements.size()
          << " measurements, " << c.iterations << " iterations";
  c.message = summary.str();
  if (fit.reordered) {
    result.residuals = InLogOrder(log, fit.kept, std::move(result.residuals));
    ReportExcludedRows(log, &c, result.residuals);
  }
  timings.total_s = SecondsSince(start);
  timings.uncertainty_s = timings.total_s - timings.initialization_s -
                          timings.build_s - timings.solve_s -
                          timings.diagnostics_s;
  c.solve_time_s = timings.total_s;
  return result;
}

// The terms radar r estimates whatever the automatic choice finds: the
// explicit ones (an automatic component starts without its term).
std::vector<NuisanceTerms> StatedNuisanceTerms(const FlightLog& log,
                                               const BatchModel& model) {
  std::vector<NuisanceTerms> stated(log.network.radars.size());
  for (size_t r = 0; r < stated.size(); ++r) {
    const int i = static_cast<int>(r);
    stated[r].range_bias = model.EstimatesRangeBias(i);
    stated[r].clock_offset = model.EstimatesTimeOffset(i);
  }
  return stated;
}

// A fitted clutter share this large is no clutter the flight has (the
// stress problems' densest is 25%) but a model that misses the track.
constexpr double kAstrayClutterShare = 0.45;

// The terms to try beyond `stated`: those the fit's failed tests call for, of
// the components chosen automatically; when the solve failed (not the input
// or the start: c.knots says it got that far) or went astray, a clock offset
// on every radar (one beyond the knot interval can keep the fit from
// settling).
std::vector<NuisanceTerms> NuisanceToTry(
    const BatchModel& model, const Calibration& c,
    const std::vector<NuisanceTerms>& stated) {
  std::vector<NuisanceTerms> tried = stated;
  const std::vector<NuisanceTerms> called = NuisanceCalledFor(c);
  // A mixture that calls half a radar's detections clutter is a fit gone
  // astray just as well (stress_clock_offset_large: offsets beyond the knot
  // interval, and the residual tests on the remaining inliers see nothing).
  bool astray = false;
  for (const RadarCalibration& rc : c.radars)
    astray = astray || rc.clutter_share >= kAstrayClutterShare;
  for (size_t r = 0; r < tried.size(); ++r) {
    const bool failed = (!c.IsUsable() && c.knots > 0) || astray;
    if (ChoosesRangeBias(model) && called[r].range_bias)
      tried[r].range_bias = true;
    if (ChoosesTimeOffset(model) && (called[r].clock_offset || failed))
      tried[r].clock_offset = true;
  }
  return tried;
}

// Of `tried`, the terms the fit `with` supports (model_choice.h), with a test
// appended to `tests` per term beyond `stated`.
std::vector<NuisanceTerms> SupportedNuisance(
    const BatchOptions& options, const Calibration& without,
    const Calibration& with, const std::vector<NuisanceTerms>& stated,
    const std::vector<NuisanceTerms>& tried, std::vector<ModelTest>* tests) {
  std::vector<NuisanceTerms> kept = stated;
  for (size_t r = 0; r < tried.size(); ++r) {
    const NuisanceTerms added{tried[r].range_bias && !stated[r].range_bias,
                              tried[r].clock_offset && !stated[r].clock_offset};
    if (added == NuisanceTerms{}) continue;
    const NuisanceTerms supported =
        TestNuisanceTerms(without, with, static_cast<int>(r), added,
                          options.diagnostics.p_threshold, tests);
    kept[r].range_bias = kept[r].range_bias || supported.range_bias;
    kept[r].clock_offset = kept[r].clock_offset || supported.clock_offset;
  }
  return kept;
}

// The range-bias and clock-offset choice fits the flight at most this many
// times beyond the fit without them (each round adds what the last one's
// tests call for: a range bias on one radar can hide another's).
constexpr int kMaxNuisanceFits = 4;

// What the range-bias and clock-offset choice did: the model, the tests (those
// dropped on the way, then the final fit's) and a warning per dropped term.
void ReportNuisanceChoice(const Network& network,
                          const std::vector<ModelTest>& dropped,
                          const std::vector<ModelTest>& final_tests,
                          const std::string& note, Calibration* c) {
  const std::vector<NuisanceTerms> fitted = NuisanceFitted(*c);
  c->nuisance_model = DescribeNuisanceChoice(network, fitted);
  for (const ModelTest& t : dropped) {
    const int r = network.FindRadar(t.radar);
    const bool still = r >= 0 && c->IsUsable() &&
                       (t.term == "range_bias" ? fitted[r].range_bias
                                               : fitted[r].clock_offset);
    c->warnings.push_back(
        "model: radar " + t.radar + ": " + t.term + " " + t.reason +
        (still ? "; estimated all the same: the fit without it failed"
               : "; not estimated"));
  }
  if (!note.empty()) c->warnings.push_back("model: " + note);
  c->model_tests = dropped;
  double height_growth = 0.0;
  for (const ModelTest& t : final_tests) {
    if (!t.kept) continue;
    c->model_tests.push_back(t);
    if (t.height_inflation > height_growth) height_growth = t.height_inflation;
  }
  if (height_growth > kTermInflationLimit) {
    c->warnings.push_back(
        "model: the terms added trade against the drone height (its sigma "
        "grew " +
        FixedText(height_growth, 1) +
        "x with them); the corrections' sigmas include it, the height itself "
        "is weakly determined");
  }
}

// --model=auto's range bias and clock offset (model_choice.h): the fit
// without them, then at most two more, with the terms the tests (or the
// failure) call for and without those that are not kept.
BatchResult FitChosenNuisanceModel(const FlightLog& log,
                                   const BatchOptions& options) {
  const std::vector<NuisanceTerms> stated =
      StatedNuisanceTerms(log, options.model);
  BatchOptions fitted = options;
  fitted.model = WithNuisanceTerms(options.model, stated);
  BatchResult result = FitBatchOnce(log, fitted);
  const Calibration without = result.calibration;
  std::vector<NuisanceTerms> tried =
      NuisanceToTry(options.model, without, stated);
  std::vector<ModelTest> tests, dropped;
  std::string note;
  std::vector<NuisanceTerms> accepted = stated, banned(stated.size());
  for (int round = 0; round < kMaxNuisanceFits && tried != accepted; ++round) {
    fitted.model = WithNuisanceTerms(options.model, tried);
    BatchResult with = FitBatchOnce(log, fitted);
    if (!with.calibration.IsUsable()) {
      if (accepted == stated && without.IsUsable()) {
        note = "the fit with " + DescribeNuisanceChoice(log.network, tried) +
               " failed (" + with.calibration.message + "); kept without";
      }
      break;
    }
    tests.clear();
    const std::vector<NuisanceTerms> kept = SupportedNuisance(
        options, without, with.calibration, stated, tried, &tests);
    for (const ModelTest& t : tests) {
      if (t.kept) continue;
      dropped.push_back(t);
      const int r = log.network.FindRadar(t.radar);
      (t.term == "range_bias" ? banned[r].range_bias : banned[r].clock_offset) =
          true;
    }
    // Removing one fault can reveal the next: the refit's tests of the
    // radars still without a term call for more (never one dropped before).
    std::vector<NuisanceTerms> next =
        NuisanceToTry(options.model, with.calibration, kept);
    // A fit that failed without the terms keeps its last usable one.
    if (kept == tried || !result.calibration.IsUsable()) {
      result = std::move(with);
      accepted = tried;
    }
    tried = std::move(next);
    for (size_t r = 0; r < tried.size(); ++r) {
      tried[r].range_bias = tried[r].range_bias && !banned[r].range_bias;
      tried[r].clock_offset = tried[r].clock_offset && !banned[r].clock_offset;
    }
  }
  ReportNuisanceChoice(log.network, dropped, tests, note, &result.calibration);
  return result;
}

// One fit with the azimuth, height and explicit terms `options` states: its
// range bias and clock offset chosen (--model=auto) or as stated.
BatchResult FitStatedAzimuthModel(const FlightLog& log,
                                  const BatchOptions& options) {
  if (!ChoosesRangeBias(options.model) && !ChoosesTimeOffset(options.model))
    return FitBatchOnce(log, options);
  return FitChosenNuisanceModel(log, options);
}

// --azimuth_model=auto (azimuth_model_choice.h): the constant fit, then at
// most two more, with the terms the diagnostics call for and without those
// that are not kept.
BatchResult FitChosenAzimuthModel(const FlightLog& log,
                                  const BatchOptions& options) {
  BatchOptions stated = options;
  stated.model.auto_azimuth_model = false;
  stated.model.azimuth_terms.fill(false);
  stated.model.radar_azimuth_terms.clear();
  BatchResult result = FitStatedAzimuthModel(log, stated);
  std::vector<AzimuthTermSet> chosen = TermsCalledFor(result.calibration);
  const std::vector<AzimuthTermSet> none(chosen.size(), AzimuthTermSet{});
  std::vector<std::string> notes;
  for (int round = 0; round < 2 && chosen != none; ++round) {
    stated.model.radar_azimuth_terms = chosen;
    BatchResult with = FitStatedAzimuthModel(log, stated);
    if (!with.calibration.IsUsable()) {
      notes.push_back(
          "the fit with the terms the diagnostics call for failed "
          "(" +
          with.calibration.message + "); kept constant");
      chosen = none;
      break;
    }
    bool dropped = false;
    for (size_t r = 0; r < chosen.size(); ++r) {
      const RadarCalibration& rc = with.calibration.radars[r];
      const std::string why =
          TermRejection(rc, options.diagnostics.p_threshold);
      if (why.empty()) continue;
      notes.push_back("radar " + rc.id + ": " + AzimuthModelName(chosen[r]) +
                      " " + why + "; kept constant");
      chosen[r] = AzimuthTermSet{};
      dropped = true;
    }
    if (!dropped) {
      result = std::move(with);
      break;
    }
    if (round == 1) chosen = none;  // the second fit dropped more: constant
  }
  result.calibration.azimuth_model = DescribeChoice(log.network, chosen);
  for (const std::string& note : notes)
    result.calibration.warnings.push_back("azimuth model: " + note);
  return result;
}

// One fit with the height model `options` states: its azimuth model chosen
// (--azimuth_model=auto) or as stated.
BatchResult FitStatedHeightModel(const FlightLog& log,
                                 const BatchOptions& options) {
  if (!ChoosesAzimuthModel(options.model))
    return FitStatedAzimuthModel(log, options);
  return FitChosenAzimuthModel(log, options);
}

// The flight's failed height-change test, or null.
const DiagnosticTest* FailedHeightTest(const Calibration& c) {
  if (!c.IsUsable()) return nullptr;
  for (const RadarCalibration& rc : c.radars) {
    for (const DiagnosticTest& t : rc.diagnostics.tests) {
      if (t.name == kTestHeightChange && t.failed) return &t;
    }
  }
  return nullptr;
}

// --height_model=auto: the constant height; the profile instead when the
// constant fit's height-change test fails (its p-value below the diagnostics'
// threshold, the false-alarm level) or the constant fit itself fails (a climb
// can keep the clutter mixture from settling), and the profile's fit is
// usable.
BatchResult FitChosenHeightModel(const FlightLog& log,
                                 const BatchOptions& options) {
  BatchOptions stated = options;
  stated.model.auto_height_model = false;
  stated.model.height_profile = false;
  BatchResult constant = FitStatedHeightModel(log, stated);
  // 3D knots carry the height; a stated height leaves nothing to choose.
  if (log.HasElevation() || options.model.target_height_m) return constant;
  const DiagnosticTest* test = FailedHeightTest(constant.calibration);
  const bool failed = !constant.calibration.IsUsable();
  // A fit that failed before its solve (input, start: no knots) is not the
  // height's doing.
  if (failed && constant.calibration.knots <= 0) return constant;
  if (test == nullptr && !failed) {
    constant.calibration.height_model = "auto: constant";
    return constant;
  }
  ClassicOStringStream why;
  why.precision(2);
  if (failed) {
    why << "the constant height's fit failed: " << constant.calibration.message;
  } else {
    why << "the constant height's height_change test failed (p = "
        << test->p_value << ")";
  }
  stated.model.height_profile = true;
  BatchResult profile = FitStatedHeightModel(log, stated);
  if (!profile.calibration.IsUsable()) {
    constant.calibration.height_model = "auto: constant";
    constant.calibration.warnings.push_back(
        "height model: " + why.str() + " but the profile's fit failed (" +
        profile.calibration.message + "); kept constant");
    return constant;
  }
  profile.calibration.height_model = "auto: profile (" + why.str() + ")";
  return profile;
}

}  // namespace

BatchModel FittedModel(const BatchModel& model, const Calibration& c) {
  BatchModel fitted = model;
  if (ChoosesHeightModel(model)) {
    fitted.auto_height_model = false;
    fitted.height_profile = c.height_profile;
  }
  if (!c.IsUsable()) return fitted;
  if (ChoosesAzimuthModel(model)) {
    fitted.auto_azimuth_model = false;
    fitted.radar_azimuth_terms.assign(c.radars.size(), {});
    for (size_t r = 0; r < c.radars.size(); ++r) {
      for (int k = 0; k < kNumAzimuthTerms; ++k)
        fitted.radar_azimuth_terms[r][k] =
            !std::isnan(c.radars[r].azimuth_terms[k]);
    }
  }
  if (ChoosesRangeBias(model) || ChoosesTimeOffset(model))
    fitted = WithNuisanceTerms(fitted, NuisanceFitted(c));
  return fitted;
}

BatchResult CalibrateBatch(const FlightLog& log, const BatchOptions& options) {
  BatchResult result = ChoosesHeightModel(options.model)
                           ? FitChosenHeightModel(log, options)
                           : FitStatedHeightModel(log, options);
  Calibration& c = result.calibration;
  c.iterations_key = "lm_iterations";
  const std::vector<int> counts = log.CountPerRadar();
  for (size_t r = 0; r < c.radars.size() && r < counts.size(); ++r)
    c.radars[r].detections = counts[r];
  return result;
}

}  // namespace radarcal
