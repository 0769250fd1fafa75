// The estimators' settings tables (see option_table.h).
#include "radarcal/estimators/option_table.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "radarcal/estimators/model_choice.h"

namespace radarcal {
namespace {

// Every field of these structs is a setting in a table below (or, for the
// baseline's target height and start radar and batch's per-radar azimuth
// terms, range biases and clock offsets, derived by the caller;
// auto_azimuth_model is set by azimuth_model, height_profile and
// auto_height_model by height_model, auto_range_bias and auto_time_offset by
// model and the estimate_ switches). A
// new field changes the size: add it to its table, then update the size here.
static_assert(sizeof(BatchModel) == 288 + sizeof(TelemetryModel),
              "BatchModel changed: add the new field to MakeBatchTable()");
static_assert(sizeof(BatchOptions) == sizeof(BatchModel) +
                                          sizeof(ceres::Solver::Options) + 40 +
                                          sizeof(DiagnosticsOptions),
              "BatchOptions changed: add the new field to MakeBatchTable()");
static_assert(sizeof(DiagnosticsOptions) == 48,
              "DiagnosticsOptions changed: add the new field to "
              "MakeBatchTable()");
static_assert(sizeof(EpochAverageOptions) == 72,
              "EpochAverageOptions changed: add the new field to "
              "MakeEpochAverageTable()");

bool ParseDouble(const std::string& text, double* value, std::string* why) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (!text.empty() && *begin == '+') ++begin;
  const auto [stop, status] =
      std::from_chars(begin, end, *value, std::chars_format::general);
  if (text.empty() || status != std::errc() || stop != end) {
    *why = "'" + text + "' is not a number";
    return false;
  }
  return true;
}

template <typename Options>
OptionField<Options> Double(const char* name, const char* help,
                            std::function<double&(Options&)> field) {
  return {name, help, OptionType::kDouble,
          [field](const Options& o) {
            Options copy = o;
            return OptionNumberText(field(copy));
          },
          [field](const std::string& text, Options* o, std::string* why) {
            return ParseDouble(text, &field(*o), why);
          }};
}

template <typename Options>
OptionField<Options> OptionalDouble(
    const char* name, const char* help,
    std::function<std::optional<double>&(Options&)> field) {
  return {name, help, OptionType::kOptionalDouble,
          [field](const Options& o) {
            Options copy = o;
            const std::optional<double>& v = field(copy);
            return v ? OptionNumberText(*v) : std::string();
          },
          [field](const std::string& text, Options* o, std::string* why) {
            if (text.empty()) {
              field(*o).reset();
              return true;
            }
            double value = 0.0;
            if (!ParseDouble(text, &value, why)) return false;
            field(*o) = value;
            return true;
          }};
}

template <typename Options>
OptionField<Options> Int(const char* name, const char* help,
                         std::function<int&(Options&)> field) {
  return {name, help, OptionType::kInt,
          [field](const Options& o) {
            Options copy = o;
            return std::to_string(field(copy));
          },
          [field](const std::string& text, Options* o, std::string* why) {
            int value = 0;
            const auto [stop, status] =
                std::from_chars(text.data(), text.data() + text.size(), value);
            if (text.empty() || status != std::errc() ||
                stop != text.data() + text.size()) {
              *why = "'" + text + "' is not an integer";
              return false;
            }
            field(*o) = value;
            return true;
          }};
}

// `also` runs after each set (an explicit switch that overrides --model).
template <typename Options>
OptionField<Options> Bool(const char* name, const char* help,
                          std::function<bool&(Options&)> field,
                          std::function<void(Options&)> also = nullptr) {
  return {name, help, OptionType::kBool,
          [field](const Options& o) {
            Options copy = o;
            return std::string(field(copy) ? "true" : "false");
          },
          [field, also](const std::string& text, Options* o, std::string* why) {
            if (text == "true" || text == "1") {
              field(*o) = true;
            } else if (text == "false" || text == "0") {
              field(*o) = false;
            } else {
              *why = "'" + text + "' is not true or false";
              return false;
            }
            if (also) also(*o);
            return true;
          }};
}

// A string setting stored as some other type: `get` renders it, `set` parses.
template <typename Options>
OptionField<Options> Named(
    const char* name, const char* help,
    std::function<std::string(const Options&)> get,
    std::function<bool(const std::string&, Options*, std::string*)> set) {
  return {name, help, OptionType::kString, std::move(get), std::move(set)};
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return text;
}

OptionTable<BatchOptions> MakeBatchTable() {
  using O = BatchOptions;
  // clang-format off
  return {
    // First: the per-component settings below, set after it, override it.
    Named<O>("model", "batch: the whole model: auto (every component chosen "
             "from the residual tests: --height_model=auto, "
             "--azimuth_model=auto, and per radar a range bias and a clock "
             "offset where its range_offset / clock_offset test fails and a "
             "refit supports it) | constant (one height, one azimuth bias per "
             "radar, nothing else: the estimator before auto) | a "
             "comma-separated list of profile, harmonic, harmonic2, range, tilt, "
             "range_bias, clock_offset (estimated, range_bias and "
             "clock_offset on every radar; the components not listed "
             "constant), plus auto (the components not listed chosen). "
             "--height_model, --azimuth_model, --estimate_range_bias and "
             "--estimate_time_offset, when given, override it for their "
             "component",
             [](const O& o) { return o.model.model; },
             [](const std::string& text, O* o, std::string* why) {
               return ParseModelOption(text, &o->model, why);
             }),
    Double<O>("knot_interval_s", "batch: trajectory knot spacing, seconds",
              [](O& o) -> double& { return o.model.knot_interval_s; }),
    Double<O>("segment_gap_s", "batch: a gap longer than this, seconds, in "
              "which no radar sees the drone splits the trajectory into "
              "independent segments",
              [](O& o) -> double& { return o.model.segment_gap_s; }),
    Double<O>("accel_sigma_mps2", "batch: motion prior, sigma of the drone's "
              "acceleration averaged over one knot interval, m/s^2",
              [](O& o) -> double& { return o.model.accel_sigma_mps2; }),
    OptionalDouble<O>("target_height_m", "drone height, ENU up in metres "
              "above the network origin; leave it unset (the default) and "
              "batch estimates the height; when given, batch holds it "
              "fixed and the baseline's known_height model uses it",
              [](O& o) -> std::optional<double>& {
                return o.model.target_height_m; }),
    Double<O>("height_above_antennas_m", "batch: prior mean of an unknown "
              "drone height (2D radars), metres above the mean antenna",
              [](O& o) -> double& { return o.model.height_above_antennas_m; }),
    Double<O>("height_prior_sigma_m", "batch: prior sigma of an unknown drone "
              "height, metres",
              [](O& o) -> double& { return o.model.height_prior_sigma_m; }),
    Named<O>("height_model", "batch, 2D radars: the drone height: constant "
             "(one height for the flight) | profile (a height at every knot, "
             "tied by a vertical motion prior) | auto (constant, or profile "
             "when the constant fit's height_change test fails)",
             [](const O& o) { return HeightModelName(o.model); },
             [](const std::string& text, O* o, std::string* why) {
               return ParseHeightModelOption(text, &o->model, why);
             }),
    Double<O>("vertical_motion_sigma_mps2", "batch with --height_model="
              "profile: vertical motion prior, sigma of the drone's vertical "
              "acceleration averaged over one knot interval, m/s^2",
              [](O& o) -> double& {
                return o.model.vertical_motion_sigma_mps2; }),
    Bool<O>("estimate_range_bias", "batch: estimate a constant range bias on "
            "every radar (true) or on none (false); overrides --model's "
            "choice of it",
            [](O& o) -> bool& { return o.model.estimate_range_bias; },
            [](O& o) {
              o.model.auto_range_bias = false;
              o.model.radar_range_bias.clear();
            }),
    Double<O>("range_bias_prior_sigma_m", "batch: prior sigma of a range "
              "bias, metres",
              [](O& o) -> double& { return o.model.range_bias_prior_sigma_m; }),
    Bool<O>("estimate_time_offset", "batch: estimate a clock offset on every "
            "radar (stamp = true time + offset; true) or on none (false); "
            "overrides --model's choice of it",
            [](O& o) -> bool& { return o.model.estimate_time_offset; },
            [](O& o) {
              o.model.auto_time_offset = false;
              o.model.radar_time_offset.clear();
            }),
    Double<O>("time_offset_prior_sigma_s", "batch: prior sigma of a clock "
              "offset, seconds",
              [](O& o) -> double& {
                return o.model.time_offset_prior_sigma_s; }),
    Double<O>("telemetry_sigma_m", "batch with --drone_log: sigma of a fix's "
              "east, north and up where the log gives none and it is not "
              "estimated, metres",
              [](O& o) -> double& { return o.model.telemetry.default_sigma_m; }),
    Bool<O>("telemetry_estimate_sigma", "batch with --drone_log: estimate "
            "the sigma of fixes the log gives none from the log's own "
            "second differences (else --telemetry_sigma_m)",
            [](O& o) -> bool& { return o.model.telemetry.estimate_sigma; }),
    Bool<O>("telemetry_estimate_clock_offset", "batch with --drone_log: "
            "estimate the log's clock offset (else held at the search's)",
            [](O& o) -> bool& {
              return o.model.telemetry.estimate_clock_offset; }),
    Double<O>("telemetry_max_clock_offset_s", "batch with --drone_log: the "
              "clock search spans +- this, seconds",
              [](O& o) -> double& {
                return o.model.telemetry.max_clock_offset_s; }),
    Double<O>("telemetry_clock_search_step_s", "batch with --drone_log: step "
              "of the clock search, seconds",
              [](O& o) -> double& {
                return o.model.telemetry.clock_search_step_s; }),
    Bool<O>("telemetry_estimate_position_offset", "batch with --drone_log: "
            "estimate a constant offset of the log's positions (horizontal "
            "with 2D radars)",
            [](O& o) -> bool& {
              return o.model.telemetry.estimate_position_offset; }),
    Double<O>("telemetry_position_offset_prior_sigma_m", "batch with "
              "--drone_log: prior sigma of that offset, metres",
              [](O& o) -> double& {
                return o.model.telemetry.position_offset_prior_sigma_m; }),
    Double<O>("telemetry_gate_sigmas", "batch with --drone_log: a range is "
              "explained by the log within this many fix sigmas (clock search)",
              [](O& o) -> double& { return o.model.telemetry.gate_sigmas; }),
    Bool<O>("analytic_derivatives", "batch: hand-written Jacobians for 2D "
            "knots (false: Ceres autodiff; same model)",
            [](O& o) -> bool& { return o.model.analytic_derivatives; }),
    Named<O>("azimuth_model", "batch: each radar's azimuth error: auto "
             "(constant, plus per radar the terms its residual tests call for "
             "and the route can separate) | constant "
             "(one bias) | a comma-separated list of harmonic (+ first "
             "bearing harmonic, a1 cos b + b1 sin b), harmonic2 (+ first and "
             "second), range (+ a slope in slant range), tilt (3D radars: "
             "the antenna's levelling error, its lean east and north; left "
             "out with a warning for radars without elevations); each term "
             "is reported with its sigma and used by apply",
             [](const O& o) {
               return o.model.auto_azimuth_model
                          ? std::string("auto")
                          : AzimuthModelName(o.model.azimuth_terms);
             },
             [](const std::string& text, O* o, std::string* why) {
               return ParseAzimuthModelOption(text, &o->model, why);
             }),
    Double<O>("azimuth_harmonic_prior_sigma_deg", "batch: prior sigma of each "
              "bearing-harmonic coefficient, degrees",
              [](O& o) -> double& {
                return o.model.azimuth_harmonic_prior_sigma_deg; }),
    Double<O>("azimuth_range_slope_prior_sigma_deg_per_km", "batch: prior "
              "sigma of the azimuth's range slope, degrees per km",
              [](O& o) -> double& {
                return o.model.azimuth_range_slope_prior_sigma_deg_per_km; }),
    Double<O>("azimuth_tilt_prior_sigma_deg", "batch: prior sigma of each "
              "component (east, north) of an antenna's tilt, degrees",
              [](O& o) -> double& {
                return o.model.azimuth_tilt_prior_sigma_deg; }),
    Named<O>("loss", "batch: robust loss mixture (each radar's inliers and "
             "clutter fitted by EM, then the maximum-likelihood fit) | none | "
             "huber | cauchy | quad_log (quadratic within the scale, "
             "Cauchy-like log tail beyond)",
             [](const O& o) { return std::string(LossKindName(o.loss)); },
             [](const std::string& text, O* o, std::string* why) {
               if (ParseLossKind(text, &o->loss)) return true;
               *why = "must be mixture, none, huber, cauchy or quad_log, got '"
                      + text + "'";
               return false;
             }),
    Double<O>("loss_scale", "batch: loss scale in sigmas of the whitened "
              "residual; beyond it a measurement counts as an outlier",
              [](O& o) -> double& { return o.loss_scale; }),
    Named<O>("linear_solver", "batch: Ceres linear solver: "
             "sparse_normal_cholesky | sparse_schur | iterative_schur | cgnr "
             "| dense_qr | dense_normal_cholesky",
             [](const O& o) {
               return Lower(ceres::LinearSolverTypeToString(
                   o.solver.linear_solver_type));
             },
             [](const std::string& text, O* o, std::string* why) {
               if (!ceres::StringToLinearSolverType(
                       text, &o->solver.linear_solver_type)) {
                 *why = "unknown solver '" + text + "'";
                 return false;
               }
               // The iterative solvers need a preconditioner that exists
               // without a Schur structure.
               const ceres::LinearSolverType t = o->solver.linear_solver_type;
               o->solver.preconditioner_type =
                   t == ceres::ITERATIVE_SCHUR || t == ceres::CGNR
                       ? ceres::JACOBI
                       : BatchOptions().solver.preconditioner_type;
               return true;
             }),
    Named<O>("solver", "batch: what runs the Levenberg-Marquardt steps: "
             "ceres (ceres::Solve, SuiteSparse) | banded (the same steps and "
             "stopping rules on the problem's arrowhead: a banded Cholesky "
             "over the knots, a Schur complement on the per-radar unknowns; "
             "several times faster). Default: ceres for calibrate, banded for "
             "study",
             [](const O& o) {
               return std::string(SolverKindName(o.solver_kind));
             },
             [](const std::string& text, O* o, std::string* why) {
               if (ParseSolverKind(text, &o->solver_kind)) return true;
               *why = "must be ceres or banded, got '" + text + "'";
               return false;
             }),
    Int<O>("max_iterations", "batch: Levenberg-Marquardt iteration cap",
           [](O& o) -> int& { return o.solver.max_num_iterations; }),
    Int<O>("solver_threads", "batch: Ceres threads per solve",
           [](O& o) -> int& { return o.solver.num_threads; }),
    Bool<O>("stop_on_reported_unknowns", "batch: also stop once an iteration "
            "moves no reported unknown by more than ~1% of its bound",
            [](O& o) -> bool& { return o.stop_on_reported_unknowns; }),
    Bool<O>("compute_uncertainty", "batch: compute each correction's sigma "
            "(the Schur complement of the inlier information)",
            [](O& o) -> bool& { return o.compute_uncertainty; }),
    Named<O>("covariance", "batch: where a sigma comes from: sandwich (from "
             "the actual residuals: holds under heavy tails, clutter and wrong "
             "sigmas) | model (the noise model taken as true) | larger (of the "
             "two)",
             [](const O& o) {
               return std::string(CovarianceKindName(o.covariance));
             },
             [](const std::string& text, O* o, std::string* why) {
               if (ParseCovarianceKind(text, &o->covariance)) return true;
               *why = "must be larger, sandwich or model, got '" + text + "'";
               return false;
             }),
    Double<O>("warn_sigma_deg", "batch: warn when a correction's sigma "
              "exceeds this, degrees",
              [](O& o) -> double& { return o.warn_sigma_deg; }),
    Bool<O>("diagnostics", "batch: test each radar's residuals for effects "
            "the model lacks and for a wrong stated sigma, and warn",
            [](O& o) -> bool& { return o.diagnostics.enabled; }),
    Double<O>("diagnostics_p_threshold", "batch: a residual test fails below "
              "this p-value (per test and radar)",
              [](O& o) -> double& { return o.diagnostics.p_threshold; }),
    Int<O>("diagnostics_lags", "batch: residual autocorrelation is measured "
           "to this lag, scans",
           [](O& o) -> int& { return o.diagnostics.autocorrelation_lags; }),
    Int<O>("diagnostics_min_residuals", "batch: radars with fewer inlier "
           "measurements are not tested",
           [](O& o) -> int& { return o.diagnostics.min_residuals; }),
    Int<O>("diagnostics_height_order", "batch: Legendre order of the drone's "
           "height change in flight time that the height test looks for",
           [](O& o) -> int& { return o.diagnostics.height_change_order; }),
    Double<O>("diagnostics_sigma_truncation", "batch: sigma tests leave out "
              "residuals beyond this many stated sigmas",
              [](O& o) -> double& { return o.diagnostics.sigma_test_truncation; }),
    Double<O>("diagnostics_motion_prior_scale", "batch: the residual tests' "
              "trajectory follows a motion prior this many times looser than "
              "the fit's (the fit's cuts corners)",
              [](O& o) -> double& { return o.diagnostics.motion_prior_scale; }),
  };
  // clang-format on
}

OptionTable<EpochAverageOptions> MakeEpochAverageTable() {
  using O = EpochAverageOptions;
  // clang-format off
  return {
    Double<O>("max_gap_s", "epoch_average: longest interval between the two "
              "measurements an epoch is interpolated from (Eq. 25), seconds",
              [](O& o) -> double& { return o.max_gap_s; }),
    Double<O>("assumed_elevation_deg", "epoch_average: elevation assumed for "
              "2D radars in Eq. (5), degrees (half the paper's 10 deg beam)",
              [](O& o) -> double& { return o.assumed_elevation_deg; }),
    Named<O>("baseline_height_model", "epoch_average: assumed_elevation (the "
             "paper) | known_height (needs the drone height)",
             [](const O& o) {
               return std::string(
                   o.height_model == BaselineHeightModel::kKnownHeight
                       ? "known_height" : "assumed_elevation");
             },
             [](const std::string& text, O* o, std::string* why) {
               if (text == "assumed_elevation") {
                 o->height_model = BaselineHeightModel::kAssumedElevation;
               } else if (text == "known_height") {
                 o->height_model = BaselineHeightModel::kKnownHeight;
               } else {
                 *why = "must be assumed_elevation or known_height, got '" +
                        text + "'";
                 return false;
               }
               return true;
             }),
    Double<O>("baseline_convergence_m", "epoch_average: Eq. (22) threshold "
              "on |dx| and |dy|, metres",
              [](O& o) -> double& { return o.convergence_m; }),
    Int<O>("max_gn_iterations", "epoch_average: Gauss-Newton iteration cap "
           "per epoch; epochs that hit it are dropped",
           [](O& o) -> int& { return o.max_iterations; }),
    Bool<O>("baseline_eq14_as_printed", "epoch_average study switch: start "
            "Gauss-Newton from Eq. (14) as printed (cos for east, sin for "
            "north)",
            [](O& o) -> bool& { return o.eq14_as_printed; }),
    Bool<O>("baseline_keep_capped_epochs", "epoch_average study switch: keep "
            "epochs that hit --max_gn_iterations (1: a single linearised "
            "step)",
            [](O& o) -> bool& { return o.keep_capped_epochs; }),
    Double<O>("baseline_warn_sigma_deg", "epoch_average: warn when a "
              "correction's standard error exceeds this, degrees",
              [](O& o) -> double& { return o.warn_sigma_deg; }),
  };
  // clang-format on
}

}  // namespace

const char* OptionTypeName(OptionType type) {
  switch (type) {
    case OptionType::kDouble:
      return "double";
    case OptionType::kInt:
      return "int32";
    case OptionType::kBool:
      return "bool";
    case OptionType::kString:
      return "string";
    case OptionType::kOptionalDouble:
      return "double or empty";
  }
  return "string";
}

std::string OptionNumberText(double value) {
  char buffer[64];
  const auto [end, status] =
      std::to_chars(buffer, buffer + sizeof(buffer), value);
  return status == std::errc() ? std::string(buffer, end) : "nan";
}

const OptionTable<BatchOptions>& BatchOptionTable() {
  static const OptionTable<BatchOptions> table = MakeBatchTable();
  return table;
}

const OptionTable<EpochAverageOptions>& EpochAverageOptionTable() {
  static const OptionTable<EpochAverageOptions> table = MakeEpochAverageTable();
  return table;
}

}  // namespace radarcal
