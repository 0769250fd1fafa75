// The association study (study/association_study.h).
#include "radarcal/study/association_study.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/io/association_io.h"
#include "radarcal/io/format.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/sim/telemetry_sim.h"

namespace radarcal {
namespace {

// Sum of squared correction errors over the radars of a usable calibration.
bool SquaredError(const Calibration& calibration, const SimulationTruth& truth,
                  double* sum) {
  if (!calibration.IsUsable()) return false;
  *sum = 0.0;
  for (size_t r = 0; r < truth.radars.size(); ++r) {
    const double error =
        WrapToPi(calibration.radars[r].azimuth_correction_rad -
                 CorrectionFromBias(truth.radars[r].azimuth_bias_rad));
    *sum += error * error;
  }
  return true;
}

AssociationRun OneRun(const Problem& problem, long run, std::uint64_t seed,
                      const AssociationOptions& options,
                      double drone_log_sigma_m) {
  AssociationRun out;
  out.run = run;
  out.seed = DeriveSeed(seed, static_cast<std::uint64_t>(run));
  SimulatedFlight flight;
  std::string error;
  if (!Simulate(problem, out.seed, SimulateOptions(), &flight, &error)) {
    out.status = "failed";
    return out;
  }
  if (drone_log_sigma_m > 0.0) {
    TelemetrySimOptions log_options;
    log_options.sigma_h_m = log_options.sigma_v_m = drone_log_sigma_m;
    log_options.clock_offset_s = 10.0;
    flight.log.telemetry =
        SimulateTelemetry(flight.path, out.seed, log_options);
  }
  const Association a = AssociateFriend(flight.log, options);
  out.status = AssociationStatusName(a.status);
  out.warnings = static_cast<int>(a.warnings.size());
  FlightLog clean;
  clean.network = flight.log.network;
  for (size_t i = 0; i < flight.object.size(); ++i) {
    const bool is_friend = flight.object[i] == 0;
    const bool chosen = a.ok() && a.row_chosen[i];
    (is_friend ? out.friend_rows : out.other_rows) += 1;
    (is_friend ? out.friend_kept : out.other_taken) += chosen ? 1 : 0;
    if (is_friend) {
      clean.measurements.push_back(flight.log.measurements[i]);
      clean.measurements.back().track_id.clear();
    }
  }
  clean.telemetry = flight.log.telemetry;  // like for like
  out.radars = static_cast<int>(flight.truth.radars.size());
  out.clean_ok = SquaredError(CalibrateBatch(clean, options.batch).calibration,
                              flight.truth, &out.clean_sq_error);
  if (a.ok()) {
    out.associated_ok = SquaredError(
        CalibrateBatch(FriendRows(flight.log, a), options.batch).calibration,
        flight.truth, &out.associated_sq_error);
  }
  return out;
}

// Wilson score interval (95%) of k successes in n.
void Wilson(double k, double n, double* low, double* high) {
  if (!(n > 0.0)) {
    *low = *high = kNaN;
    return;
  }
  const double z = 1.959964, p = k / n;
  const double d = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / d;
  const double half =
      z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / d;
  *low = std::max(0.0, centre - half);
  *high = std::min(1.0, centre + half);
}

}  // namespace

std::vector<AssociationRun> RunAssociationStudy(
    const Problem& problem, long runs, std::uint64_t seed, int threads,
    const AssociationOptions& options, double drone_log_sigma_m) {
  std::vector<AssociationRun> out(runs);
  std::atomic<long> next{0};
  const int n =
      threads > 0
          ? threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t) {
    pool.emplace_back([&] {
      for (long i = next++; i < runs; i = next++)
        out[i] = OneRun(problem, i, seed, options, drone_log_sigma_m);
    });
  }
  for (std::thread& t : pool) t.join();
  return out;
}

std::string AssociationRunsCsv(const std::vector<AssociationRun>& runs) {
  std::string csv = CsvHeader(
      {"run", "seed", "status", "friend_rows", "friend_kept", "other_rows",
       "other_taken", "warnings", "clean_rms_deg", "associated_rms_deg"});
  CsvLine line;
  auto rms = [](bool ok, double sum, int radars) {
    return ok ? RadToDeg(std::sqrt(sum / radars)) : kNaN;
  };
  for (const AssociationRun& r : runs) {
    line.Text(std::to_string(r.run))
        .Text(std::to_string(r.seed))
        .Text(r.status)
        .Text(std::to_string(r.friend_rows))
        .Text(std::to_string(r.friend_kept))
        .Text(std::to_string(r.other_rows))
        .Text(std::to_string(r.other_taken))
        .Text(std::to_string(r.warnings))
        .Cell(rms(r.clean_ok, r.clean_sq_error, r.radars), 6)
        .Cell(rms(r.associated_ok, r.associated_sq_error, r.radars), 6);
    line.AppendTo(&csv);
  }
  return csv;
}

std::string AssociationSummaryMarkdown(
    const std::string& problem, const std::vector<AssociationRun>& runs) {
  double fr = 0, fk = 0, orows = 0, ot = 0, clean = 0, assoc = 0;
  int ok = 0, ambiguous = 0, failed = 0, silent = 0, paired = 0, radars = 0;
  for (const AssociationRun& r : runs) {
    ok += r.status == "ok";
    ambiguous += r.status == "ambiguous";
    failed += r.status == "failed";
    fr += r.friend_rows;
    fk += r.friend_kept;
    orows += r.other_rows;
    ot += r.other_taken;
    const bool wrong =
        r.status == "ok" && (r.friend_kept < 0.99 * r.friend_rows ||
                             r.other_taken > 0.005 * r.other_rows);
    silent += wrong && r.warnings == 0;
    if (r.clean_ok && r.associated_ok) {
      ++paired;
      radars += r.radars;
      clean += r.clean_sq_error;
      assoc += r.associated_sq_error;
    }
  }
  double kl, kh, tl, th;
  Wilson(fk, fr, &kl, &kh);
  Wilson(ot, orows, &tl, &th);
  // Locale-independent numbers (core/number_text.h), as every output.
  const auto share = [](double part, double whole, double low, double high) {
    return FixedText(part, 0) + " of " + FixedText(whole, 0) + " = " +
           FixedText(whole > 0 ? 100.0 * part / whole : 0.0, 4) + "% [" +
           FixedText(100.0 * low, 4) + ", " + FixedText(100.0 * high, 4) + "]";
  };
  return "## " + problem + ": " + std::to_string(runs.size()) +
         " scenes\n\n| measure | value |\n|---|---|\n"
         "| status ok / ambiguous / failed | " +
         std::to_string(ok) + " / " + std::to_string(ambiguous) + " / " +
         std::to_string(failed) + " |\n| friend detections kept | " +
         share(fk, fr, kl, kh) + " |\n| other detections taken | " +
         share(ot, orows, tl, th) +
         " |\n| wrong associations without a warning | " +
         std::to_string(silent) + " |\n| batch RMS error, clean flight | " +
         FixedText(RadToDeg(std::sqrt(clean / std::max(radars, 1))), 5) +
         " deg (" + std::to_string(paired) +
         " runs) |\n| batch RMS error, associated | " +
         FixedText(RadToDeg(std::sqrt(assoc / std::max(radars, 1))), 5) +
         " deg |\n| ratio associated / clean | " +
         FixedText(std::sqrt(assoc / std::max(clean, 1e-300)), 4) + " |\n";
}

}  // namespace radarcal
