// Civil-date arithmetic (proleptic Gregorian calendar) for UTC instants.
#include "radarcal/io/utc_time.h"

#include <cctype>
#include <cstdio>

namespace radarcal {
namespace {

// Days since 1970-01-01 of a civil date (H. Hinnant's days_from_civil).
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void CivilFromDays(std::int64_t z, std::int64_t* y, unsigned* m, unsigned* d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = doy - (153 * mp + 2) / 5 + 1;
  *m = mp < 10 ? mp + 3 : mp - 9;
  *y = static_cast<std::int64_t>(yoe) + era * 400 + (*m <= 2);
}

bool Digits(const std::string& text, size_t at, size_t count, int* value) {
  if (at + count > text.size()) return false;
  *value = 0;
  for (size_t i = at; i < at + count; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return false;
    *value = *value * 10 + (text[i] - '0');
  }
  return true;
}

}  // namespace

bool ParseUtc(const std::string& text, std::int64_t* unix_ns) {
  int year, month, day, hour, minute, second;
  if (!Digits(text, 0, 4, &year) || text.size() < 20 || text[4] != '-' ||
      !Digits(text, 5, 2, &month) || text[7] != '-' ||
      !Digits(text, 8, 2, &day) || text[10] != 'T' ||
      !Digits(text, 11, 2, &hour) || text[13] != ':' ||
      !Digits(text, 14, 2, &minute) || text[16] != ':' ||
      !Digits(text, 17, 2, &second)) {
    return false;
  }
  static const int kDaysIn[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (year < 1970 || month < 1 || month > 12 || day < 1 ||
      day > kDaysIn[month - 1] || hour > 23 || minute > 59 || second > 59) {
    return false;
  }
  size_t at = 19;
  std::int64_t fraction_ns = 0;
  if (text[at] == '.') {
    ++at;
    std::int64_t scale = kNanosPerSecond;
    const size_t start = at;
    while (at < text.size() &&
           std::isdigit(static_cast<unsigned char>(text[at]))) {
      if (at - start >= 9) return false;
      scale /= 10;
      fraction_ns += (text[at] - '0') * scale;
      ++at;
    }
    if (at == start) return false;
  }
  if (at + 1 != text.size() || text[at] != 'Z') return false;
  const std::int64_t days = DaysFromCivil(year, month, day);
  // Reject 29 February of a common year: it would map onto 1 March.
  std::int64_t y;
  unsigned m, d;
  CivilFromDays(days, &y, &m, &d);
  if (static_cast<int>(m) != month) return false;
  *unix_ns = ((days * 24 + hour) * 60 + minute) * 60 * kNanosPerSecond +
             second * kNanosPerSecond + fraction_ns;
  return true;
}

std::string FormatUtc(std::int64_t unix_ns) {
  std::int64_t seconds = unix_ns / kNanosPerSecond;
  std::int64_t nanos = unix_ns % kNanosPerSecond;
  if (nanos < 0) {
    nanos += kNanosPerSecond;
    --seconds;
  }
  std::int64_t days = seconds / kSecondsPerDay;
  std::int64_t of_day = seconds % kSecondsPerDay;
  if (of_day < 0) {
    of_day += kSecondsPerDay;
    --days;
  }
  std::int64_t y;
  unsigned m, d;
  CivilFromDays(days, &y, &m, &d);
  char buffer[64];
  std::snprintf(
      buffer, sizeof(buffer), "%04lld-%02u-%02uT%02d:%02d:%02d.%09lldZ",
      static_cast<long long>(y), m, d, static_cast<int>(of_day / 3600),
      static_cast<int>(of_day / 60 % 60), static_cast<int>(of_day % 60),
      static_cast<long long>(nanos));
  return buffer;
}

std::string FormatTimeOfDay(std::int64_t nanos_of_day) {
  const std::int64_t seconds = nanos_of_day / kNanosPerSecond;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%02d:%02d:%02d.%09lld",
                static_cast<int>(seconds / 3600),
                static_cast<int>(seconds / 60 % 60),
                static_cast<int>(seconds % 60),
                static_cast<long long>(nanos_of_day % kNanosPerSecond));
  return buffer;
}

}  // namespace radarcal
