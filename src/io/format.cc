// Locale-independent fixed-point formatting.
#include "radarcal/io/format.h"

#include <charconv>
#include <cmath>

namespace radarcal {

std::string FormatFixed(double value, int decimals) {
  char buffer[400];  // 1e308 in fixed notation, plus up to 60 decimals
  const auto [end, status] =
      std::to_chars(buffer, buffer + sizeof(buffer), value,
                    std::chars_format::fixed, decimals);
  if (status != std::errc()) return std::isfinite(value) ? "?" : "nan";
  std::string text(buffer, end);
  // "-0.000" reads as a sign error; print it as zero.
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) {
    text.erase(0, 1);
  }
  return text;
}

std::string FormatCell(double value, int decimals) {
  return std::isfinite(value) ? FormatFixed(value, decimals) : std::string();
}

void CsvLine::Separate() {
  if (!empty_) line_ += ',';
  empty_ = false;
}

CsvLine& CsvLine::Text(const std::string& text) {
  Separate();
  line_ += text;
  return *this;
}

CsvLine& CsvLine::Quoted(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return Text(text);
  std::string quoted = "\"";
  for (char c : text)
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return Text(quoted + "\"");
}

CsvLine& CsvLine::Fixed(double value, int decimals) {
  return Text(FormatFixed(value, decimals));
}

CsvLine& CsvLine::Cell(double value, int decimals) {
  return Text(FormatCell(value, decimals));
}

CsvLine& CsvLine::Integer(long long value) {
  return Text(std::to_string(value));
}

CsvLine& CsvLine::Flag(bool value) { return Text(value ? "1" : "0"); }

void CsvLine::AppendTo(std::string* csv) {
  *csv += line_;
  *csv += '\n';
  line_.clear();
  empty_ = true;
}

std::string CsvHeader(const std::vector<std::string>& columns) {
  CsvLine line;
  for (const std::string& column : columns) line.Text(column);
  std::string csv;
  line.AppendTo(&csv);
  return csv;
}

}  // namespace radarcal
