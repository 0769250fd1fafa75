// Whole-file reads, atomic writes (temporary file + rename) and directory
// creation.
#include "radarcal/io/file_util.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace radarcal {

std::string InputError(const std::string& path, int line,
                       const std::string& reason) {
  return path + ":" + std::to_string(line) + ": " + reason;
}

std::string TooLargeError(const std::string& path, std::size_t max_bytes) {
  return InputError(path, 0,
                    "larger than the " + std::to_string(max_bytes >> 20) +
                        " MiB this input may have");
}

bool OpenInputFile(const std::string& path, std::size_t max_bytes,
                   std::FILE** file, std::string* error) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) {
    *error = InputError(path, 0,
                        std::string("cannot open: ") + std::strerror(errno));
    return false;
  }
  if (S_ISDIR(info.st_mode)) {
    *error = InputError(path, 0, "is a directory, not a file");
    return false;
  }
  if (!S_ISREG(info.st_mode) && !S_ISFIFO(info.st_mode)) {
    *error = InputError(path, 0,
                        "is not a regular file or a pipe (a device or a "
                        "socket); give a file");
    return false;
  }
  if (S_ISREG(info.st_mode) &&
      static_cast<std::uintmax_t>(info.st_size) > max_bytes) {
    *error = TooLargeError(path, max_bytes);
    return false;
  }
  *file = std::fopen(path.c_str(), "rb");
  if (*file == nullptr) {
    *error = InputError(path, 0,
                        std::string("cannot open: ") + std::strerror(errno));
    return false;
  }
  return true;
}

bool ReadFileToString(const std::string& path, std::string* content,
                      std::string* error, std::size_t max_bytes) {
  std::FILE* file = nullptr;
  if (!OpenInputFile(path, max_bytes, &file, error)) return false;
  content->clear();
  // Read in chunks: a pipe has no size, and its length is checked as it grows.
  char buffer[1 << 16];
  bool ok = true;
  while (true) {
    const std::size_t got = std::fread(buffer, 1, sizeof(buffer), file);
    if (content->size() + got > max_bytes) {
      *error = TooLargeError(path, max_bytes);
      ok = false;
      break;
    }
    content->append(buffer, got);
    if (got < sizeof(buffer)) {
      if (std::ferror(file)) {
        *error = InputError(path, 0, "read error");
        ok = false;
      }
      break;
    }
  }
  std::fclose(file);
  if (!ok) content->clear();
  return ok;
}

std::string Printable(const std::string& text, std::size_t max_chars) {
  std::string out;
  std::size_t kept = 0;
  for (unsigned char c : text) {
    if (kept == max_chars) return out + "...";
    ++kept;
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

bool WriteFileAtomically(const std::string& path, const std::string& content,
                         std::string* error) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) {
    *error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  const bool written =
      std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) {
    *error = path + ": write failed: " + std::strerror(errno);
    std::remove(temporary.c_str());
    return false;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    *error = path + ": cannot rename into place: " + std::strerror(errno);
    std::remove(temporary.c_str());
    return false;
  }
  return true;
}

bool EnsureDirectory(const std::string& path, std::string* error) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (!std::filesystem::is_directory(path, ec)) {
      *error = path + ": exists and is not a directory";
      return false;
    }
    return true;
  }
  if (!std::filesystem::create_directories(path, ec)) {
    *error = path + ": cannot create directory: " + ec.message();
    return false;
  }
  return true;
}

std::string JoinPath(const std::string& directory, const std::string& name) {
  if (directory.empty()) return name;
  if (directory.back() == '/') return directory + name;
  return directory + "/" + name;
}

}  // namespace radarcal
