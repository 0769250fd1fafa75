// radarcal bench: measured figures for the batch solver, printed as medians
// over repeated solves of simulated flights, and as ratios within one run (the
// machine is shared and noisy, so compare rows of one run, not runs). Suites:
// clang-format off
//   paper        the paper 4-radar flight: batch (both solvers) and
//                epoch_average wall time
//   study        the study's inner loop per run, both solvers, and the
//                paper's 2 x 95,000-run study at that rate
//   solvers      each Ceres linear solver on the same flights
//   derivatives  hand-written vs autodiff Jacobians
//   scale        32 radars x 1 h at 2 Hz (and 30 min, for the cost of
//                doubling the flight), both solvers, each in a child process
//                so its peak RSS is its own
//   border       32, 100 and 200 radars on a 10 min flight, both solvers
//   import       ParseSapient on a 1 h, 32-radar SAPIENT log at 10 Hz (~1.15 M
//                detections) in memory, one core; and the peak RSS growth of
//                reading it from a file, all of it and a 60 s window
// clang-format on
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "radarcal/core/median.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/sapient.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/study.h"

DEFINE_string(suite, "all",
              "bench: paper | study | solvers | derivatives | scale | border | "
              "import | all");
DEFINE_int32(repetitions, 15,
             "bench: flights (seeds) per configuration; medians are "
             "quoted");

namespace radarcal::cli {
namespace {

std::vector<SimulatedFlight> PaperFlights(int count, std::string* error) {
  Problem problem;
  std::vector<SimulatedFlight> flights;
  std::string path;
  if (!BundledDataPath("problems/paper_4radar.json", &path, error) ||
      !ReadProblem(path, &problem, error)) {
    return flights;
  }
  for (int i = 0; i < count; ++i) {
    SimulatedFlight flight;
    if (!Simulate(problem, FLAGS_seed + i, SimulateOptions(), &flight, error))
      return {};
    flights.push_back(std::move(flight));
  }
  return flights;
}

struct Timing {
  double median_ms, min_ms, max_ms, median_iterations, failures;
};

// Times `options` on every flight (after one warm-up solve).
Timing TimeBatch(const std::vector<SimulatedFlight>& flights,
                 const BatchOptions& options) {
  std::vector<double> ms, iterations;
  double failures = 0;
  CalibrateBatch(flights.front().log, options);
  for (const SimulatedFlight& flight : flights) {
    const BatchResult result = CalibrateBatch(flight.log, options);
    ms.push_back(1e3 * result.timings.total_s);
    iterations.push_back(result.calibration.iterations);
    failures += !result.calibration.IsUsable();
  }
  return {Median(ms), *std::min_element(ms.begin(), ms.end()),
          *std::max_element(ms.begin(), ms.end()), Median(iterations),
          failures};
}

void PrintTimingHeader() {
  std::printf("  %-34s %9s %8s %8s %6s %6s %6s\n", "configuration", "median_ms",
              "min_ms", "max_ms", "ratio", "iters", "failed");
}

void PrintTiming(const char* name, const Timing& t, double reference_ms) {
  std::printf("  %-34s %9.2f %8.2f %8.2f %6.2f %6.0f %6.0f\n", name,
              t.median_ms, t.min_ms, t.max_ms, t.median_ms / reference_ms,
              t.median_iterations, t.failures);
}

// Each stage's wall time over flights (ms).
struct StageTimes {
  std::vector<double> init, build, solve, uncertainty, diagnostics, total;

