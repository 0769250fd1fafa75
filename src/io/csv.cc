// Line-oriented CSV reading with file-line bookkeeping.
#include "radarcal/io/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "radarcal/io/file_util.h"

namespace radarcal {
namespace {

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool ParseFiniteDouble(const std::string& field, double* value) {
  if (field.empty()) return false;
  // strtod accepts "nan", "inf" and hex floats; a plain decimal starts with
  // these.
  const char first = field[0];
  if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '-' ||
        first == '+' || first == '.')) {
    return false;
  }
  if (field.find_first_of("xXnN") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || errno == ERANGE ||
      !std::isfinite(parsed)) {
    return false;
  }
  *value = parsed;
  return true;
}

bool ReadCsv(const std::string& path, CsvTable* table, std::string* error) {
  std::string content;
  if (!ReadFileToString(path, &content, error)) return false;
  if (content.compare(0, 3, "\xEF\xBB\xBF") == 0) content.erase(0, 3);

  *table = CsvTable();
  bool have_header = false;
  int line_number = 0;
  size_t start = 0;
  while (start < content.size()) {
    size_t end = content.find('\n', start);
    if (end == std::string::npos) end = content.size();
    std::string line = content.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (line.find('"') != std::string::npos) {
      *error = InputError(path, line_number, "quoted fields are not supported");
      return false;
    }
    std::vector<std::string> fields = SplitFields(line);
    if (!have_header) {
      double number;
      if (ParseFiniteDouble(fields[0], &number)) {
        *error =
            InputError(path, line_number,
                       "no header line: the first line must name the columns "
                       "(e.g. time_s,radar_id,range_m,azimuth_deg)");
        return false;
      }
      std::set<std::string> seen;
      for (const std::string& name : fields) {
        if (name.empty()) {
          *error = InputError(path, line_number, "empty column name in header");
          return false;
        }
        if (!seen.insert(name).second) {
          *error =
              InputError(path, line_number, "duplicate column '" + name + "'");
          return false;
        }
      }
      table->header = std::move(fields);
      table->header_line = line_number;
      have_header = true;
      continue;
    }
    if (fields.size() != table->header.size()) {
      *error = InputError(
          path, line_number,
          (fields.size() < table->header.size() ? "too few" : "too many") +
              std::string(" fields: ") + std::to_string(fields.size()) +
              ", the header has " + std::to_string(table->header.size()));
      return false;
    }
    table->rows.push_back(CsvRow{line_number, std::move(fields)});
  }
  if (!have_header) {
    *error = InputError(path, 0, "empty file: no header and no rows");
    return false;
  }
  return true;
}

}  // namespace radarcal
