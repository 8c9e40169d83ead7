#pragma once
// Axis ticks at 1, 2 or 5 times a power of ten (Heckbert, "Nice numbers for
// graph labels", Graphics Gems 1990), covering a data range.
#include <string>
#include <vector>

namespace hepatica::plot {

struct Ticks {
  double lo = 0, hi = 1; // the axis range: the data range widened to whole steps
  double step = 0.2;
  std::vector<double> values; // lo, lo + step, ..., hi
  int decimals = 1;           // digits after the point that tell the ticks apart
};

/// About `target` ticks (at least 2) spanning [lo, hi]; lo == hi widens to a
/// unit range around the value; non-finite bounds throw std::invalid_argument.
Ticks niceTicks(double lo, double hi, int target = 5);

/// Ticks over exactly [lo, hi] (a range fixed by the caller): nice steps, the
/// first and last tick inside the range.
Ticks niceTicksWithin(double lo, double hi, int target = 5);

/// A tick value with `decimals` digits ("-0" printed as "0"); below 1e-6 steps
/// (decimals > 6) in scientific notation ("2e-12").
std::string formatTick(double value, int decimals);

} // namespace hepatica::plot
