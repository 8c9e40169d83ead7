#pragma once
// Five-number summary of a distribution for a box plot.
#include <vector>

namespace hepatica::plot {

struct BoxStatistics {
  int count = 0;     // finite values
  int nonFinite = 0; // inf / NaN values left out
  double min = 0, q1 = 0, median = 0, q3 = 0, max = 0;
  double whiskerLow = 0, whiskerHigh = 0; // most extreme values within 1.5 IQR of the box
  double mean = 0;
};

/// Quartiles by linear interpolation between order statistics (Hyndman & Fan
/// type 7, as R and NumPy default). No finite value: count 0, the rest 0.
BoxStatistics boxStatistics(const std::vector<double>& values);

} // namespace hepatica::plot
