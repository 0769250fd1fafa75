// A strict reader for the plain CSV radarcal uses: one header line,
// comma-separated fields without quoting, '#' comment lines, blank lines
// ignored, CRLF line ends and a UTF-8 byte-order mark accepted. Every row keeps
// its 1-based file line for messages.
#ifndef RADARCAL_IO_CSV_H_
#define RADARCAL_IO_CSV_H_

#include <string>
#include <vector>

namespace radarcal {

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

// Reads `path`. Fails on a missing or empty file, a missing header (the first
// line is numeric), duplicate or empty column names, quoted fields, and rows
// whose field count differs from the header's. Fields are trimmed of
// surrounding spaces.
bool ReadCsv(const std::string& path, CsvTable* table, std::string* error);

// Parses a finite decimal number, the whole field. Rejects "", "nan", "inf",
// "1.5x".
bool ParseFiniteDouble(const std::string& field, double* value);

}  // namespace radarcal

#endif  // RADARCAL_IO_CSV_H_
