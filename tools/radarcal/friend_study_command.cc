// radarcal friend_study: the association study of a scene problem (study/
// association_study.h); writes runs.csv and summary.md, prints the summary.
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "friend_flags.h"
#include "output_folder.h"
#include "radarcal/study/association_study.h"
#include "telemetry_flags.h"

DECLARE_int64(runs);
DECLARE_int32(threads);

namespace radarcal::cli {

int RunFriendStudy() {
  if (const int code = RequireFlags("friend_study", {"problem", "output_dir"});
      code != kExitOk) {
    return code;
  }
  if (FLAGS_runs < 1 || FLAGS_runs > 1000000)
    return BadInput("friend_study: --runs must be in [1, 1000000]");
  Problem problem;
  std::string error;
  if (!ReadProblem(FLAGS_problem, &problem, &error)) return BadInput(error);
  if (!problem.scene.enabled) {
    return BadInput(FLAGS_problem +
                    ": not a scene (no \"scene\"): rows carry no track ids");
  }
  BatchOptions batch;
  AssociationOptions options;
  if (!BatchOptionsFromFlags(&batch, &error) ||
      !AssociationOptionsFromFlags(Network(), batch, &options, &error)) {
    return BadInput("friend_study: " + error);
  }
  OutputFolder out(FLAGS_output_dir);
  if (!out.CheckUsable(&error)) return BadInput(error);
  const std::vector<AssociationRun> runs =
      RunAssociationStudy(problem, FLAGS_runs, FLAGS_seed, FLAGS_threads,
                          options, FLAGS_drone_log_sigma_m);
  const std::string summary = AssociationSummaryMarkdown(problem.name, runs);
  if (!out.Write("runs.csv", AssociationRunsCsv(runs), &error) ||
      !out.Write("summary.md", summary, &error)) {
    return BadInput(error);
  }
  out.Commit();
  std::printf("%s", summary.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