  void Add(const BatchTimings& t) {
    init.push_back(1e3 * t.initialization_s);
    build.push_back(1e3 * t.build_s);
    solve.push_back(1e3 * t.solve_s);
    uncertainty.push_back(1e3 * t.uncertainty_s);
    diagnostics.push_back(1e3 * t.diagnostics_s);
    total.push_back(1e3 * t.total_s);
  }
  void Print(const char* label) const {
    std::printf(
        "  %s median total %.2f ms (init %.2f, build %.2f, solve %.2f, "
        "uncertainty %.2f, diagnostics %.2f)",
        label, Median(total), Median(init), Median(build), Median(solve),
        Median(uncertainty), Median(diagnostics));
  }
};

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return 1e3 *
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
             .count();
}

int BenchPaper(const BatchOptions& base) {
  std::string error;
  const std::vector<SimulatedFlight> flights =
      PaperFlights(FLAGS_repetitions, &error);
  if (flights.empty()) return BadInput(error);
  size_t measurements = 0;
  for (const auto& f : flights) measurements += f.log.measurements.size();
  std::printf(
      "paper: %zu flights of problems/paper_4radar.json, %.0f measurements "
      "each on average, 1 thread\n",
      flights.size(), static_cast<double>(measurements) / flights.size());
  // On each flight, one after the other: the options given, the same with the
  // other solver (--solver), and the configuration of before the clutter
  // mixture, the sandwich and the diagnostics (issue 12) on this build. Their
  // ratio per flight is what the noisy machine can compare. Against the code
  // of an earlier commit see tools/bench_reference.
  BatchOptions other = base;
  other.solver_kind = base.solver_kind == SolverKind::kBanded
                          ? SolverKind::kCeres
                          : SolverKind::kBanded;
  BatchOptions before = base;
  before.loss = LossKind::kQuadLog;
  before.covariance = CovarianceKind::kModel;
  before.diagnostics.enabled = false;
  StageTimes given, other_times;
  std::vector<double> baseline, before_total, ratio, other_ratio;
  for (const SimulatedFlight& flight : flights) {
    const BatchResult r = CalibrateBatch(flight.log, base);
    const BatchResult o = CalibrateBatch(flight.log, other);
    const BatchResult b = CalibrateBatch(flight.log, before);
    given.Add(r.timings);
    other_times.Add(o.timings);
    other_ratio.push_back(o.timings.total_s / r.timings.total_s);
    before_total.push_back(1e3 * b.timings.total_s);
    ratio.push_back(r.timings.total_s / b.timings.total_s);
    EpochAverageOptions baseline_options;
    const auto start = std::chrono::steady_clock::now();
    CalibrateEpochAverage(flight.log, baseline_options);
    baseline.push_back(MillisecondsSince(start));
  }
  given.Print("batch");
  std::printf("; epoch_average median %.2f ms\n", Median(baseline));
  const std::string label =
      std::string("--solver=") + SolverKindName(other.solver_kind) + ":";
  other_times.Print(label.c_str());
  std::printf("; per-flight ratio to --solver=%s, median %.3f\n",
              SolverKindName(base.solver_kind), Median(other_ratio));
  std::printf(
      "  same flights with --loss=quad_log --covariance=model "
      "--diagnostics=false (issue 12's options off, this build): median %.2f "
      "ms; per-flight ratio, median %.3f\n",
      Median(before_total), Median(ratio));
  return kExitOk;
}

// The study's inner loop (study.cc RunOneFlight: simulate, batch,
// epoch_average, the bound at the truth) on the paper's two problems, each
// solver in turn for a few rounds; the rate per core and what the paper's
// 2 x 95,000 runs would take on this machine's cores at that rate.
int BenchStudy(const BatchOptions& base) {
  const int runs = std::max(10, 2 * FLAGS_repetitions);
  const int rounds = 3;
  std::printf(
      "study: RunOneFlight (simulate, batch, epoch_average, CRLB at the truth) "
      "on 1 thread, %d runs per round, %d rounds per solver, alternating\n",
      runs, rounds);
  std::printf("  %-14s %-8s %10s %10s %24s\n", "problem", "solver",
              "ms_per_run", "runs_per_s", "95,000 runs on 2 cores");
  double total_s[2] = {0.0, 0.0};
  for (const char* name : {"paper_3radar", "paper_4radar"}) {
    Problem problem;
    std::string path, error;
    if (!BundledDataPath(std::string("problems/") + name + ".json", &path,
                         &error) ||
        !ReadProblem(path, &problem, &error)) {
      return BadInput("bench: " + error);
    }
    std::vector<double> ms[2];
    for (int round = 0; round < rounds; ++round) {
      for (int k = 0; k < 2; ++k) {
        StudyOptions options;
        options.batch = base;
        options.batch.solver_kind =
            k == 0 ? SolverKind::kCeres : SolverKind::kBanded;
        options.baseline.target_height_m = problem.route.height_m;
        const auto start = std::chrono::steady_clock::now();
        for (int run = 0; run < runs; ++run)
          RunOneFlight(problem, options, round * runs + run);
        ms[k].push_back(MillisecondsSince(start) / runs);
      }
    }
    for (int k = 0; k < 2; ++k) {
      const double per_run = Median(ms[k]);
      const double study_s = 95000 * per_run / 1e3 / 2.0;
      total_s[k] += study_s;
      std::printf("  %-14s %-8s %10.2f %10.1f %21.1f min\n", name,
                  k == 0 ? "ceres" : "banded", per_run, 1e3 / per_run,
                  study_s / 60.0);
    }
  }
  std::printf(
      "  the 2 x 95,000-run study at these rates on 2 cores: ceres %.1f min, "
      "banded %.1f min (ratio %.3f)\n",
      total_s[0] / 60.0, total_s[1] / 60.0, total_s[1] / total_s[0]);
  return kExitOk;
}

int BenchSolvers(const BatchOptions& base) {
  std::string error;
  const std::vector<SimulatedFlight> flights =
      PaperFlights(FLAGS_repetitions, &error);
  if (flights.empty()) return BadInput(error);
  // Dense solvers are left out: DENSE_NORMAL_CHOLESKY took ~12 s per flight
  // here (~220x the sparse default), as the 1339 unknowns make a dense
  // 1339^2 system.
  std::printf(
      "solvers: linear solvers on %zu paper 4-radar flights (whole calibration "
      "wall time; ratio to the default)\n",
      flights.size());
  PrintTimingHeader();
  struct Candidate {
    const char* name;
    std::function<void(BatchOptions*)> set;
  };
  const std::vector<Candidate> candidates = {
      {"SPARSE_NORMAL_CHOLESKY suitesparse", [](BatchOptions*) {}},
      {"SPARSE_NORMAL_CHOLESKY eigen",
       [](BatchOptions* o) {
         o->solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
       }},
      {"SPARSE_SCHUR suitesparse",
       [](BatchOptions* o) {
         o->solver.linear_solver_type = ceres::SPARSE_SCHUR;
       }},
      {"ITERATIVE_SCHUR jacobi",
       [](BatchOptions* o) {
         o->solver.linear_solver_type = ceres::ITERATIVE_SCHUR;
         o->solver.preconditioner_type = ceres::JACOBI;
       }},
      {"CGNR jacobi",
       [](BatchOptions* o) {
         o->solver.linear_solver_type = ceres::CGNR;
         o->solver.preconditioner_type = ceres::JACOBI;
       }},
      {"banded (--solver=banded)",
       [](BatchOptions* o) { o->solver_kind = SolverKind::kBanded; }},
  };
  double reference = 0.0;
  for (const Candidate& c : candidates) {
    BatchOptions options = base;
    options.solver_kind = SolverKind::kCeres;
    c.set(&options);
    const Timing t = TimeBatch(flights, options);
    if (reference == 0.0) reference = t.median_ms;
    PrintTiming(c.name, t, reference);
  }
  return kExitOk;
}

int BenchDerivatives(const BatchOptions& base) {
  std::string error;
  const std::vector<SimulatedFlight> flights =
      PaperFlights(FLAGS_repetitions, &error);
  if (flights.empty()) return BadInput(error);
  std::printf(
      "derivatives: Jacobians of the 2D range/azimuth residual on %zu paper "
      "flights\n",
      flights.size());
  PrintTimingHeader();
  BatchOptions analytic = base, autodiff = base;
  analytic.model.analytic_derivatives = true;
  autodiff.model.analytic_derivatives = false;
  const Timing a = TimeBatch(flights, analytic);
  PrintTiming("analytic (SizedCostFunction)", a, a.median_ms);
  PrintTiming("autodiff (AutoDiffCostFunction)", TimeBatch(flights, autodiff),
              a.median_ms);
  return kExitOk;
}

// 32 radars on an 8 x 4 grid (1.5 km spacing) all seeing a drone that mows the
// area for `duration_s` at 10 m/s; every radar scans at 2 Hz.
// `radars` radars (8 x 4 at 1.5 km for 32; else a grid over the same
// 10.5 x 4.5 km) scanning at 2 Hz, the drone's lawnmower route over them.
Problem ScaleProblem(double duration_s, int radars = 32) {
  Problem problem;
  problem.name = "scale_" + std::to_string(radars) + "radar";
  const int columns =
      radars == 32 ? 8 : static_cast<int>(std::ceil(std::sqrt(2.3 * radars)));
  const int rows = (radars + columns - 1) / columns;
  const double east_spacing = radars == 32 ? 1500.0 : 10500.0 / columns;
  const double north_spacing = radars == 32 ? 1500.0 : 4500.0 / rows;
  for (int i = 0; i < radars; ++i) {
    ProblemRadar radar;
    radar.id = "S" + std::to_string(i + 1);
    radar.position_enu_m = Eigen::Vector3d(east_spacing * (i % columns),
                                           north_spacing * (i / columns), 2.0);
    radar.sensor.scan_rate_hz = Distribution::Fixed(2.0);
    radar.sensor.azimuth_bias_deg = {Distribution::Kind::kUniform,
                                     {-15.0, 15.0}};
    problem.radars.push_back(radar);
  }
  Route& route = problem.route;
  const double length = 10.0 * duration_s;
  double covered = 0.0;
  double north = 250.0;
  bool eastward = true;
  route.waypoints_enu_m.emplace_back(250.0, north);
  while (covered < length) {
    const Eigen::Vector2d last = route.waypoints_enu_m.back();
    Eigen::Vector2d next = eastward ? Eigen::Vector2d(10250.0, north)
                                    : Eigen::Vector2d(250.0, north);
    if (route.waypoints_enu_m.size() % 2 == 0) {
      north += 500.0;
      if (north > 4250.0) north = 250.0;
      next = Eigen::Vector2d(last.x(), north);
      eastward = !eastward;
    }
    const double leg = (next - last).norm();
    if (covered + leg > length)
      next = last + (next - last) * (length - covered) / leg;
    covered += (next - last).norm();
    route.waypoints_enu_m.push_back(next);
  }
  return problem;
}

struct ScaleFigures {
  double seconds = 0.0;
  BatchTimings timings;
  double peak_rss_mb = 0.0;
  double measurements = 0.0;
  double knots = 0.0;
  int usable = 0;
};

// Simulates and calibrates in a child process; returns its time and peak RSS.
ScaleFigures RunScaleCase(const Problem& problem, const BatchOptions& options) {
  int fds[2];
  ScaleFigures figures;
  if (pipe(fds) != 0) return figures;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    SimulatedFlight flight;
    std::string error;
    Simulate(problem, 1, SimulateOptions(), &flight, &error);
    const BatchResult r = CalibrateBatch(flight.log, options);
    ScaleFigures out;
    out.seconds = r.timings.total_s;
    out.timings = r.timings;
    out.measurements = static_cast<double>(flight.log.measurements.size());
    out.knots = r.calibration.knots;
    out.usable = r.calibration.IsUsable();
    const ssize_t written = write(fds[1], &out, sizeof(out));
    _exit(written == sizeof(out) ? 0 : 1);
  }
  close(fds[1]);
  const ssize_t got = read(fds[0], &figures, sizeof(figures));
  close(fds[0]);
  int status = 0;
  struct rusage usage;
  wait4(pid, &status, 0, &usage);
  if (got != sizeof(figures)) return ScaleFigures();
  figures.peak_rss_mb = usage.ru_maxrss / 1024.0;
  return figures;
}

