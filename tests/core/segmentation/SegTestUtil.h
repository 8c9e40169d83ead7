#pragma once
// Small generated volumes with known answers for the segmentation tests.
#include <cmath>
#include <cstdint>
#include <random>

#include "segmentation/Volume.h"

namespace segtest {

using hepatica::Mask;
using hepatica::Volume;

/// Deterministic Gaussian noise.
inline void addNoise(Volume<float>& v, double sigma, uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, float(sigma));
  for (auto& x : v.data) x += n(rng);
}

/// A volume with value `inside` where pred(x,y,z) and `outside` elsewhere.
template <class Pred>
Volume<float> twoRegion(int nx, int ny, int nz, float inside, float outside, Pred pred,
                        std::array<double, 3> sp = {1, 1, 1}) {
  Volume<float> v(nx, ny, nz, sp);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) v.at(x, y, z) = pred(x, y, z) ? inside : outside;
  return v;
}

template <class Pred>
Mask maskOf(int nx, int ny, int nz, Pred pred, std::array<double, 3> sp = {1, 1, 1}) {
  Mask m(nx, ny, nz, sp, 0);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) m.at(x, y, z) = pred(x, y, z) ? 1 : 0;
  return m;
}

/// Volumetric overlap error in percent.
inline double voe(const Mask& a, const Mask& b) {
  size_t i = 0, u = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    i += (a.data[k] && b.data[k]);
    u += (a.data[k] || b.data[k]);
  }
  return u ? 100.0 * (1.0 - double(i) / double(u)) : 0.0;
}

} // namespace segtest
