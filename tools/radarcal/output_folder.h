// The output folder of a command. It is created only when the first file is
// written, every file is written atomically, and unless the command commits
// the folder, its destructor removes again what the command wrote (and the
// folder, when it created it): a command that fails, or an exception that
// unwinds through it, leaves nothing partial behind.
#ifndef RADARCAL_TOOLS_OUTPUT_FOLDER_H_
#define RADARCAL_TOOLS_OUTPUT_FOLDER_H_

#include <string>
#include <vector>

namespace radarcal::cli {

class OutputFolder {
 public:
  explicit OutputFolder(std::string path) : path_(std::move(path)) {}
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder();

  // Fails early, before any work, when the path exists and is not a folder.
  bool CheckUsable(std::string* error) const;

  // Writes `name` in the folder (creating it if needed), atomically.
  bool Write(const std::string& name, const std::string& content,
             std::string* error);

  // Keeps everything written.
  void Commit() { committed_ = true; }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool created_ = false;
  bool committed_ = false;
  std::vector<std::string> written_;
};

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_OUTPUT_FOLDER_H_
