// radarcal merge: study shards combined into one folder, byte-identical to the
// study run in one piece.
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "radarcal/io/json.h"
#include "radarcal/study/study.h"

DEFINE_string(inputs, "", "merge: comma-separated study folders (the shards)");

namespace radarcal::cli {

int RunMerge() {
  if (const int code = RequireFlags("merge", {"inputs", "output_dir"});
      code != kExitOk) {
    return code;
  }
  std::vector<std::string> inputs;
  std::stringstream list(FLAGS_inputs);
  for (std::string item; std::getline(list, item, ',');) {
    if (!item.empty()) inputs.push_back(item);
  }
  std::string error;
  nlohmann::json config;
  if (inputs.empty()) return BadInput("merge: --inputs lists no folder");
  if (!ReadJsonFile(inputs[0] + "/study.json", &config, &error))
    return BadInput(error);
  std::string paper_path;
  nlohmann::json paper;
  if (!BundledDataPath("data/paper_reference.json", &paper_path, &error) ||
      !PaperReferenceFor(paper_path, config.value("problem", std::string()),
                         &paper, &error)) {
    return BadInput("merge: " + error);
  }
  if (!MergeStudies(inputs, paper, FLAGS_output_dir, &error))
    return BadInput(error);
  std::printf("merged %zu shards -> %s\n", inputs.size(),
              FLAGS_output_dir.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
