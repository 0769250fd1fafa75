// Locale-independent number text (std::to_chars / std::from_chars).
#include "radarcal/core/number_text.h"

#include <charconv>
#include <limits>
#include <system_error>

namespace radarcal {
namespace {

// Large enough for 1e308 in fixed notation with up to 60 decimals.
constexpr int kBufferSize = 400;

template <typename... Format>
std::string ToChars(double value, Format... format) {
  char buffer[kBufferSize];
  const auto [end, status] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, format...);
  if (status != std::errc()) return "?";
  return std::string(buffer, end);
}

}  // namespace

std::string ShortestText(double value) { return ToChars(value); }

std::string FixedText(double value, int decimals) {
  return ToChars(value, std::chars_format::fixed, decimals);
}

std::string GeneralText(double value, int digits) {
  return ToChars(value, std::chars_format::general, digits);
}

bool ParseDouble(std::string_view text, double* value) {
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto [stop, status] = std::from_chars(text.data(), end, *value);
  return !text.empty() && status == std::errc() && stop == end;
}

bool ParseInt(std::string_view text, long long* value) {
  const char* end = text.data() + text.size();
  const auto [stop, status] = std::from_chars(text.data(), end, *value);
  return !text.empty() && status == std::errc() && stop == end;
}

double NumberOf(std::string_view text) {
  double value = 0.0;
  return ParseDouble(text, &value) ? value
                                   : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace radarcal
