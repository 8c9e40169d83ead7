#include "evaluation/DistanceTransform.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

namespace hepatica {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Lines gathered together along the strided axes: 8 doubles = one cache
/// line per grid row touched, instead of one line per value.
constexpr int kTile = 8;

/// Per-thread buffers for the 1D transforms.
struct Scratch {
  std::vector<double> in, out, bounds;
  std::vector<int> sites;
  void reserve(int len) {
    in.resize(size_t(len) * kTile);
    out.resize(size_t(len) * kTile);
    bounds.resize(len + 1);
    sites.resize(len);
  }
};

/// out[q] = min_p w (q - p)^2 + f[p] over the finite f[p] (lower envelope of
/// parabolas); +inf when every f is infinite.
void envelope1D(const double* f, int n, double w, double* out, Scratch& s) {
  int* v = s.sites.data();
  double* z = s.bounds.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const double fq = f[q] + w * double(q) * q;
    double x = -kInf;
    while (k >= 0) {
      const int p = v[k];
      x = (fq - (f[p] + w * double(p) * p)) / (2.0 * w * (q - p));
      if (x > z[k]) break;
      --k;  // parabola p is hidden by q everywhere it was lowest
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf : x;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(out, out + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double d = q - v[j];
    out[q] = w * (d * d) + f[v[j]];
  }
}

/// Transforms lines x0..x1-1 that start at data[base + x] and step by
/// `stride` along the axis, kTile lines at a time.
void envelopeLines(double* data, size_t base, size_t stride, int len, int x0, int x1, double w, Scratch& s) {
  for (int xt = x0; xt < x1; xt += kTile) {
    const int t = std::min(kTile, x1 - xt);
    for (int e = 0; e < len; ++e) {
      const double* src = data + base + e * stride + xt;
      for (int u = 0; u < t; ++u) s.in[size_t(u) * len + e] = src[u];
    }
    for (int u = 0; u < t; ++u) envelope1D(&s.in[size_t(u) * len], len, w, &s.out[size_t(u) * len], s);
    for (int e = 0; e < len; ++e) {
      double* dst = data + base + e * stride + xt;
      for (int u = 0; u < t; ++u) dst[u] = s.out[size_t(u) * len + e];
    }
  }
}

/// Along i the features are binary, so two sweeps give the distance to the
/// nearest feature of the row directly.
void rowPass(const std::uint8_t* features, int n, double w, double* out) {
  int last = -1;
  for (int i = 0; i < n; ++i) {
    if (features[i]) last = i;
    out[i] = last < 0 ? kInf : w * double(i - last) * (i - last);
  }
  int next = -1;
  for (int i = n - 1; i >= 0; --i) {
    if (features[i]) next = i;
    if (next >= 0) out[i] = std::min(out[i], w * double(next - i) * (next - i));
  }
}

} // namespace

void squaredDistanceTransform(const ByteMask& features, const std::array<int, 3>& n,
                              const Vec3& spacing, int threads, VoxelBuffer& out) {
  const size_t sliceSize = size_t(n[0]) * n[1];
  out.resize(sliceSize * n[2]);
  const double wx = spacing[0] * spacing[0], wy = spacing[1] * spacing[1], wz = spacing[2] * spacing[2];
  // i and j passes per slice, then the k pass per row of lines; each output
  // value is computed by exactly one thread.
  parallelFor(0, n[2], threads, [&](int k0, int k1) {
    Scratch s;
    s.reserve(n[1]);
    for (int k = k0; k < k1; ++k) {
      for (int j = 0; j < n[1]; ++j) {
        const size_t row = k * sliceSize + size_t(j) * n[0];
        rowPass(features.data() + row, n[0], wx, out.data() + row);
      }
      envelopeLines(out.data(), k * sliceSize, n[0], n[1], 0, n[0], wy, s);
    }
  });
  parallelFor(0, n[1], threads, [&](int j0, int j1) {
    Scratch s;
    s.reserve(n[2]);
    for (int j = j0; j < j1; ++j) envelopeLines(out.data(), size_t(j) * n[0], sliceSize, n[2], 0, n[0], wz, s);
  });
}

} // namespace hepatica
