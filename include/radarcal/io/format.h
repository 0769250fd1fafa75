// Number formatting for every file radarcal writes: fixed decimals, no
// negative zero, and independent of the process locale (a host program that
// sets LC_NUMERIC to a comma locale still gets "0.25").
#ifndef RADARCAL_IO_FORMAT_H_
#define RADARCAL_IO_FORMAT_H_

#include <string>
#include <vector>

namespace radarcal {

// `value` with `decimals` digits after the point ("%.*f" in the C locale);
// "-0.000" prints as "0.000". NaN and infinities print as "nan", "inf".
std::string FormatFixed(double value, int decimals);

// FormatFixed, or an empty CSV cell for a value that is not finite (not
// measured, not estimated).
std::string FormatCell(double value, int decimals);

// One CSV line built field by field (no quoting: radarcal's CSV inputs have
// none; only free text in an output table is quoted, by Quoted).
class CsvLine {
 public:
  CsvLine& Text(const std::string& text);
  // A free-text cell of an output table ("harmonic,range"): in double quotes,
  // inner quotes doubled (RFC 4180), when it holds a comma, quote or newline.
  CsvLine& Quoted(const std::string& text);
  CsvLine& Fixed(double value, int decimals);  // FormatFixed
  CsvLine& Cell(double value, int decimals);   // FormatCell: "" for NaN
  CsvLine& Integer(long long value);
  CsvLine& Flag(bool value);  // "1" / "0"
  // Appends the line and its "\n" to `csv` and starts a new line.
  void AppendTo(std::string* csv);

 private:
  void Separate();
  std::string line_;
  bool empty_ = true;
};

// A header line from its column names.
std::string CsvHeader(const std::vector<std::string>& columns);

}  // namespace radarcal

#endif  // RADARCAL_IO_FORMAT_H_
