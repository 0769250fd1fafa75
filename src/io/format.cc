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

}  // namespace radarcal
