// Command dispatch and flag handling on gflags. Flags are set one by one with
// SetCommandLineOption, so every usage error (unknown flag, a flag of another
// command, a malformed value, a stray argument) gets one line and exit code 2,
// never gflags' own exit(1).
#include "cli.h"

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>

#include "commands.h"
#include "common_flags.h"
#include "friend_flags.h"
#include "radarcal/estimators/option_table.h"
#include "radarcal/io/file_util.h"
#include "route_flags.h"
#include "telemetry_flags.h"
#include "text_util.h"

namespace radarcal::cli {
namespace {

// glog's flags and --data_dir (where the bundled problems and data are) apply
// to every command.
const std::vector<std::string> kLoggingFlags = {
    "data_dir",        "v",           "logtostderr", "alsologtostderr",
    "stderrthreshold", "minloglevel", "log_dir",     "vmodule"};

std::vector<std::string> Concat(
    std::initializer_list<std::vector<std::string>> lists) {
  std::vector<std::string> all;
  for (const auto& list : lists)
    all.insert(all.end(), list.begin(), list.end());
  return all;
}

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"demo",
       "simulate the bundled 4-radar flight, calibrate it with both estimators "
       "and print the corrections next to the truth",
       "[--problem=F] [--seed=N]",
       Concat({{"problem", "seed", "output_dir"}, kBatchFlags, kBaselineFlags}),
       RunDemo},
      {"simulate",
       "simulate one calibration flight of a problem file into network.json, "
       "measurements.csv (or a SAPIENT or ASTERIX log), truth.json and "
       "trajectory_truth.csv",
       "--problem=F --seed=N --output_dir=D [--format=csv|sapient|asterix048] "
       "[--start_time_utc=T] [--trajectory_step_s=S] | a route file: "
       "--network=F|--problem=F --route=route.csv|mission.plan",
       Concat({{"problem", "seed", "output_dir", "write_sigmas", "format",
                "start_time_utc", "trajectory_step_s", "network", "route"},
               kRouteShapeFlags,
               kNominalRadarFlags,
               kSimulateDroneLogFlags}),
       RunSimulate},
      {"import",
       "read a field log (SAPIENT BSI Flex 335 v2.0, ASTERIX CAT048 raw or "
       "pcap) into network.json, measurements.csv and import_report.json",
       "--format=sapient|asterix048 --input=FILE[,FILE...] --output_dir=D "
       "[--network=F] [--time_window=t0,t1]",
       {"format", "input", "output_dir", "network", "time_window",
        "sapient_framing", "max_node_motion_m", "udp_port"},
       RunImport},
      {"calibrate",
       "estimate every radar's azimuth correction from a flight log",
       "--network=F --measurements=F --output_dir=D "
       "[--estimator=batch|epoch_average|"
       "both] [--target_height_m=H] [--track_id=K] [--friend=auto] "
       "[--drone_log=F]",
       Concat({{"network", "measurements", "output_dir", "estimator",
                "track_id", "epoch_deltas"},
               kFriendFlags,
               kDroneLogFlags,
               kBatchFlags,
               kBaselineFlags}),
       RunCalibrate},
      {"apply",
       "write the measurements with corrected azimuths (Eq. 24), all other "
       "columns unchanged",
       "--calibration=F --measurements=F --output=F [--estimator=batch]",
       {"calibration", "measurements", "output", "estimator"},
       RunApply},
      {"study",
       "Monte Carlo study of both estimators on many simulated flights (paper, "
       "Sec. 4)",
       "--problem=F --runs=N --seed=S --threads=T --output_dir=D [--resume] "
       "[--shard=k/N]",
       Concat({{"problem", "runs", "seed", "threads", "output_dir", "resume",
                "shard", "progress", "with_crlb"},
               kBatchFlags,
               kBaselineFlags}),
       RunStudy},
      {"friend_study",
       "association study of a scene problem: friend detections kept, "
       "others taken, ambiguities, batch error against the clean flight",
       "--problem=F --runs=N --seed=S --output_dir=D [--threads=T] "
       "[--friend_speed=a,b] [--friend_window=t0,t1]",
       Concat({{"problem", "runs", "seed", "threads", "output_dir",
                "friend_window", "friend_speed", "friend_min_detections",
                "drone_log_sigma_m"},
               kBatchFlags}),
       RunFriendStudy},
      {"merge",
       "combine study shards into one study folder",
       "--inputs=D1,D2,... --output_dir=D",
       {"inputs", "output_dir"},
       RunMerge},
      {"crlb",
       "Cramer-Rao lower bound of each radar's bias for a problem or a logged "
       "flight",
       "--problem=F --seed=N [--output_dir=D] | --network=F --measurements=F "
       "[--target_height_m=H] [--output_dir=D] | expected bound of a route: "
       "--network=F --route=route.csv|mission.plan [--speed_mps=V] "
       "[--height_m=H] [--scan_rate_hz=R] | --problem=F --expected",
       Concat({{"problem", "seed", "output_dir", "network", "measurements",
                "track_id", "route", "expected"},
               kRouteShapeFlags,
               kNominalRadarFlags,
               kDroneLogFlags,
               kBatchFlags}),
       RunCrlb},
      {"plan",
       "plan the shortest calibration flight that reaches a target bound on "
       "every radar (route.csv, mission.plan, route.kml, plan.json)",
       "--network=F|--problem=F --target_sigma_deg=T --output_dir=D "
       "[--speed_mps=10] [--height_m=20] [--min_turn_radius_m=50] "
       "[--detection_range_m=2500] [--keep_out=F.geojson] "
       "[--takeoff=lat,lon] [--max_flight_s=3600]",
       Concat({{"network", "problem", "output_dir", "target_sigma_deg",
                "takeoff", "keep_out", "max_flight_s"},
               kRouteShapeFlags,
               kNominalRadarFlags,
               kBatchFlags}),
       RunPlan},
      {"bench",
       "time the batch solver on simulated flights (both solvers on the paper "
       "flight, the study's inner loop, linear solvers, derivatives, scale, "
       "the border's cost) and the SAPIENT import",
       "[--suite=NAME (below)] [--repetitions=N]",
       Concat({{"suite", "repetitions", "seed"}, kBatchFlags}), RunBench},
  };
  return commands;
}

