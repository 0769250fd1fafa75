// The study runner: deterministic runs, an append-only checkpoint, shards and
// merge.
#include "radarcal/study/study.h"

#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/model_choice.h"
#include "radarcal/estimators/option_table.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/json.h"
#include "radarcal/io/schema.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/simulated_crlb.h"
#include "radarcal/study/statistics.h"

namespace radarcal {
namespace {

constexpr const char* kConfigFile = "study.json";
constexpr const char* kRecordsFile = "records.jsonl";

// FNV-1a, 64 bit: a stable fingerprint of the problem file's text.
std::string Fingerprint(const std::string& text) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016" PRIx64, hash);
  return buffer;
}

// The settings of `table` as typed JSON values, in table order.
template <typename Options>
nlohmann::ordered_json OptionsJson(const OptionTable<Options>& table,
                                   const Options& options) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const OptionField<Options>& field : table) {
    const std::string text = field.get(options);
    switch (field.type) {
      case OptionType::kDouble:
        j[field.name] = NumberOf(text);
        break;
      case OptionType::kInt:
        j[field.name] = static_cast<int>(NumberOf(text));
        break;
      case OptionType::kBool:
        j[field.name] = text == "true";
        break;
      case OptionType::kString:
        j[field.name] = text;
        break;
      case OptionType::kOptionalDouble:
        j[field.name] = text.empty() ? nlohmann::ordered_json(nullptr)
                                     : nlohmann::ordered_json(NumberOf(text));
        break;
    }
  }
  return j;
}

EstimatorOutcome Outcome(const Calibration& c, const SimulationTruth& truth) {
  EstimatorOutcome o;
  o.estimator = c.estimator;
  o.converged = c.IsUsable();
  o.iterations_key = c.iterations_key;
  o.iterations = c.iterations;
  o.solve_ms = 1e3 * c.solve_time_s;
  o.height_model = c.height_model;
  for (size_t r = 0; r < truth.radars.size(); ++r) {
    const RadarCalibration& rc = c.radars[r];
    // The error is estimated - true correction: what is left of the azimuth
    // error once the estimated correction is applied.
    const bool usable = o.converged && std::isfinite(rc.azimuth_correction_rad);
    const double error =
        WrapToPi(rc.azimuth_correction_rad -
                 CorrectionFromBias(truth.radars[r].azimuth_bias_rad));
    o.azimuth_correction_deg.push_back(
        usable ? RadToDeg(rc.azimuth_correction_rad) : kNaN);
    o.error_deg.push_back(usable ? RadToDeg(error) : kNaN);
    o.azimuth_correction_sigma_deg.push_back(
        o.converged ? RadToDeg(rc.azimuth_correction_sigma_rad) : kNaN);
    o.detections.push_back(rc.detections);
    o.detections_used.push_back(rc.detections_used);
    o.outliers.push_back(rc.outliers);
    if (!c.azimuth_model.empty()) {
      std::array<bool, kNumAzimuthTerms> terms{};
      for (int k = 0; k < kNumAzimuthTerms; ++k)
        terms[k] = !std::isnan(rc.azimuth_terms[k]);
      o.azimuth_models.push_back(AzimuthModelName(terms));
      o.nuisance_models.push_back(NuisanceModelName(
          {std::isfinite(rc.range_bias_m), std::isfinite(rc.time_offset_s)}));
    }
  }
  // The residual tests that ran, per radar (none: no list at all).
  bool any = false;
  std::vector<std::vector<DiagnosticOutcome>> diagnostics(truth.radars.size());
  for (size_t r = 0; o.converged && r < truth.radars.size(); ++r) {
    for (const DiagnosticTest& t : c.radars[r].diagnostics.tests) {
      if (!t.tested) continue;
      diagnostics[r].push_back({t.name, t.p_value, t.conditional_p_value,
                                t.failed, t.effect, t.effect_sigma});
      any = true;
    }
  }
  if (any) o.diagnostics = std::move(diagnostics);
  return o;
}

