#pragma once
/// Statistics the analyses share.

#include <algorithm>
#include <cmath>
#include <vector>

namespace otaform::analysis {

/// The median of `v`, for an even count the upper of the two middle values; NaN when empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace otaform::analysis