// One scale configuration per solver, alternating: the medians of whole
// calibration and solve time, the largest peak RSS, the last run's figures.
struct ScaleRow {
  double seconds[2], solve_seconds[2], rss_mb[2];
  ScaleFigures last[2];
};

ScaleRow RunScaleRow(const Problem& problem, const BatchOptions& base,
                     int repetitions) {
  ScaleRow row;
  std::vector<double> seconds[2], solve[2], rss[2];
  for (int i = 0; i < repetitions; ++i) {
    for (int k = 0; k < 2; ++k) {
      BatchOptions options = base;
      options.solver_kind = k == 0 ? SolverKind::kCeres : SolverKind::kBanded;
      row.last[k] = RunScaleCase(problem, options);
      seconds[k].push_back(row.last[k].seconds);
      solve[k].push_back(row.last[k].timings.solve_s);
      rss[k].push_back(row.last[k].peak_rss_mb);
    }
  }
  for (int k = 0; k < 2; ++k) {
    row.seconds[k] = Median(seconds[k]);
    row.solve_seconds[k] = Median(solve[k]);
    row.rss_mb[k] = *std::max_element(rss[k].begin(), rss[k].end());
  }
  return row;
}

const char* kSolverNames[2] = {"ceres", "banded"};

void PrintScaleHeader(const char* first_column) {
  std::printf("  %-8s %-7s %12s %7s %9s %9s %12s %7s\n", first_column, "solver",
              "measurements", "knots", "seconds", "solve_s", "peak_rss_MB",
              "usable");
}

