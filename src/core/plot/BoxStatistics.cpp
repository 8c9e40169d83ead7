#include "plot/BoxStatistics.h"

#include <algorithm>
#include <cmath>

namespace hepatica::plot {

namespace {

double quantile(const std::vector<double>& sorted, double p) {
  const double h = (double(sorted.size()) - 1) * p;
  const size_t lo = size_t(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - double(lo)) * (sorted[hi] - sorted[lo]);
}

} // namespace

BoxStatistics boxStatistics(const std::vector<double>& values) {
  BoxStatistics s;
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
    else ++s.nonFinite;
  }
  s.count = int(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.q1 = quantile(v, 0.25);
  s.median = quantile(v, 0.5);
  s.q3 = quantile(v, 0.75);
  const double reach = 1.5 * (s.q3 - s.q1);
  s.whiskerLow = *std::lower_bound(v.begin(), v.end(), s.q1 - reach);
  s.whiskerHigh = *(std::upper_bound(v.begin(), v.end(), s.q3 + reach) - 1);
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  return s;
}

} // namespace hepatica::plot