// timings.json: mean, median and largest wall time per estimator.
std::string TimingsJson(const std::vector<RunRecord>& records) {
  nlohmann::ordered_json j;
  j["schema_version"] = kSchemaVersion;
  j["note"] =
      "wall times of this machine and run; not part of the reproducible "
      "outputs";
  j["estimators"] = nlohmann::ordered_json::array();
  if (!records.empty()) {
    for (size_t e = 0; e < records.front().outcomes.size(); ++e) {
      std::vector<double> ms;
      for (const RunRecord& r : records) ms.push_back(r.outcomes[e].solve_ms);
      double sum = 0.0;
      for (double v : ms) sum += v;
      std::sort(ms.begin(), ms.end());
      j["estimators"].push_back(
          {{"estimator", records.front().outcomes[e].estimator},
           {"runs", ms.size()},
           {"mean_solve_ms", sum / ms.size()},
           {"median_solve_ms", ms[ms.size() / 2]},
           {"max_solve_ms", ms.back()}});
    }
  }
  return j.dump(2) + "\n";
}

bool WriteOutputs(const std::string& dir, const std::string& problem,
                  const std::vector<RunRecord>& records,
                  const nlohmann::json& paper, std::string* error) {
  const StudySummary summary = Summarize(problem, records);
  return WriteFileAtomically(JoinPath(dir, "runs.csv"), RunsCsv(records),
                             error) &&
         WriteFileAtomically(JoinPath(dir, "timings.csv"), TimingsCsv(records),
                             error) &&
         WriteFileAtomically(JoinPath(dir, "diagnostics.csv"),
                             DiagnosticsCsv(records), error) &&
         WriteFileAtomically(JoinPath(dir, "timings.json"),
                             TimingsJson(records), error) &&
         WriteFileAtomically(JoinPath(dir, "summary.json"),
                             SummaryToJson(summary, paper), error) &&
         WriteFileAtomically(JoinPath(dir, "summary.md"),
                             SummaryToMarkdown(summary, paper), error) &&
         WriteFileAtomically(JoinPath(dir, "histograms.csv"),
                             HistogramsCsv(records), error);
}

std::string RecordsText(const std::vector<RunRecord>& records) {
  std::string text;
  for (const RunRecord& r : records) text += RecordToJsonLine(r) + "\n";
  return text;
}

// study.json without its shard, for comparing shards.
std::string WithoutShard(const std::string& config_text) {
  nlohmann::ordered_json j =
      nlohmann::ordered_json::parse(config_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return config_text;
  j.erase("shard");
  return j.dump();
}

}  // namespace

void StudyOptions::SetBatch(const BatchOptions& user, bool solver_chosen) {
  batch = user;
  if (!solver_chosen) batch.solver_kind = SolverKind::kBanded;
}

bool StudyOptions::Check(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    *why = reason;
    return false;
  };
  if (runs < 1) return fail("runs must be >= 1");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    return fail("shard must be k/N with 0 <= k < N");
  }
  if (shard_count > runs) return fail("more shards than runs");
  if (threads < 0 || threads > 256) {
    return fail("threads must lie in [0, 256] (0: one per core)");
  }
  if (!batch.Check(why)) return false;
  return baseline.Check(why);
}

void ShardRange(long runs, int index, int count, long* first, long* last) {
  *first = runs * index / count;
  *last = runs * (index + 1) / count;
}