// A row per solver, then each solver's last run by stage and the ratio.
void PrintScaleRow(const std::string& label, const ScaleRow& row) {
  for (int k = 0; k < 2; ++k) {
    const ScaleFigures& f = row.last[k];
    std::printf("  %-8s %-7s %12.0f %7.0f %9.2f %9.2f %12.0f %7s\n",
                label.c_str(), kSolverNames[k], f.measurements, f.knots,
                row.seconds[k], row.solve_seconds[k], row.rss_mb[k],
                f.usable ? "yes" : "NO");
  }
  for (int k = 0; k < 2; ++k) {
    const BatchTimings& t = row.last[k].timings;
    std::printf(
        "  %-16s %s, last run: init %.2f, build %.2f, solve %.2f, "
        "uncertainty %.2f, diagnostics %.2f, total %.2f s\n",
        "", kSolverNames[k], t.initialization_s, t.build_s, t.solve_s,
        t.uncertainty_s, t.diagnostics_s, t.total_s);
  }
  std::printf("  %-16s banded / ceres %.3f (solve %.3f)\n", "",
              row.seconds[1] / row.seconds[0],
              row.solve_seconds[1] / row.solve_seconds[0]);
}

int BenchScale(const BatchOptions& base) {
  std::printf(
      "scale: 32 radars x 2 Hz, whole calibration (init, build, solve, "
      "uncertainty, diagnostics), 1 thread, each solver in turn; peak RSS of "
      "a process that simulates and calibrates\n");
  PrintScaleHeader("flight");
  const int repetitions = std::max(1, std::min(FLAGS_repetitions, 3));
  std::vector<ScaleRow> rows;
  for (double duration : {1800.0, 3600.0}) {
    rows.push_back(RunScaleRow(ScaleProblem(duration), base, repetitions));
    PrintScaleRow(duration == 1800.0 ? "30 min" : "60 min", rows.back());
  }
  for (int k = 0; k < 2; ++k) {
    std::printf(
        "  %s: doubling the flight costs %.2fx the time (solve %.2fx; median "
        "of %d each)\n",
        kSolverNames[k], rows[1].seconds[k] / rows[0].seconds[k],
        rows[1].solve_seconds[k] / rows[0].solve_seconds[k], repetitions);
  }
  return kExitOk;
}

