// Numbers to text and back, independent of the process locale: a host program
// that sets LC_NUMERIC (setlocale) or std::locale::global to a comma locale
// still gets "0.25" from radarcal and has "0.25" read as a quarter. Built on
// std::to_chars / std::from_chars, which never consult a locale.
#ifndef RADARCAL_CORE_NUMBER_TEXT_H_
#define RADARCAL_CORE_NUMBER_TEXT_H_

#include <locale>
#include <sstream>
#include <string>
#include <string_view>

namespace radarcal {

// Shortest text that reads back as exactly `value` ("0.1", "1e-07", "nan").
std::string ShortestText(double value);

// `value` with `decimals` digits after the point: "%.*f" of the C locale.
std::string FixedText(double value, int decimals);

// `value` with `digits` significant digits: "%.*g" of the C locale.
std::string GeneralText(double value, int digits);

// All of `text` as a number ("1.5", "-2e3", "inf", "nan"); false when it is
// empty, malformed or followed by anything.
bool ParseDouble(std::string_view text, double* value);
bool ParseInt(std::string_view text, long long* value);
// ParseDouble's number, or NaN when `text` is not one.
double NumberOf(std::string_view text);

// An output string stream in the classic locale, whatever the global C++
// locale is (a plain std::ostringstream takes std::locale()'s separators).
class ClassicOStringStream : public std::ostringstream {
 public:
  ClassicOStringStream() { imbue(std::locale::classic()); }
};

}  // namespace radarcal

#endif  // RADARCAL_CORE_NUMBER_TEXT_H_
