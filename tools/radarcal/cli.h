// The `radarcal <command> [--flags]` front end: the command table, flag
// validation (unknown or foreign flags are usage errors, exit 2) and help.
#ifndef RADARCAL_TOOLS_CLI_H_
#define RADARCAL_TOOLS_CLI_H_

#include <string>
#include <vector>

namespace radarcal::cli {

// Exit codes, documented in README.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;  // bad input file or usage
inline constexpr int kExitEstimationFailed = 3;

// Help text wraps at this width.
inline constexpr size_t kHelpColumns = 80;

struct Command {
  const char* name;
  const char* summary;             // one line for `radarcal --help`
  const char* usage;               // the flags in a usage line
  std::vector<std::string> flags;  // the flags this command accepts
  int (*run)();                    // runs with the flags already set
};

// Parses argv, runs the command and returns the process exit code.
int Main(int argc, char** argv);

// kExitOk when every flag of `names` is set; else one stderr line naming the
// missing ones ("calibrate: missing required flag --measurements (<help>)")
// and kExitBadInput.
int RequireFlags(const std::string& command,
                 const std::vector<std::string>& names);

// Prints "path: reason" style errors uniformly on stderr and returns
// kExitBadInput.
int BadInput(const std::string& message);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_CLI_H_
