// Locale-independent fixed-point formatting.
#include "radarcal/io/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace radarcal {
namespace {

constexpr int kMaxExactDecimals = 19;  // 10^19 < 2^64
// 10^0 .. 10^kMaxExactDecimals.
struct PowersOfTen {
  uint64_t value[kMaxExactDecimals + 1] = {};
  constexpr PowersOfTen() {
    value[0] = 1;
    for (int i = 1; i <= kMaxExactDecimals; ++i) value[i] = 10 * value[i - 1];
  }
};
constexpr PowersOfTen kPow10;

// |value| 10^decimals rounded to an integer as std::to_chars's fixed notation
// rounds: the exact binary value, ties to even. The double is m 2^-shift with
// an integer m below 2^53 (its bits), so the scaled value is the exact fraction
// m 10^decimals / 2^shift (a product below 2^117). False where the result is
// not below 2^63 or `decimals` is out of range: to_chars then.
bool ScaledMagnitude(double value, int decimals, uint64_t* scaled) {
  if (decimals < 0 || decimals > kMaxExactDecimals) return false;
  uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  uint64_t m = bits & ((uint64_t{1} << 52) - 1);
  if (biased != 0) m |= uint64_t{1} << 52;  // else subnormal (or zero)
  const int shift = 1075 - std::max(biased, 1);
  using Wide = unsigned __int128;
  const Wide p = static_cast<Wide>(m) * kPow10.value[decimals];
  Wide q = 0;
  if (shift <= 0) {
    if (shift < -63 || (p >> (63 + shift)) != 0) return false;
    q = p << -shift;
  } else if (shift < 118) {  // else p < 2^117 <= half of 2^shift: 0
    q = p >> shift;
    const Wide rest = p & ((Wide{1} << shift) - 1);
    const Wide half = Wide{1} << (shift - 1);
    if (rest > half || (rest == half && (q & 1) != 0)) ++q;
  }
  if (q >> 63 != 0) return false;
  *scaled = static_cast<uint64_t>(q);
  return true;
}

// FormatFixed's text into `out` (400 chars: 1e308 in fixed notation plus up
// to 60 decimals); returns its end.
char* WriteFixed(double value, int decimals, char* out) {
  uint64_t q = 0;
  if (std::isfinite(value) && ScaledMagnitude(value, decimals, &q)) {
    // "-0.000" reads as a sign error: a value that rounds to zero prints as
    // zero.
    if (std::signbit(value) && q != 0) *out++ = '-';
    char digits[24];  // least significant first
    int n = 0;
    for (; q >= 100; q /= 100, n += 2) {
      const int pair = static_cast<int>(q % 100);
      digits[n] = static_cast<char>('0' + pair % 10);
      digits[n + 1] = static_cast<char>('0' + pair / 10);
    }
    do {
      digits[n++] = static_cast<char>('0' + q % 10);
      q /= 10;
    } while (q != 0);
    while (n < decimals + 1) digits[n++] = '0';
    for (int i = n - 1; i >= decimals; --i) *out++ = digits[i];
    if (decimals > 0) {
      *out++ = '.';
      for (int i = decimals - 1; i >= 0; --i) *out++ = digits[i];
    }
    return out;
  }
  char* const start = out;
  const auto [end, status] =
      std::to_chars(out, out + 400, value, std::chars_format::fixed, decimals);
  if (status != std::errc()) {
    const char* text = std::isfinite(value) ? "?" : "nan";
    while (*text != 0) *out++ = *text++;
    return out;
  }
  if (*start == '-' &&
      std::string_view(start, end - start).find_first_not_of("-0.") ==
          std::string_view::npos) {
    std::copy(start + 1, end, start);  // a large -0.000...
    return end - 1;
  }
  return end;
}

}  // namespace

std::string FormatFixed(double value, int decimals) {
  char buffer[400];
  return std::string(buffer, WriteFixed(value, decimals, buffer));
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
  Separate();
  char buffer[400];
  line_.append(buffer, WriteFixed(value, decimals, buffer));
  return *this;
}

CsvLine& CsvLine::Cell(double value, int decimals) {
  if (!std::isfinite(value)) return Text(std::string());
  return Fixed(value, decimals);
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