const Command* FindCommand(const std::string& name) {
  for (const Command& c : Commands()) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

void PrintUsage(FILE* out) {
  std::fprintf(
      out,
      "radarcal: north (azimuth) calibration of a radar network from one "
      "drone flight\n\n"
      "usage: radarcal <command> [--flags]\n"
      "       radarcal help <command>   flags of a command, defaults, units\n\n"
      "commands:\n");
  size_t name_width = 0;
  for (const Command& c : Commands())
    name_width = std::max(name_width, std::string(c.name).size());
  const std::string indent(name_width + 3, ' ');
  for (const Command& c : Commands()) {
    // The summary wrapped beside the name, continued under itself.
    const std::string text = WrapText(c.summary, kHelpColumns, indent);
    std::fprintf(out, "  %-*s %s\n", static_cast<int>(name_width), c.name,
                 text.substr(indent.size()).c_str());
  }
  std::fprintf(
      out, "\n%s\n%s\n%s\n",
      WrapText("exit codes: 0 ok, 2 bad input or usage, 3 estimation failed "
               "(batch whenever it ran, else epoch_average; a failed baseline "
               "beside batch is reported and exits 0)",
               kHelpColumns, "")
          .c_str(),
      WrapText("logging: --v=1 verbose (solver reports), --logtostderr "
               "(default on)",
               kHelpColumns, "")
          .c_str(),
      WrapText("data: every command takes --data_dir=DIR, the folder of the "
               "bundled problems/ and data/ (default: $RADARCAL_DATA_DIR, else "
               "share/radarcal of the install prefix)",
               kHelpColumns, "")
          .c_str());
}

// The type a flag is documented with: the option table's (a number flag that
// may be left empty is a gflags string), else gflags' own.
std::string OptionTypeNameOf(const std::string& name,
                             const std::string& gflags_type) {
  if (const auto* field = FindOption(BatchOptionTable(), name))
    return OptionTypeName(field->type);
  if (const auto* field = FindOption(EpochAverageOptionTable(), name))
    return OptionTypeName(field->type);
  return gflags_type;
}

// False (with why) when `name` is a setting of an option table and `value`
// does not parse as it; true for every other flag (gflags checks those).
bool OptionValueParses(const std::string& name, const std::string& value,
                       std::string* why) {
  if (const auto* field = FindOption(BatchOptionTable(), name)) {
    BatchOptions options;
    return field->set(value, &options, why);
  }
  if (const auto* field = FindOption(EpochAverageOptionTable(), name)) {
    EpochAverageOptions options;
    return field->set(value, &options, why);
  }
  return true;
}

// "usage: radarcal <command> <flags>", wrapped, continued under the flags.
std::string UsageLine(const Command& command) {
  const std::string head = "usage: radarcal " + std::string(command.name) + " ";
  const std::string indent(head.size(), ' ');
  return head +
         WrapText(command.usage, kHelpColumns, indent).substr(indent.size());
}

// Every line within kHelpColumns: the flag's name, type and default on one
// line (the default on the next when it does not fit), its help below.
void PrintCommandHelp(const Command& command) {
  std::printf("%s\n\n%s\n\nflags:\n", UsageLine(command).c_str(),
              WrapText(command.summary, kHelpColumns, "").c_str());
  for (const std::string& name : command.flags) {
    gflags::CommandLineFlagInfo info;
    CHECK(gflags::GetCommandLineFlagInfo(name.c_str(), &info)) << name;
    const std::string type = OptionTypeNameOf(name, info.type);
    const std::string value =
        info.default_value.empty() ? "\"\"" : info.default_value;
    std::string head =
        "  --" + info.name + " (" + type + ", default: " + value + ")";
    if (head.size() > kHelpColumns) {
      head = "  --" + info.name + " (" + type + ")\n" +
             WrapText("default: " + value, kHelpColumns, "      ");
    }
    std::printf("%s\n%s\n", head.c_str(),
                WrapText(info.description, kHelpColumns, "      ").c_str());
  }
  std::printf("\n  also: --v=N (verbose logging), --logtostderr\n");
}

int UsageError(const std::string& message, const Command* command) {
  std::fprintf(stderr, "radarcal: %s\n", message.c_str());
  if (command != nullptr) {
    std::fprintf(stderr, "%s\n(see: radarcal help %s)\n",
                 UsageLine(*command).c_str(), command->name);
  } else {
    std::fprintf(stderr, "(see: radarcal --help)\n");
  }
  return kExitBadInput;
}

// Applies "--name=value", "--name value", "--flag" and "--noflag" arguments.
int SetFlags(const Command& command, int argc, char** argv) {
  std::vector<std::string> accepted = command.flags;
  accepted.insert(accepted.end(), kLoggingFlags.begin(), kLoggingFlags.end());
  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-') {
      return UsageError(
          "unexpected argument '" + arg + "' (flags are --name=value)",
          &command);
    }
    arg.erase(0, arg[1] == '-' ? 2 : 1);
    std::string name = arg, value;
    const size_t equals = arg.find('=');
    const bool has_value = equals != std::string::npos;
    if (has_value) {
      name = arg.substr(0, equals);
      value = arg.substr(equals + 1);
    }
    if (name == "help" || name == "h") {
      PrintCommandHelp(command);
      std::exit(kExitOk);
    }
    gflags::CommandLineFlagInfo info;
    bool negated = false;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info) && !has_value &&
        name.rfind("no", 0) == 0 &&
        gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info) &&
        info.type == "bool") {
      negated = true;
      name = name.substr(2);
    }
    if (std::find(accepted.begin(), accepted.end(), name) == accepted.end()) {
      const bool exists = gflags::GetCommandLineFlagInfo(name.c_str(), &info);
      const std::string closest = ClosestName(name, accepted);
      const std::string hint =
          closest.empty() ? "" : " (did you mean --" + closest + "?)";
      return UsageError((exists ? "flag --" + name + " does not apply to '" +
                                      command.name + "'"
                                : "unknown flag --" + name) +
                            hint,
                        &command);
    }
    if (!has_value) {
      if (info.type == "bool") {
        value = negated ? "false" : "true";
      } else if (i + 1 < argc) {
        value = argv[++i];
      } else {
        return UsageError("flag --" + name + " needs a value", &command);
      }
    }
    std::string why;
    if (!OptionValueParses(name, value, &why) ||
        gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      return UsageError("bad value '" + Printable(value) + "' for --" + name +
                            " (" + OptionTypeNameOf(name, info.type) + ")" +
                            (why.empty() ? "" : ": " + why),
                        &command);
    }
  }
  return kExitOk;
}

}  // namespace

