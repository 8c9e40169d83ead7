#include "segmentation/MultiSliceRelaxationLabeling.h"

#include <algorithm>
#include <cmath>

namespace hepatica {

std::array<float, 27> mrlWeights(const std::array<double, 3>& sp) {
  std::array<double, 27> w{};
  double sum = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int i = (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1);
        if (i == 13) continue;
        const double d2 = dx * dx * sp[0] * sp[0] + dy * dy * sp[1] * sp[1] + dz * dz * sp[2] * sp[2];
        w[i] = 1.0 / std::sqrt(d2);
        sum += w[i];
      }
  std::array<float, 27> out{};
  for (int i = 0; i < 27; ++i) out[i] = float(w[i] / sum);
  return out;
}

namespace {
// One output row (y, z) of an update: the 26-neighbour mean of `cur` with the
// border replicated (clamped row pointers and x indices instead of a padded
// copy of the volume), summed in the order of the weight table.
void relaxRow(const Volume<float>& cur, const std::array<float, 27>& w, int y, int z, float* __restrict o) {
  const float* r[9];
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      r[(dz + 1) * 3 + dy + 1] = &cur.at(0, std::clamp(y + dy, 0, cur.ny - 1), std::clamp(z + dz, 0, cur.nz - 1));
  const float* p = r[4];
  auto update = [&](int x, int xm, int xp) {
    float mean = 0.f;
    for (int j = 0; j < 9; ++j) {
      mean += w[size_t(3 * j)] * r[j][xm];
      mean += w[size_t(3 * j + 1)] * r[j][x];
      mean += w[size_t(3 * j + 2)] * r[j][xp];
    }
    const float s = 2.f * mean - 1.f;  // S_p(liver); S_p(bg) = -s
    const float a = p[x] * (1.f + s), b = (1.f - p[x]) * (1.f - s);
    const float den = a + b;
    o[x] = den > 0.f ? a / den : p[x];
  };
  const int nx = cur.nx;
  update(0, 0, std::min(1, nx - 1));
  for (int x = 1; x + 1 < nx; ++x) update(x, x - 1, x + 1);
  if (nx > 1) update(nx - 1, nx - 2, nx - 1);
}
} // namespace

Volume<float> relaxationLabeling(Volume<float> p, const MRLParameters& params, int threads, Progress& progress) {
  if (p.size() == 0 || params.iterations <= 0) return p;
  const auto w = mrlWeights(p.spacing);
  // Double buffer: `p` itself is the first (the caller may move its map in).
  Volume<float> cur = std::move(p), next(cur.nx, cur.ny, cur.nz, cur.spacing);
  ProgressCounter slices(progress, size_t(params.iterations) * cur.nz, "relaxation labeling");
  for (int it = 0; it < params.iterations; ++it) {
    parallelFor(0, cur.nz, threads, [&](int z) {
      for (int y = 0; y < cur.ny; ++y) relaxRow(cur, w, y, z, &next.at(0, y, z));
      slices.done();
    });
    std::swap(cur, next);
  }
  return cur;
}

} // namespace hepatica