RunRecord RunOneFlight(const Problem& problem, const StudyOptions& options,
                       long run) {
  RunRecord record;
  record.run = run;
  record.seed = DeriveSeed(options.seed, static_cast<std::uint64_t>(run));
  SimulatedFlight flight;
  std::string error;
  const bool simulated =
      Simulate(problem, record.seed, SimulateOptions(), &flight, &error);
  record.truth = flight.truth.radars;
  record.crlb_deg.assign(problem.radars.size(), kNaN);
  const Calibration batch =
      CalibrateBatch(flight.log, options.batch).calibration;
  // The bound of the model fitted (auto: the one it chose; FittedModel).
  if (simulated && options.with_crlb) {
    const std::vector<double> bound =
        CrlbAtTruth(flight, FittedModel(options.batch.model, batch))
            .azimuth_bias_sigma_rad;
    for (size_t r = 0; r < bound.size() && r < record.crlb_deg.size(); ++r)
      record.crlb_deg[r] = RadToDeg(bound[r]);
  }
  record.outcomes.push_back(Outcome(batch, flight.truth));
  record.outcomes.push_back(
      Outcome(CalibrateEpochAverage(flight.log, options.baseline).calibration,
              flight.truth));
  return record;
}

std::string StudyConfigJson(const std::string& problem_text,
                            const Problem& problem,
                            const StudyOptions& options) {
  nlohmann::ordered_json j;
  j["schema_version"] = kSchemaVersion;
  j["problem"] = problem.name;
  j["problem_fnv1a64"] = Fingerprint(problem_text);
  j["runs"] = options.runs;
  j["seed"] = options.seed;
  j["shard"] = std::to_string(options.shard_index) + "/" +
               std::to_string(options.shard_count);
  j["with_crlb"] = options.with_crlb;
  // Every setting of each estimator, from its option table, so none can be
  // missing; plus the baseline's two settings that the study derives.
  j["batch"] = OptionsJson(BatchOptionTable(), options.batch);
  j["epoch_average"] = OptionsJson(EpochAverageOptionTable(), options.baseline);
  j["epoch_average"]["target_height_m"] =
      JsonNumberOrNull(options.baseline.target_height_m);
  j["epoch_average"]["approximation_radar"] =
      options.baseline.approximation_radar;
  return j.dump(2) + "\n";
}

bool ReadRecords(const std::string& path, std::vector<RunRecord>* records,
                 int* skipped, std::string* error) {
  std::string content;
  if (!ReadFileToString(path, &content, error)) return false;
  records->clear();
  *skipped = 0;
  std::set<long> seen;
  size_t start = 0;
  while (start < content.size()) {
    size_t end = content.find('\n', start);
    const bool complete = end != std::string::npos;
    if (!complete) end = content.size();
    const std::string line = content.substr(start, end - start);
    start = end + 1;
    RunRecord record;
    if (!complete || !RecordFromJsonLine(line, &record)) {
      if (!line.empty()) ++*skipped;
      continue;
    }
    if (seen.insert(record.run).second) records->push_back(std::move(record));
  }
  std::sort(
      records->begin(), records->end(),
      [](const RunRecord& a, const RunRecord& b) { return a.run < b.run; });
  return true;
}

