// The Monte Carlo study (the paper's Section 4, for both estimators): N
// simulated flights of one problem, each calibrated by batch and epoch_average,
// with the CRLB. Run i flies seed DeriveSeed(study seed, i), so results do not
// depend on threads, shards or resumes. Each finished run is appended as one
// line to records.jsonl and flushed, so a study killed at any moment loses at
// most the runs in flight; --resume drops a torn last line and continues. Every
// output is rendered from the parsed records, so a resumed, threaded or merged
// study writes the same bytes.
#ifndef RADARCAL_STUDY_STUDY_H_
#define RADARCAL_STUDY_STUDY_H_

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/sim/problem.h"
#include "radarcal/study/records.h"

namespace radarcal {

struct StudyOptions {
  long runs = 1000;
  std::uint64_t seed = 1;
  int shard_index = 0;  // this process runs shard shard_index of shard_count
  int shard_count = 1;
  int threads = 0;        // worker threads; 0: one per core
  bool with_crlb = true;  // the Cramer-Rao bound of every run (a few ms each)
  BatchOptions batch;
  EpochAverageOptions baseline;  // target_height_m: the problem's drone height

  bool Check(std::string* why) const;
  // Takes the user's batch options; the study is the inner loop, so it runs
  // the banded solver unless the user chose the solver (`solver_chosen`).
  void SetBatch(const BatchOptions& user, bool solver_chosen);
};

// The run indices [first, last) of a shard: contiguous, balanced, covering all
// runs.
void ShardRange(long runs, int index, int count, long* first, long* last);

// Simulates run `run` and calibrates it with both estimators.
RunRecord RunOneFlight(const Problem& problem, const StudyOptions& options,
                       long run);

// The study's identity (study.json): problem text hash, runs, seed, shard and
// every estimator option. A resume must match it; merged shards must match but
// for the shard.
std::string StudyConfigJson(const std::string& problem_text,
                            const Problem& problem,
                            const StudyOptions& options);

// Complete records of a records.jsonl file, sorted by run; a torn or malformed
// line is skipped and counted in *skipped; a repeated run keeps its first
// record.
bool ReadRecords(const std::string& path, std::vector<RunRecord>* records,
                 int* skipped, std::string* error);

// Reports (done, total) after each run; called from one thread at a time.
using StudyProgress = std::function<void(long done, long total)>;

// Runs (or, with resume, continues) the study into output_dir and writes
// study.json, records.jsonl, runs.csv, timings.csv, timings.json, summary.json,
// summary.md and histograms.csv. `paper_reference` is
// data/paper_reference.json's entry for the problem (or null). False with a
// reason on a bad output folder, a resume that does not match, or a write
// error.
bool RunStudy(const Problem& problem, const std::string& problem_text,
              const StudyOptions& options,
              const nlohmann::json& paper_reference,
              const std::string& output_dir, bool resume,
              const StudyProgress& progress, std::string* error);

// Combines the shard folders into one study folder, byte-identical to the study
// run as one shard. The shards must share their configuration and cover every
// run once.
bool MergeStudies(const std::vector<std::string>& inputs,
                  const nlohmann::json& paper_reference,
                  const std::string& output_dir, std::string* error);

// The paper's numbers for a problem, from data/paper_reference.json: null
// when the paper has none for `problem_name`; false (with the reason) when the
// file cannot be read, so a missing file never passes for "no numbers".
bool PaperReferenceFor(const std::string& path, const std::string& problem_name,
                       nlohmann::json* reference, std::string* error);

}  // namespace radarcal

#endif  // RADARCAL_STUDY_STUDY_H_
