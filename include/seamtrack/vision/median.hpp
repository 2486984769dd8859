// The median of a few samples, reordering them (no allocation). For the vision sources.
#pragma once

#include <algorithm>
#include <limits>

namespace seamtrack::vision {

// The upper median for an even count; NaN for none.
inline double median_in_place(double* x, int n) noexcept {
  if (n <= 0) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(x, x + n / 2, x + n);
  return x[n / 2];
}

}  // namespace seamtrack::vision
