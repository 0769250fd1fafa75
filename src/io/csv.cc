// Streaming CSV reading with file-line bookkeeping.
#include "radarcal/io/csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>

#include "radarcal/io/file_util.h"

namespace radarcal {
namespace {

// A line longer than this is not a measurement row (a binary file, or a
// file whose line ends were lost).
constexpr std::size_t kMaxLineBytes = 1u << 20;
constexpr std::size_t kChunkBytes = 1u << 16;

std::string_view Trim(std::string_view s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  const size_t end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

void SplitFields(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields->push_back(Trim(line.substr(
        start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

}  // namespace

CsvReader::~CsvReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool CsvReader::Open(const std::string& path, std::string* error,
                     std::size_t max_bytes) {
  path_ = path;
  max_bytes_ = max_bytes;
  if (!OpenInputFile(path, max_bytes, &file_, error)) return false;
  return ReadHeader(error);
}

bool CsvReader::OpenText(std::string_view text, const std::string& name,
                         std::string* error, std::size_t max_bytes) {
  path_ = name;
  max_bytes_ = max_bytes;
  text_ = text;
  return ReadHeader(error);
}

bool CsvReader::ReadHeader(std::string* error) {
  const std::string& path = path_;
  std::string_view text;
  if (!NextLine(&text, error)) {
    if (error->empty())
      *error = InputError(path, 0, "empty file: no header and no rows");
    return false;
  }
  std::vector<std::string_view> fields;
  SplitFields(text, &fields);
  double number;
  if (ParseFiniteDouble(fields[0], &number)) {
    *error = InputError(path, line_number_,
                        "no header line: the first line must name the columns "
                        "(e.g. time_s,radar_id,range_m,azimuth_deg)");
    return false;
  }
  std::set<std::string_view> seen;
  for (std::string_view name : fields) {
    if (name.empty()) {
      *error = InputError(path, line_number_, "empty column name in header");
      return false;
    }
    if (!seen.insert(name).second) {
      *error =
          InputError(path, line_number_,
                     "duplicate column '" + Printable(std::string(name)) + "'");
      return false;
    }
  }
  header_.assign(fields.begin(), fields.end());
  header_line_ = line_number_;
  return true;
}

int CsvReader::Column(const std::string& name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  return it == header_.end() ? -1 : static_cast<int>(it - header_.begin());
}

bool CsvReader::ReadChunk(char* destination, std::size_t size,
                          std::size_t* got) {
  if (file_ == nullptr) {
    *got = std::min(size, text_.size());
    std::copy_n(text_.data(), *got, destination);
    text_.remove_prefix(*got);
    return true;
  }
  *got = std::fread(destination, 1, size, file_);
  return *got == size || !std::ferror(file_);
}

bool CsvReader::NextLine(std::string_view* text, std::string* error) {
  error->clear();
  while (true) {
    size_t end = buffer_.find('\n', consumed_);
    while (end == std::string::npos && !end_of_file_) {
      // Keep the unconsumed tail, then read another chunk behind it.
      buffer_.erase(0, consumed_);
      consumed_ = 0;
      if (buffer_.size() > kMaxLineBytes) {
        *error = InputError(path_, line_number_ + 1,
                            "line longer than 1 MiB (is this a CSV file?)");
        return false;
      }
      const size_t old_size = buffer_.size();
      buffer_.resize(old_size + kChunkBytes);
      size_t got = 0;
      if (!ReadChunk(buffer_.data() + old_size, kChunkBytes, &got)) {
        *error = InputError(path_, 0, "read error");
        return false;
      }
      buffer_.resize(old_size + got);
      if (got < kChunkBytes) end_of_file_ = true;
      if (bytes_read_ == 0 && buffer_.compare(0, 3, "\xEF\xBB\xBF") == 0)
        buffer_.erase(0, 3);  // a UTF-8 byte-order mark
      bytes_read_ += got;
      if (bytes_read_ > max_bytes_) {
        *error = TooLargeError(path_, max_bytes_);
        return false;
      }
      end = buffer_.find('\n', old_size);
    }
    if (consumed_ >= buffer_.size()) return false;  // the clean end
    if (end == std::string::npos) end = buffer_.size();
    std::string_view line(buffer_.data() + consumed_, end - consumed_);
    consumed_ = end + 1;
    ++line_number_;
    if (line.size() > kMaxLineBytes) {
      *error = InputError(path_, line_number_,
                          "line longer than 1 MiB (is this a CSV file?)");
      return false;
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (line.find('"') != std::string_view::npos) {
      *error =
          InputError(path_, line_number_, "quoted fields are not supported");
      return false;
    }
    *text = line;
    return true;
  }
}

bool CsvReader::Next(std::vector<std::string_view>* fields, int* line,
                     std::string* error) {
  std::string_view text;
  if (!NextLine(&text, error)) return false;
  SplitFields(text, fields);
  *line = line_number_;
  if (fields->size() != header_.size()) {
    *error = InputError(
        path_, line_number_,
        (fields->size() < header_.size() ? "too few" : "too many") +
            std::string(" fields: ") + std::to_string(fields->size()) +
            ", the header has " + std::to_string(header_.size()));
    return false;
  }
  return true;
}

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool ParseFiniteDouble(std::string_view field, double* value) {
  if (field.empty()) return false;
  // from_chars is locale-independent; it also reads "inf", "nan" and (with
  // another format) hexadecimal, which a plain decimal never starts with.
  const char first = field[0];
  if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '-' ||
        first == '+' || first == '.')) {
    return false;
  }
  if (first == '+') {
    field.remove_prefix(1);
    if (field.empty() || field[0] == '-' || field[0] == '+') return false;
  }
  if (field.find_first_of("xXnNiI") != std::string_view::npos) return false;
  double parsed = 0.0;
  const auto [end, status] =
      std::from_chars(field.data(), field.data() + field.size(), parsed,
                      std::chars_format::general);
  if (status != std::errc() || end != field.data() + field.size() ||
      !std::isfinite(parsed)) {
    return false;
  }
  *value = parsed;
  return true;
}

namespace {

// Every row of an opened reader.
bool ReadAllRows(CsvReader* reader, CsvTable* table, std::string* error) {
  table->header = reader->header();
  table->header_line = reader->header_line();
  std::vector<std::string_view> fields;
  int line = 0;
  while (reader->Next(&fields, &line, error)) {
    table->rows.push_back(
        CsvRow{line, std::vector<std::string>(fields.begin(), fields.end())});
  }
  return error->empty();
}

}  // namespace

bool ReadCsv(const std::string& path, CsvTable* table, std::string* error) {
  *table = CsvTable();
  CsvReader reader;
  return reader.Open(path, error) && ReadAllRows(&reader, table, error);
}

bool ParseCsv(std::string_view text, const std::string& name, CsvTable* table,
              std::string* error) {
  *table = CsvTable();
  CsvReader reader;
  return reader.OpenText(text, name, error) &&
         ReadAllRows(&reader, table, error);
}

}  // namespace radarcal
