// radarcal study: the Monte Carlo comparison of both estimators on one problem
// (the paper's Section 4), resumable, shardable, independent of --threads.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "radarcal/io/file_util.h"
#include "radarcal/study/study.h"
#include "text_util.h"

DEFINE_int64(runs, radarcal::StudyOptions().runs,
             "study: simulated flights (the paper: 95000 per network)");
DEFINE_int32(threads, radarcal::StudyOptions().threads,
             "study: worker threads (0: one per core); results do not "
             "depend on it");
DEFINE_bool(resume, false,
            "study: continue the study in --output_dir (after a kill)");
DEFINE_string(
    shard, "",
    "study: run only shard k of N, as k/N with 0 <= k < N (e.g. "
    "$SLURM_ARRAY_TASK_ID/8); combine the folders with radarcal merge");
DEFINE_string(progress, "auto",
              "study: auto (a bar on a terminal, lines otherwise) | "
              "bar | lines | none");
DEFINE_bool(with_crlb, radarcal::StudyOptions().with_crlb,
            "study: compute each run's Cramer-Rao bound (crlb_deg)");

namespace radarcal::cli {
namespace {

bool ParseShard(const std::string& text, int* index, int* count) {
  if (text.empty()) {
    *index = 0;
    *count = 1;
    return true;
  }
  int k = 0, n = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &n, &extra) != 2) return false;
  *index = k;
  *count = n;
  return n >= 1 && k >= 0 && k < n;
}

// Progress on stderr: a bar redrawn at most every 0.1 s on a terminal (as wide
// as the terminal, read at each frame), else a line every 10 s.
class ProgressReporter {
 public:
  explicit ProgressReporter(const std::string& mode)
      : bar_(mode == "bar" || (mode == "auto" && isatty(2))),
        silent_(mode == "none"),
        start_(std::chrono::steady_clock::now()) {}

  void operator()(long done, long total) {
    if (silent_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    if (first_done_ < 0)
      first_done_ = done;  // runs already there when resuming
    const bool finished = done == total;
    const double interval = bar_ ? 0.1 : 10.0;
    if (!finished && elapsed - last_print_ < interval) return;
    last_print_ = elapsed;
    if (bar_) {
      std::string line =
          ProgressBar(done, total, first_done_, elapsed, TerminalColumns(2));
      const size_t length = line.size();
      // Blank what a longer previous frame left on the line.
      if (length < last_length_) line.append(last_length_ - length, ' ');
      last_length_ = length;
      std::fprintf(stderr, "\r%s%s", line.c_str(), finished ? "\n" : "");
    } else {
      const long finished_here = done - first_done_;
      const double rate = elapsed > 0.0 ? finished_here / elapsed : 0.0;
      if (rate > 0.0) {
        std::fprintf(stderr, "study: %ld/%ld runs, %.1f runs/s, ETA %.0f s\n",
                     done, total, rate, (total - done) / rate);
      } else {
        std::fprintf(stderr, "study: %ld/%ld runs\n", done, total);
      }
    }
    std::fflush(stderr);
  }

 private:
  const bool bar_;
  const bool silent_;
  const std::chrono::steady_clock::time_point start_;
  long first_done_ = -1;
  double last_print_ = -1e9;
  size_t last_length_ = 0;
};

}  // namespace

int RunStudy() {
  if (const int code = RequireFlags("study", {"output_dir"}); code != kExitOk)
    return code;
  if (FLAGS_progress != "auto" && FLAGS_progress != "bar" &&
      FLAGS_progress != "lines" && FLAGS_progress != "none") {
    return BadInput("study: --progress must be auto, bar, lines or none");
  }
  std::string path, problem_text, error;
  Problem problem;
  if (!ProblemPathFromFlags(&path, &error) ||
      !ReadFileToString(path, &problem_text, &error) ||
      !ReadProblem(path, &problem, &error)) {
    return BadInput(error);
  }
  StudyOptions options;
  options.runs = FLAGS_runs;
  options.seed = FLAGS_seed;
  options.with_crlb = FLAGS_with_crlb;
  options.threads = FLAGS_threads;
  if (!ParseShard(FLAGS_shard, &options.shard_index, &options.shard_count)) {
    return BadInput("study: --shard must be k/N with 0 <= k < N, got '" +
                    FLAGS_shard + "'");
  }
  Network ids;
  for (const ProblemRadar& radar : problem.radars) {
    RadarSite site;
    site.id = radar.id;
    ids.radars.push_back(site);
  }
  BatchOptions batch;
  if (!BatchOptionsFromFlags(&batch, &error) ||
      !EpochAverageOptionsFromFlags(ids, problem.route.height_m,
                                    &options.baseline, &error)) {
    return BadInput("study: " + error);
  }
  gflags::CommandLineFlagInfo solver_flag;
  options.SetBatch(batch,
                   gflags::GetCommandLineFlagInfo("solver", &solver_flag) &&
                       !solver_flag.is_default);
  if (!options.Check(&error)) return BadInput("study: " + error);
  std::string paper_path;
  nlohmann::json paper;
  if (!BundledDataPath("data/paper_reference.json", &paper_path, &error) ||
      !PaperReferenceFor(paper_path, problem.name, &paper, &error)) {
    return BadInput("study: " + error);
  }
  ProgressReporter reporter(FLAGS_progress);
  if (!RunStudy(
          problem, problem_text, options, paper, FLAGS_output_dir, FLAGS_resume,
          [&](long done, long total) { reporter(done, total); }, &error)) {
    return BadInput(error);
  }
  std::printf(
      "study %s: %ld runs%s -> %s (summary.md, runs.csv)\n",
      problem.name.c_str(), FLAGS_runs,
      options.shard_count > 1 ? (" (shard " + FLAGS_shard + ")").c_str() : "",
      FLAGS_output_dir.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
