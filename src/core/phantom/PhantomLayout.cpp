#include "phantom/PhantomLayout.h"

#include <vector>

namespace hepatica::phantom::layout {

namespace {

Outline exactOutline(double z) {
  const double a = 140.0 + 6.0 * std::sin(z / 110.0 + 0.4);
  const double bAnt = 98.0 + 5.0 * std::sin(z / 80.0 + 1.0);
  return {a, bAnt, 106.0};
}

// The outline is evaluated several times per voxel; a table avoids the sines.
constexpr double kTableStep = 0.5, kTableMin = -4096.0;
constexpr int kTableSize = 16385;

const std::vector<Outline>& table() {
  static const std::vector<Outline> t = [] {
    std::vector<Outline> v(kTableSize);
    for (int i = 0; i < kTableSize; ++i) v[i] = exactOutline(kTableMin + i * kTableStep);
    return v;
  }();
  return t;
}

} // namespace

Outline bodyOutline(double z) {
  const auto& t = table();
  const double u = std::clamp((z - kTableMin) / kTableStep, 0.0, double(kTableSize - 2));
  const int i = int(u);
  const double f = u - i;
  const Outline& a = t[i];
  const Outline& b = t[i + 1];
  return {a.a + f * (b.a - a.a), a.bAnt + f * (b.bAnt - a.bAnt), a.bPost + f * (b.bPost - a.bPost)};
}

} // namespace hepatica::phantom::layout
