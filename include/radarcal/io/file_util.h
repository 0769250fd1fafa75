// File helpers shared by every reader and writer: one error format, atomic
// writes. Errors read "path:line: reason"; line 0 means the whole file
// (DESIGN.md, io).
#ifndef RADARCAL_IO_FILE_UTIL_H_
#define RADARCAL_IO_FILE_UTIL_H_

#include <string>

namespace radarcal {

// "path:line: reason".
std::string InputError(const std::string& path, int line,
                       const std::string& reason);

// Reads a whole file. Fails with "path:0: ..." when it is missing or
// unreadable.
bool ReadFileToString(const std::string& path, std::string* content,
                      std::string* error);

// Writes `content` to a temporary file beside `path` and renames it over
// `path`, so a reader never sees a half-written file and a failed write leaves
// nothing behind.
bool WriteFileAtomically(const std::string& path, const std::string& content,
                         std::string* error);

// Creates the directory and its parents when missing; fails if `path` is a
// file.
bool EnsureDirectory(const std::string& path, std::string* error);

// `directory`/`name`.
std::string JoinPath(const std::string& directory, const std::string& name);

}  // namespace radarcal

#endif  // RADARCAL_IO_FILE_UTIL_H_
