// Output folders that leave nothing behind unless committed.
#include "output_folder.h"

#include <filesystem>
#include <system_error>

#include "radarcal/io/file_util.h"

namespace radarcal::cli {

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  for (const std::string& file : written_) std::filesystem::remove(file, ec);
  if (created_) std::filesystem::remove(path_, ec);  // only when empty
}

bool OutputFolder::CheckUsable(std::string* error) const {
  std::error_code ec;
  if (std::filesystem::exists(path_, ec) &&
      !std::filesystem::is_directory(path_, ec)) {
    *error = path_ + ": exists and is not a directory";
    return false;
  }
  return true;
}

bool OutputFolder::Write(const std::string& name, const std::string& content,
                         std::string* error) {
  std::error_code ec;
  if (!created_ && !std::filesystem::exists(path_, ec)) {
    if (!EnsureDirectory(path_, error)) return false;
    created_ = true;
  }
  if (!EnsureDirectory(path_, error)) return false;
  const std::string file = JoinPath(path_, name);
  const bool existed = std::filesystem::exists(file, ec);
  if (!WriteFileAtomically(file, content, error)) return false;
  // A file that was there before is replaced, not removed, on failure.
  if (!existed) written_.push_back(file);
  return true;
}

}  // namespace radarcal::cli
