// What every reader accepts: the plausible range of each numeric input, and the
// sizes of whole inputs. Values beyond them are input errors (exit 2), never
// silent outliers, and every integer that sizes an allocation is derived from
// values inside them. The README's "Input limits" table lists the same numbers.
#ifndef RADARCAL_CORE_LIMITS_H_
#define RADARCAL_CORE_LIMITS_H_

#include <cstddef>

namespace radarcal::limits {

// Timestamps: |time_s| up to 1e10 s admits UNIX seconds (until the year 2286)
// as well as seconds since the start of a log. One log spans at most a year:
// flights days or months apart are fine (each is a trajectory segment of its
// own), but a log that mixes UNIX stamps with relative ones (1.7e9 s apart) is
// refused. A simulated flight lasts at most 7 days.
inline constexpr double kMaxAbsTimeS = 1e10;
inline constexpr double kMaxLogSpanS = 366.0 * 24.0 * 3600.0;
inline constexpr double kMaxFlightS = 7.0 * 24.0 * 3600.0;

// Geometry (ENU metres about the network origin).
inline constexpr double kMaxRangeM = 1e6;  // a reported slant range, 1,000 km
inline constexpr double kMaxHorizontalM = 1e6;  // |east|, |north|
inline constexpr double kMaxAbsHeightM = 2e4;   // |up|, heights, 20 km

// Noise sigmas a network or a problem may state.
inline constexpr double kMaxRangeSigmaM = 1e3;
inline constexpr double kMaxAngleSigmaDeg = 45.0;

// A simulated flight: speeds and the number of scans it may draw.
inline constexpr double kMaxSpeedMps = 1e3;
inline constexpr double kMaxSimulatedScans = 5e7;

// Whole inputs. JSON documents are small; a measurements table of 1 GiB holds
// some 25 million rows. Nesting deeper than this is refused before any value
// is built or printed (a message never recurses into a value).
inline constexpr std::size_t kMaxJsonBytes = 64u << 20;
inline constexpr std::size_t kMaxCsvBytes = 1u << 30;
inline constexpr int kMaxJsonDepth = 64;

// The batch trajectory: at most this many knots in all (10 million knots is
// ~115 days of data at one knot per second; knots exist only where there is
// data, so a year's span with gaps costs nothing).
inline constexpr long kMaxKnots = 10'000'000;

}  // namespace radarcal::limits

#endif  // RADARCAL_CORE_LIMITS_H_
