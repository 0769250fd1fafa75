// Median by selection, O(n).
#include "radarcal/core/median.h"

#include <algorithm>
#include <limits>

namespace radarcal {

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 *
         (upper + *std::max_element(values.begin(), values.begin() + mid));
}

}  // namespace radarcal
