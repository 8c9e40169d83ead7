#pragma once
// Mask builders and an independent brute-force implementation of the
// SLIVER07 border distances (26-neighbour borders, O(n*m) nearest search)
// that the fast evaluator must reproduce exactly.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <thread>
#include <vector>

#include "scene/ImageGeometry.h"

namespace hepatica::test {

using Dims = std::array<int, 3>;

struct MaskGrid {
  Dims dims{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  size_t size() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  size_t index(int i, int j, int k) const { return (size_t(k) * dims[1] + j) * dims[0] + i; }
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2];
  }
};

/// Mask of the voxels whose centre (in mm, grid origin 0) satisfies `in`.
inline std::vector<std::uint8_t> maskWhere(const MaskGrid& g, const std::function<bool(double, double, double)>& in) {
  std::vector<std::uint8_t> m(g.size());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        m[g.index(i, j, k)] = in(i * g.spacing[0], j * g.spacing[1], k * g.spacing[2]);
  return m;
}

/// Axis-aligned box of voxels [lo, lo + size) (clipped to the grid).
inline std::vector<std::uint8_t> boxMask(const MaskGrid& g, const Dims& lo, const Dims& size) {
  std::vector<std::uint8_t> m(g.size());
  for (int k = lo[2]; k < lo[2] + size[2]; ++k)
    for (int j = lo[1]; j < lo[1] + size[1]; ++j)
      for (int i = lo[0]; i < lo[0] + size[0]; ++i)
        if (g.inside(i, j, k)) m[g.index(i, j, k)] = 1;
  return m;
}

inline std::vector<std::uint8_t> sphereMask(const MaskGrid& g, const Vec3& centre, double radius) {
  return maskWhere(g, [&](double x, double y, double z) {
    const double dx = x - centre[0], dy = y - centre[1], dz = z - centre[2];
    return dx * dx + dy * dy + dz * dz <= radius * radius;
  });
}

/// The definition, literally: object voxels with an outside (or off-grid)
/// voxel among their 26 neighbours.
inline std::vector<Dims> bruteBorder(const MaskGrid& g, const std::vector<std::uint8_t>& m) {
  std::vector<Dims> out;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        if (!m[g.index(i, j, k)]) continue;
        bool border = false;
        for (int dk = -1; dk <= 1 && !border; ++dk)
          for (int dj = -1; dj <= 1 && !border; ++dj)
            for (int di = -1; di <= 1 && !border; ++di) {
              const int a = i + di, b = j + dj, c = k + dk;
              border = !g.inside(a, b, c) || !m[g.index(a, b, c)];
            }
        if (border) out.push_back({i, j, k});
      }
  return out;
}

/// For every voxel of `from`, the distance [mm] to the nearest voxel of `to`
/// by trying them all (two threads, each voxel's minimum independent).
inline std::vector<double> bruteNearest(const MaskGrid& g, const std::vector<Dims>& from, const std::vector<Dims>& to) {
  std::vector<double> tx(to.size()), ty(to.size()), tz(to.size());
  for (size_t t = 0; t < to.size(); ++t) {
    tx[t] = to[t][0] * g.spacing[0];
    ty[t] = to[t][1] * g.spacing[1];
    tz[t] = to[t][2] * g.spacing[2];
  }
  std::vector<double> out(from.size(), std::numeric_limits<double>::infinity());
  auto work = [&](size_t lo, size_t hi) {
    for (size_t f = lo; f < hi; ++f) {
      const double x = from[f][0] * g.spacing[0], y = from[f][1] * g.spacing[1], z = from[f][2] * g.spacing[2];
      double best = std::numeric_limits<double>::infinity();
      for (size_t t = 0; t < to.size(); ++t) {
        const double dx = x - tx[t], dy = y - ty[t], dz = z - tz[t];
        best = std::min(best, dx * dx + dy * dy + dz * dz);
      }
      out[f] = std::sqrt(best);
    }
  };
  std::thread other(work, from.size() / 2, from.size());
  work(0, from.size() / 2);
  other.join();
  return out;
}

struct PooledStats {
  double asd, rmsd, msd;
};

inline PooledStats pooled(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0, sq = 0, mx = 0;
  for (const auto* v : {&a, &b})
    for (double d : *v) {
      sum += d;
      sq += d * d;
      mx = std::max(mx, d);
    }
  const double n = double(a.size() + b.size());
  return {sum / n, std::sqrt(sq / n), mx};
}

} // namespace hepatica::test