int RequireFlags(const std::string& command,
                 const std::vector<std::string>& names) {
  std::vector<std::string> missing;
  for (const std::string& name : names) {
    std::string value;
    CHECK(gflags::GetCommandLineOption(name.c_str(), &value)) << name;
    if (value.empty()) missing.push_back(name);
  }
  if (missing.empty()) return kExitOk;
  std::string message = command + ": missing required flag";
  if (missing.size() > 1) message += "s";
  for (size_t i = 0; i < missing.size(); ++i)
    message += (i == 0 ? " --" : ", --") + missing[i];
  if (missing.size() == 1) {
    gflags::CommandLineFlagInfo info;
    gflags::GetCommandLineFlagInfo(missing[0].c_str(), &info);
    message += " (" + info.description + ")";
  }
  const std::string hint = "see: radarcal help " + command;
  std::fprintf(stderr, "radarcal: %s\n(%s)\n", message.c_str(), hint.c_str());
  return kExitBadInput;
}

int BadInput(const std::string& message) {
  std::fprintf(stderr, "%s\n", message.c_str());
  return kExitBadInput;
}

int Main(int argc, char** argv) {
  FLAGS_logtostderr = true;  // a command-line tool: no log files in /tmp
  gflags::SetUsageMessage("radarcal <command> [--flags]; see radarcal --help");
  google::InitGoogleLogging(argv[0]);
  for (const Command& c : Commands()) {
    for (const std::string& flag : c.flags) {
      gflags::CommandLineFlagInfo info;
      CHECK(gflags::GetCommandLineFlagInfo(flag.c_str(), &info))
          << "command " << c.name << " lists undefined flag " << flag;
    }
  }
  if (argc < 2) {
    std::fprintf(stderr, "radarcal: missing command\n\n");
    PrintUsage(stderr);
    return kExitBadInput;
  }
  const std::string first = argv[1];
  if (first == "--help" || first == "-h" || first == "-help" ||
      first == "help") {
    if (first == "help" && argc > 2) {
      const Command* command = FindCommand(argv[2]);
      if (command == nullptr) {
        return UsageError("unknown command '" + std::string(argv[2]) + "'",
                          nullptr);
      }
      PrintCommandHelp(*command);
      return kExitOk;
    }
    PrintUsage(stdout);
    return kExitOk;
  }
  const Command* command = FindCommand(first);
  if (command == nullptr) {
    // The reason first: it is the line a script or a test reads.
    std::fprintf(stderr, "radarcal: unknown command '%s'\n\n", first.c_str());
    PrintUsage(stderr);
    return kExitBadInput;
  }
  if (const int status = SetFlags(*command, argc, argv); status != kExitOk)
    return status;
  // The boundary: nothing a command throws (out of memory included) may end
  // the process without a message; the unwinding removes any output folder a
  // command had not committed.
  try {
    return command->run();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "radarcal: %s: out of memory (the input is too large for "
                 "this machine's memory)\n",
                 command->name);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radarcal: %s: internal error: %s\n", command->name,
                 e.what());
  }
  return kExitEstimationFailed;
}

}  // namespace radarcal::cli
