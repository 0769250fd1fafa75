// Number formatting for every file radarcal writes: fixed decimals, no
// negative zero, and independent of the process locale (a host program that
// sets LC_NUMERIC to a comma locale still gets "0.25").
#ifndef RADARCAL_IO_FORMAT_H_
#define RADARCAL_IO_FORMAT_H_

#include <string>

namespace radarcal {

// `value` with `decimals` digits after the point ("%.*f" in the C locale);
// "-0.000" prints as "0.000". NaN and infinities print as "nan", "inf".
std::string FormatFixed(double value, int decimals);

// FormatFixed, or an empty CSV cell for a value that is not finite (not
// measured, not estimated).
std::string FormatCell(double value, int decimals);

}  // namespace radarcal

#endif  // RADARCAL_IO_FORMAT_H_
