// UTC instants as integer nanoseconds since 1970-01-01T00:00:00Z (no leap
// seconds, like google.protobuf.Timestamp and POSIX time), and their ISO 8601
// text "YYYY-MM-DDTHH:MM:SS.sssssssssZ".
#ifndef RADARCAL_IO_UTC_TIME_H_
#define RADARCAL_IO_UTC_TIME_H_

#include <cstdint>
#include <string>

namespace radarcal {

inline constexpr std::int64_t kNanosPerSecond = 1000000000;
inline constexpr std::int64_t kSecondsPerDay = 86400;

// Parses "YYYY-MM-DDTHH:MM:SS[.fraction]Z" (years 1970..9999, up to 9
// fraction digits). False on anything else.
bool ParseUtc(const std::string& text, std::int64_t* unix_ns);

// "YYYY-MM-DDTHH:MM:SS.sssssssssZ" (always 9 fraction digits).
std::string FormatUtc(std::int64_t unix_ns);

// "HH:MM:SS.sssssssss" of a time of day in nanoseconds, [0, 24 h).
std::string FormatTimeOfDay(std::int64_t nanos_of_day);

}  // namespace radarcal

#endif  // RADARCAL_IO_UTC_TIME_H_