namespace {

// Starts a new checkpoint in `output_dir`, or (resume) checks that the study
// there has these settings and reads its complete records, rewriting the
// checkpoint without a torn tail.
bool OpenCheckpoint(const std::string& output_dir, const std::string& config,
                    bool resume, std::vector<RunRecord>* records,
                    std::string* error) {
  const std::string config_path = JoinPath(output_dir, kConfigFile);
  const std::string records_path = JoinPath(output_dir, kRecordsFile);
  std::error_code ec;
  records->clear();
  if (!resume) {
    if (std::filesystem::exists(config_path, ec) ||
        std::filesystem::exists(records_path, ec)) {
      *error = output_dir +
               ": already holds a study; pass --resume to continue it, or "
               "choose another folder";
      return false;
    }
    return WriteFileAtomically(config_path, config, error) &&
           WriteFileAtomically(records_path, "", error);
  }
  std::string existing;
  if (!std::filesystem::exists(config_path, ec)) {
    *error = output_dir + ": no study to resume (no " + kConfigFile + ")";
    return false;
  }
  if (!ReadFileToString(config_path, &existing, error)) return false;
  if (existing != config) {
    *error = config_path +
             ":0: --resume with different settings than the study in this "
             "folder (problem, runs, seed, shard and estimator options must "
             "match)";
    return false;
  }
  int skipped = 0;
  if (std::filesystem::exists(records_path, ec) &&
      !ReadRecords(records_path, records, &skipped, error)) {
    return false;
  }
  return WriteFileAtomically(records_path, RecordsText(*records), error);
}

// The runs of [first, last) not yet in `records` (false for a run outside).
bool PendingRuns(const std::vector<RunRecord>& records, long first, long last,
                 const std::string& records_path, std::vector<char>* done,
                 std::string* error) {
  done->assign(last - first, 0);
  for (const RunRecord& r : records) {
    if (r.run < first || r.run >= last) {
      *error = records_path + ":0: holds run " + std::to_string(r.run) +
               ", outside this shard's runs [" + std::to_string(first) + ", " +
               std::to_string(last) + ")";
      return false;
    }
    (*done)[r.run - first] = 1;
  }
  return true;
}

// The worker pool: runs every pending run of [first, last) and appends its
// record to the checkpoint as one flushed line, in completion order. An
// exception in a run stops the pool and is reported.
bool RunPool(const Problem& problem, const StudyOptions& options, long first,
             long last, const std::vector<char>& done, long completed,
             const std::string& records_path, const StudyProgress& progress,
             std::string* error) {
  std::FILE* checkpoint = std::fopen(records_path.c_str(), "ab");
  if (checkpoint == nullptr) {
    *error = records_path + ": cannot append";
    return false;
  }
  std::atomic<long> next(first);
  std::mutex mutex;
  bool write_failed = false;
  std::string worker_error;  // the first exception of a worker, if any
  if (progress) progress(completed, last - first);
  auto worker = [&]() {
    for (long run = next++; run < last; run = next++) {
      if (done[run - first]) continue;
      std::string line;
      try {
        line = RecordToJsonLine(RunOneFlight(problem, options, run)) + "\n";
      } catch (const std::exception& e) {
        // An exception may not leave a thread: stop every worker, report it.
        std::lock_guard<std::mutex> lock(mutex);
        if (worker_error.empty()) {
          worker_error = "run " + std::to_string(run) + ": " + e.what();
        }
        next = last;
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (std::fputs(line.c_str(), checkpoint) < 0 ||
          std::fflush(checkpoint) != 0) {
        write_failed = true;
      }
      ++completed;
      if (progress) progress(completed, last - first);
    }
  };
  const int workers =
      options.threads > 0
          ? options.threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (int t = 0; t < workers; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (std::fclose(checkpoint) != 0 || write_failed) {
    *error = records_path + ": write failed";
    return false;
  }
  if (!worker_error.empty()) {
    *error = "study stopped: " + worker_error +
             " (finished runs are kept; fix the cause and --resume)";
    return false;
  }
  return true;
}

}  // namespace

bool RunStudy(const Problem& problem, const std::string& problem_text,
              const StudyOptions& options,
              const nlohmann::json& paper_reference,
              const std::string& output_dir, bool resume,
              const StudyProgress& progress, std::string* error) {
  if (!options.Check(error) || !EnsureDirectory(output_dir, error))
    return false;
  const std::string records_path = JoinPath(output_dir, kRecordsFile);
  std::vector<RunRecord> records;
  if (!OpenCheckpoint(output_dir,
                      StudyConfigJson(problem_text, problem, options), resume,
                      &records, error)) {
    return false;
  }
  long first = 0, last = 0;
  ShardRange(options.runs, options.shard_index, options.shard_count, &first,
             &last);
  std::vector<char> done;
  if (!PendingRuns(records, first, last, records_path, &done, error) ||
      !RunPool(problem, options, first, last, done,
               static_cast<long>(records.size()), records_path, progress,
               error)) {
    return false;
  }
  int skipped = 0;
  if (!ReadRecords(records_path, &records, &skipped, error)) return false;
  if (static_cast<long>(records.size()) != last - first) {
    *error = records_path + ":0: has " + std::to_string(records.size()) +
             " of " + std::to_string(last - first) + " runs after the study";
    return false;
  }
  // The checkpoint in run order, then every output from the parsed records.
  return WriteFileAtomically(records_path, RecordsText(records), error) &&
         WriteOutputs(output_dir, problem.name, records, paper_reference,
                      error);
}

bool MergeStudies(const std::vector<std::string>& inputs,
                  const nlohmann::json& paper_reference,
                  const std::string& output_dir, std::string* error) {
  if (inputs.empty()) {
    *error = "merge: no inputs";
    return false;
  }
  std::string reference_config, first_config;
  std::vector<RunRecord> all;
  std::set<long> seen;
  for (const std::string& input : inputs) {
    std::string config;
    if (!ReadFileToString(JoinPath(input, kConfigFile), &config, error))
      return false;
    if (reference_config.empty()) {
      reference_config = WithoutShard(config);
      first_config = config;
    } else if (WithoutShard(config) != reference_config) {
      *error = JoinPath(input, kConfigFile) +
               ":0: settings differ from those of " +
               JoinPath(inputs[0], kConfigFile) +
               " (problem, runs, seed and options must match)";
      return false;
    }
    std::vector<RunRecord> records;
    int skipped = 0;
    if (!ReadRecords(JoinPath(input, kRecordsFile), &records, &skipped, error))
      return false;
    for (RunRecord& r : records) {
      if (!seen.insert(r.run).second) {
        *error = JoinPath(input, kRecordsFile) + ":0: run " +
                 std::to_string(r.run) + " is also in another input";
        return false;
      }
      all.push_back(std::move(r));
    }
  }
  nlohmann::ordered_json config =
      nlohmann::ordered_json::parse(first_config, nullptr, false);
  if (config.is_discarded() || !config.contains("runs") ||
      !config["runs"].is_number_integer()) {
    *error = JoinPath(inputs[0], kConfigFile) + ":0: not a radarcal study.json";
    return false;
  }
  if (!config.contains("schema_version") ||
      config["schema_version"] != kSchemaVersion) {
    *error =
        JoinPath(inputs[0], kConfigFile) +
        ":0: written with another output schema (schema_version " +
        (config.contains("schema_version") ? config["schema_version"].dump()
                                           : std::string("1")) +
        ", this radarcal writes " + std::to_string(kSchemaVersion) +
        "); merge it with the radarcal that wrote it";
    return false;
  }
  const long runs = config["runs"].get<long>();
  if (static_cast<long>(all.size()) != runs) {
    *error = "merge: the inputs hold " + std::to_string(all.size()) +
             " of the study's " + std::to_string(runs) +
             " runs (a shard is missing or unfinished)";
    return false;
  }
  std::sort(all.begin(), all.end(), [](const RunRecord& a, const RunRecord& b) {
    return a.run < b.run;
  });
  config["shard"] = "0/1";
  return EnsureDirectory(output_dir, error) &&
         WriteFileAtomically(JoinPath(output_dir, kConfigFile),
                             config.dump(2) + "\n", error) &&
         WriteFileAtomically(JoinPath(output_dir, kRecordsFile),
                             RecordsText(all), error) &&
         WriteOutputs(output_dir, config.value("problem", std::string()), all,
                      paper_reference, error);
}

bool PaperReferenceFor(const std::string& path, const std::string& problem_name,
                       nlohmann::json* reference, std::string* error) {
  nlohmann::json json;
  *reference = nullptr;
  if (!ReadJsonFile(path, &json, error)) return false;
  if (!json.is_object()) {
    *error = path + ": the paper's reference numbers must be an object";
    return false;
  }
  if (json.contains(problem_name)) *reference = json.at(problem_name);
  return true;
}

}  // namespace radarcal
