// A strict reader for the plain CSV radarcal uses: one header line,
// comma-separated fields without quoting, '#' comment lines, blank lines
// ignored, CRLF line ends and a UTF-8 byte-order mark accepted. Every row keeps
// its 1-based file line for messages. CsvReader streams a file row by row (its
// memory does not grow with the file); ReadCsv keeps the whole table.
#ifndef RADARCAL_IO_CSV_H_
#define RADARCAL_IO_CSV_H_

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "radarcal/core/limits.h"

namespace radarcal {

// Streams the rows of a CSV file. The header is checked on Open: it must be
// the first line that is neither blank nor a comment, not start with a number,
// and name every column once. Each row must have as many fields as the header.
// Fields are trimmed of surrounding spaces and valid until the next call of
// Next().
class CsvReader {
 public:
  CsvReader() = default;
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;
  ~CsvReader();

  // Opens `path` (a regular file or a pipe of at most max_bytes) and reads the
  // header. Fails with "path:line: reason".
  bool Open(const std::string& path, std::string* error,
            std::size_t max_bytes = limits::kMaxCsvBytes);
  // Open on a text in memory, which must outlive the reader; `name` stands
  // for the path in messages.
  bool OpenText(std::string_view text, const std::string& name,
                std::string* error,
                std::size_t max_bytes = limits::kMaxCsvBytes);

  const std::vector<std::string>& header() const { return header_; }
  int header_line() const { return header_line_; }
  // Index of the named column, or -1.
  int Column(const std::string& name) const;

  // The next row; false at the end of the file or on an error (then *error is
  // set; at a clean end it is left empty).
  bool Next(std::vector<std::string_view>* fields, int* line,
            std::string* error);

 private:
  // Reads and checks the header line.
  bool ReadHeader(std::string* error);
  // Up to `size` more bytes of the input into `destination`; false on a read
  // error.
  bool ReadChunk(char* destination, std::size_t size, std::size_t* got);
  // The next line that is neither blank nor a comment, without its line end.
  bool NextLine(std::string_view* text, std::string* error);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::string_view text_;  // the input of OpenText, not yet read
  std::size_t max_bytes_ = 0;
  std::size_t bytes_read_ = 0;
  std::string buffer_;        // read but not yet consumed
  std::size_t consumed_ = 0;  // of buffer_
  bool end_of_file_ = false;
  int line_number_ = 0;
  std::vector<std::string> header_;
  int header_line_ = 0;
};

struct CsvRow {
  int line = 0;  // 1-based line in the file
  std::vector<std::string> fields;
};

struct CsvTable {
  int header_line = 0;
  std::vector<std::string> header;
  std::vector<CsvRow> rows;

  // Index of the named column, or -1.
  int Column(const std::string& name) const;
};

// Reads all of `path` with CsvReader's rules. Also fails on a missing or empty
// file.
bool ReadCsv(const std::string& path, CsvTable* table, std::string* error);
// ReadCsv on a text in memory; `name` stands for the path in messages.
bool ParseCsv(std::string_view text, const std::string& name, CsvTable* table,
              std::string* error);

// Parses a finite decimal number, the whole field. Rejects "", "nan", "inf",
// "1.5x", hexadecimal and numbers that overflow a double.
bool ParseFiniteDouble(std::string_view field, double* value);

}  // namespace radarcal

#endif  // RADARCAL_IO_CSV_H_