// The border's cost: a 10 min flight over 32, 100 and 200 radars (each with
// its bias, and with --model's terms, in the border of the banded solver's
// arrowhead), both solvers.
int BenchBorder(const BatchOptions& base) {
  std::printf(
      "border: a 10 min lawnmower flight over N radars at 2 Hz (one border "
      "block per radar and term), whole calibration and its solve stage, 1 "
      "thread, each solver in turn\n");
  PrintScaleHeader("radars");
  const int repetitions = std::max(1, std::min(FLAGS_repetitions, 3));
  for (int radars : {32, 100, 200}) {
    PrintScaleRow(std::to_string(radars),
                  RunScaleRow(ScaleProblem(600.0, radars), base, repetitions));
  }
  return kExitOk;
}

// A line of /proc/self/status ("VmRSS", "VmHWM") in MB.
double ProcStatusMb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0)
      return std::stod(line.substr(key.size() + 1)) / 1024.0;
  }
  return 0.0;
}

struct ImportMemory {
  double rss_growth_mb = -1.0;
  double kept = 0.0;
};

// Reads `path` in a child process; the growth of its peak RSS over the RSS
// before the read (the peak is reset first, /proc/self/clear_refs).
ImportMemory MeasureImportMemory(const std::string& path, double window_s) {
  int fds[2];
  ImportMemory memory;
  if (pipe(fds) != 0) return memory;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::ofstream("/proc/self/clear_refs") << "5";
    const double before = ProcStatusMb("VmRSS");
    ImportOptions options;
    options.time_window_end_s = window_s;
    ImportedLog log;
    std::string error;
    ImportSapient({path}, SapientFraming::kAuto, options, &log, &error);
    ImportMemory out;
    out.rss_growth_mb = ProcStatusMb("VmHWM") - before;
    out.kept = static_cast<double>(log.detections.size());
    const ssize_t written = write(fds[1], &out, sizeof(out));
    _exit(written == sizeof(out) ? 0 : 1);
  }
  close(fds[1]);
  const ssize_t got = read(fds[0], &memory, sizeof(memory));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof(memory)) return ImportMemory();
  return memory;
}

