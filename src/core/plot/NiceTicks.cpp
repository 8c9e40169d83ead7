#include "plot/NiceTicks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hepatica::plot {

namespace {

/// 1, 2, 5 or 10 times a power of ten nearest to x.
double niceNumber(double x) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  const double nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  return nice * std::pow(10.0, exponent);
}

int decimalsFor(double step) { return std::max(0, int(-std::floor(std::log10(step) + 1e-9))); }

void requireFinite(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("axis range must be finite (got " + std::to_string(lo) + " .. " +
                                std::to_string(hi) + ")");
}

/// Ticks k * step inside [from, to] (with a relative slack against rounding).
std::vector<double> multiplesIn(double from, double to, double step) {
  std::vector<double> values;
  const double slack = step * 1e-9;
  for (double k = std::ceil((from - slack) / step); k * step <= to + slack; k += 1) {
    const double v = k * step;
    values.push_back(std::abs(v) < slack ? 0.0 : v);
  }
  return values;
}

} // namespace

Ticks niceTicks(double lo, double hi, int target) {
  requireFinite(lo, hi);
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double half = lo == 0 ? 0.5 : std::abs(lo) * 0.5;
    lo -= half;
    hi += half;
  }
  target = std::max(target, 2);
  Ticks t;
  // Heckbert rounds the range to a nice number first; rounding the step
  // directly keeps the count nearer the target (-30..30 in 7 ticks: 10, not 20).
  t.step = niceNumber((hi - lo) / (target - 1));
  t.lo = std::floor(lo / t.step + 1e-9) * t.step;
  t.hi = std::ceil(hi / t.step - 1e-9) * t.step;
  t.values = multiplesIn(t.lo, t.hi, t.step);
  t.decimals = decimalsFor(t.step);
  return t;
}

Ticks niceTicksWithin(double lo, double hi, int target) {
  requireFinite(lo, hi);
  if (lo > hi) std::swap(lo, hi);
  if (hi == lo) return niceTicks(lo, hi, target);
  Ticks t = niceTicks(lo, hi, target);
  t.lo = lo;
  t.hi = hi;
  t.values = multiplesIn(lo, hi, t.step);
  return t;
}

std::string formatTick(double value, int decimals) {
  char buf[64];
  if (decimals > 6) {
    if (value == 0) return "0";
    // "0.000000000002" cannot be read at a glance; "2e-12" can. Keep the
    // significant digits that tell neighbouring ticks apart.
    const int digits = std::clamp(decimals + int(std::floor(std::log10(std::abs(value)))) + 1, 1, 6);
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

} // namespace hepatica::plot
