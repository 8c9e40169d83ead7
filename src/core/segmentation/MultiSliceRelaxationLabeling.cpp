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
// Padded copy (one voxel each side, border replicated) so the inner loop
// reads its 26 neighbours at fixed offsets without bounds checks.
struct Padded {
  int px, py, pz;
  std::vector<float> d;
  explicit Padded(const Volume<float>& v) : px(v.nx + 2), py(v.ny + 2), pz(v.nz + 2), d(size_t(px) * py * pz) {}
  size_t idx(int x, int y, int z) const { return (size_t(z) * py + y) * px + x; }
  void fill(const Volume<float>& v) {
    for (int z = 0; z < pz; ++z) {
      const int sz = std::clamp(z - 1, 0, v.nz - 1);
      for (int y = 0; y < py; ++y) {
        const int sy = std::clamp(y - 1, 0, v.ny - 1);
        const float* row = &v.at(0, sy, sz);
        float* o = &d[idx(0, y, z)];
        o[0] = row[0];
        std::copy(row, row + v.nx, o + 1);
        o[px - 1] = row[v.nx - 1];
      }
    }
  }
};

void relaxSlice(const Padded& in, const std::array<float, 27>& w, int z, const Volume<float>& prev,
                Volume<float>& out) {
  std::array<std::ptrdiff_t, 27> off{};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        off[(dz + 1) * 9 + (dy + 1) * 3 + dx + 1] = (std::ptrdiff_t(dz) * in.py + dy) * in.px + dx;
  for (int y = 0; y < out.ny; ++y) {
    const float* c = &in.d[in.idx(1, y + 1, z + 1)];
    const float* p = &prev.at(0, y, z);
    float* o = &out.at(0, y, z);
    for (int x = 0; x < out.nx; ++x) {
      float mean = 0.f;
      for (int k = 0; k < 27; ++k) mean += w[k] * c[x + off[k]];
      const float s = 2.f * mean - 1.f;              // S_p(liver); S_p(bg) = -s
      const float a = p[x] * (1.f + s), b = (1.f - p[x]) * (1.f - s);
      const float den = a + b;
      o[x] = den > 0.f ? a / den : p[x];
    }
  }
}
} // namespace

Volume<float> relaxationLabeling(const Volume<float>& p, const MRLParameters& params, int threads,
                                 Progress& progress) {
  Volume<float> cur = p, next = p;
  if (p.size() == 0) return cur;
  const auto w = mrlWeights(p.spacing);
  Padded pad(p);
  ProgressCounter slices(progress, size_t(std::max(0, params.iterations)) * p.nz, "relaxation labeling");
  for (int it = 0; it < params.iterations; ++it) {
    pad.fill(cur);
    parallelFor(0, p.nz, threads, [&](int z) {
      relaxSlice(pad, w, z, cur, next);
      slices.done();
    });
    std::swap(cur, next);
  }
  return cur;
}

} // namespace hepatica