int BenchImport() {
  Problem problem = ScaleProblem(3600.0);
  for (ProblemRadar& radar : problem.radars)
    radar.sensor.scan_rate_hz = Distribution::Fixed(10.0);
  SimulatedFlight flight;
  std::string error;
  if (!Simulate(problem, FLAGS_seed, SimulateOptions(), &flight, &error))
    return BadInput("bench: " + error);
  SapientWriteOptions write;
  write.origin = {54.3520, 18.6466, 0.0};
  write.start_unix_ns = 1717243200LL * 1000000000LL;  // 2024-06-01T12:00Z
  std::string bytes = SapientLogFromFlight(flight.log, write);
  const double detections = static_cast<double>(flight.log.measurements.size());
  std::printf(
      "import: SAPIENT log of 32 radars x 1 h at 10 Hz, %.0f detections, "
      "%.1f MB (%.0f bytes per detection), ParseSapient from memory, 1 "
      "thread\n",
      detections, bytes.size() / 1e6, bytes.size() / detections);
  flight = SimulatedFlight();
  std::vector<double> rates;
  const int repetitions = std::max(3, std::min(FLAGS_repetitions, 7));
  for (int i = 0; i < repetitions; ++i) {
    ImportBuilder builder(ImportOptions(), "sapient");
    const auto start = std::chrono::steady_clock::now();
    const bool ok = ParseSapient(bytes, "bench", SapientFraming::kPrefix32Le,
                                 &builder, &error);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    if (!ok) return BadInput("bench: " + error);
    rates.push_back(static_cast<double>(builder.log().detections.size()) /
                    seconds);
  }
  std::printf(
      "  %.2f M detections/s median (%d runs: %.2f .. %.2f M/s; target >= 1)\n",
      Median(rates) / 1e6, repetitions,
      *std::min_element(rates.begin(), rates.end()) / 1e6,
      *std::max_element(rates.begin(), rates.end()) / 1e6);
  const std::string path =
      "/tmp/radarcal_bench_import_" + std::to_string(getpid()) + ".sapient";
  if (!WriteFileAtomically(path, bytes, &error))
    return BadInput("bench: " + error);
  bytes = std::string();
  const ImportMemory all = MeasureImportMemory(path, 1e300);
  const ImportMemory window = MeasureImportMemory(path, 60.0);
  std::remove(path.c_str());
  std::printf(
      "  reading the file (mmap, released behind the read position): peak RSS "
      "+%.0f MB keeping all %.0f detections (%.0f bytes each), +%.1f MB "
      "keeping the %.0f of a 60 s window\n",
      all.rss_growth_mb, all.kept, all.rss_growth_mb * 1048576.0 / all.kept,
      window.rss_growth_mb, window.kept);
  return kExitOk;
}

}  // namespace

int RunBench() {
  BatchOptions options;
  std::string error;
  if (!BatchOptionsFromFlags(&options, &error))
    return BadInput("bench: " + error);
  const std::string& suite = FLAGS_suite;
  if (suite != "all" && suite != "paper" && suite != "study" &&
      suite != "solvers" && suite != "derivatives" && suite != "scale" &&
      suite != "border" && suite != "import") {
    return BadInput(
        "bench: --suite must be paper, study, solvers, derivatives, scale, "
        "border, import or all");
  }
  if (FLAGS_repetitions < 1)
    return BadInput("bench: --repetitions must be >= 1");
  int status = kExitOk;
  if (suite == "all" || suite == "paper") status |= BenchPaper(options);
  if (suite == "all" || suite == "study") status |= BenchStudy(options);
  if (suite == "all" || suite == "solvers") status |= BenchSolvers(options);
  if (suite == "all" || suite == "derivatives")
    status |= BenchDerivatives(options);
  if (suite == "all" || suite == "scale") status |= BenchScale(options);
  if (suite == "all" || suite == "border") status |= BenchBorder(options);
  if (suite == "all" || suite == "import") status |= BenchImport();
  return status;
}

}  // namespace radarcal::cli
