// File helpers shared by every reader and writer: one error format, atomic
// writes. Errors read "path:line: reason"; line 0 means the whole file
// (README, "Architecture").
#ifndef RADARCAL_IO_FILE_UTIL_H_
#define RADARCAL_IO_FILE_UTIL_H_

#include <cstddef>
#include <cstdio>
#include <string>

#include "radarcal/core/limits.h"

namespace radarcal {

// "path:line: reason".
std::string InputError(const std::string& path, int line,
                       const std::string& reason);

// Reads a whole file of at most `max_bytes`. Fails with "path:0: ..." when it
// is missing, unreadable, larger than the limit, or neither a regular file nor
// a pipe (a directory, a device such as /dev/zero, a socket).
bool ReadFileToString(const std::string& path, std::string* content,
                      std::string* error,
                      std::size_t max_bytes = limits::kMaxCsvBytes);

// "path:0: larger than the N MiB this input may have".
std::string TooLargeError(const std::string& path, std::size_t max_bytes);

// Opens an input for reading, with the checks of ReadFileToString (exists,
// regular file or pipe, a regular file within max_bytes). The caller closes
// *file.
bool OpenInputFile(const std::string& path, std::size_t max_bytes,
                   std::FILE** file, std::string* error);

// A user-supplied string made safe for a one-line message: control characters
// escaped (\n, \t, \xNN) and at most `max_chars` characters kept ("..."
// marks a cut).
std::string Printable(const std::string& text, std::size_t max_chars = 64);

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
