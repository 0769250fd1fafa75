// The median, one definition for the whole code base.
#ifndef RADARCAL_CORE_MEDIAN_H_
#define RADARCAL_CORE_MEDIAN_H_

#include <vector>

namespace radarcal {

// The median of `values`: the middle one, or the mean of the two middle ones
// for an even count; NaN when empty. Takes a copy (it reorders it).
double Median(std::vector<double> values);

}  // namespace radarcal

#endif  // RADARCAL_CORE_MEDIAN_H_
