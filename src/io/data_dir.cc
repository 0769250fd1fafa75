// The data folder: given, from the environment, or beside the binary's prefix.
#include "radarcal/io/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace radarcal {
namespace {

namespace fs = std::filesystem;

bool HoldsData(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "problems", ec) &&
         fs::is_directory(dir / "data", ec);
}

bool UseIfData(const std::string& dir, const std::string& source,
               std::string* out, std::string* why) {
  if (HoldsData(dir)) {
    *out = dir;
    return true;
  }
  *why = source + " " + dir +
         ": not a radarcal data folder (it needs problems/ and data/)";
  return false;
}

}  // namespace

bool FindDataDir(const std::string& explicit_dir,
                 const std::string& binary_path,
                 const std::vector<std::string>& beside_binary,
                 std::string* dir, std::string* why) {
  if (!explicit_dir.empty()) {
    return UseIfData(explicit_dir, "--data_dir", dir, why);
  }
  const char* env = std::getenv(kDataDirEnvironment);
  if (env != nullptr && *env != '\0') {
    return UseIfData(env, kDataDirEnvironment, dir, why);
  }
  std::string tried;
  if (!binary_path.empty()) {
    std::error_code ec;
    fs::path folder = fs::weakly_canonical(binary_path, ec).parent_path();
    if (ec) folder = fs::path(binary_path).parent_path();
    for (const std::string& relative : beside_binary) {
      const fs::path candidate = (folder / relative).lexically_normal();
      if (HoldsData(candidate)) {
        *dir = candidate.string();
        return true;
      }
      tried += (tried.empty() ? "" : ", ") + candidate.string();
    }
  }
  *why = "radarcal's data folder (problems/, data/) not found" +
         (tried.empty() ? std::string() : " (tried " + tried + ")") +
         "; give --data_dir=DIR or set " + kDataDirEnvironment;
  return false;
}

std::string RunningExecutablePath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : self.string();
}

}  // namespace radarcal
