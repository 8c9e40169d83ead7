#pragma once
// Summary statistics the benches print (the machine is shared: report medians).
#include <algorithm>
#include <vector>

namespace hepatica::bench {

/// The middle value (the upper one of the two middles for an even count); 0 when empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

} // namespace hepatica::bench
