#include "segmentation/BoundaryRefinement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <maxflow/graph.h>

namespace hepatica {

namespace {
using FlowGraph = maxflow::Graph<float, float, float>;

std::vector<float> gaussianKernel(double sigmaPx) {
  const int r = std::max(1, int(std::ceil(3 * sigmaPx)));
  std::vector<float> k(size_t(2 * r + 1));
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[size_t(i + r)] = float(std::exp(-0.5 * i * i / (sigmaPx * sigmaPx)));
  for (auto& v : k) v = float(v / sum);
  return k;
}

// 1D convolution of a strided line with border replication.
void convolveLine(const float* in, float* out, int n, std::ptrdiff_t stride, const std::vector<float>& k) {
  const int r = int(k.size() / 2);
  for (int i = 0; i < n; ++i) {
    float s = 0;
    for (int j = -r; j <= r; ++j) s += k[size_t(j + r)] * in[std::clamp(i + j, 0, n - 1) * stride];
    out[i * stride] = s;
  }
}

// Box dilation (x, y, z radii) of a mask via running counts: O(1) per voxel and axis.
Mask dilateBox(const Mask& m, int rx, int ry, int rz) {
  Mask cur = m;
  const int n[3] = {m.nx, m.ny, m.nz}, rad[3] = {rx, ry, rz};
  const std::ptrdiff_t stride[3] = {1, m.nx, std::ptrdiff_t(m.nx) * m.ny};
  for (int axis = 0; axis < 3; ++axis) {
    if (rad[axis] <= 0) continue;
    Mask next = cur;
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
    std::vector<int> prefix(size_t(n[axis]) + 1);
    for (int v = 0; v < n[a2]; ++v)
      for (int u = 0; u < n[a1]; ++u) {
        const std::ptrdiff_t base = u * stride[a1] + v * stride[a2];
        for (int i = 0; i < n[axis]; ++i) prefix[size_t(i + 1)] = prefix[size_t(i)] + (cur.data[size_t(base + i * stride[axis])] != 0);
        for (int i = 0; i < n[axis]; ++i) {
          const int lo = std::max(0, i - rad[axis]), hi = std::min(n[axis], i + rad[axis] + 1);
          next.data[size_t(base + i * stride[axis])] = prefix[size_t(hi)] > prefix[size_t(lo)];
        }
      }
    cur = std::move(next);
  }
  return cur;
}

Mask invert(const Mask& m) {
  Mask o = m;
  for (auto& v : o.data) v = !v;
  return o;
}

// Median and MAD-sigma of S over the mask voxels whose in-plane box of radius r lies inside the mask.
void interiorStatistics(const Volume<float>& s, const Mask& mask, int r, double& mu, double& sigma) {
  const Mask outside = dilateBox(invert(mask), r, r, 0);
  std::vector<float> v;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask.data[i] && !outside.data[i]) v.push_back(s.data[i]);
  if (v.size() < 100)
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask.data[i]) v.push_back(s.data[i]);
  if (v.empty()) return;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  mu = *mid;
  for (auto& x : v) x = std::fabs(x - float(mu));
  std::nth_element(v.begin(), mid, v.end());
  sigma = std::max(1.0, 1.4826 * double(*mid));
}
// Per-slice box means (in-plane radius r) of S over the voxels with w != 0;
// NaN where fewer than minCount such voxels lie in the box.
Volume<float> boxMeanWhere(const Volume<float>& s, const Mask& w, int r, int minCount, int threads) {
  Volume<float> out(s.nx, s.ny, s.nz, s.spacing, 0.f);
  const int nx = s.nx, ny = s.ny;
  parallelFor(0, s.nz, threads, [&](int z) {
    std::vector<double> sum(size_t(nx + 1) * (ny + 1), 0.0);
    std::vector<int> cnt(size_t(nx + 1) * (ny + 1), 0);
    auto at = [&](int x, int y) { return size_t(y) * (nx + 1) + x; };
    const float* sv = s.slice(z);
    const uint8_t* wv = w.slice(z);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const size_t i = size_t(y) * nx + x;
        sum[at(x + 1, y + 1)] = sum[at(x, y + 1)] + sum[at(x + 1, y)] - sum[at(x, y)] + (wv[i] ? sv[i] : 0.0);
        cnt[at(x + 1, y + 1)] = cnt[at(x, y + 1)] + cnt[at(x + 1, y)] - cnt[at(x, y)] + (wv[i] ? 1 : 0);
      }
    float* o = out.slice(z);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const int x0 = std::max(0, x - r), x1 = std::min(nx, x + r + 1), y0 = std::max(0, y - r), y1 = std::min(ny, y + r + 1);
        const int c = cnt[at(x1, y1)] - cnt[at(x0, y1)] - cnt[at(x1, y0)] + cnt[at(x0, y0)];
        const double v = sum[at(x1, y1)] - sum[at(x0, y1)] - sum[at(x1, y0)] + sum[at(x0, y0)];
        o[size_t(y) * nx + x] = c >= minCount ? float(v / c) : std::numeric_limits<float>::quiet_NaN();
      }
  });
  return out;
}
} // namespace

Volume<float> smoothInPlane(const Volume<float>& v, double sigmaMM, int threads) {
  if (!(sigmaMM > 0)) return v;
  const auto kx = gaussianKernel(sigmaMM / v.spacing[0]), ky = gaussianKernel(sigmaMM / v.spacing[1]);
  Volume<float> out(v.nx, v.ny, v.nz, v.spacing);
  parallelFor(0, v.nz, threads, [&](int z) {
    std::vector<float> tmp(v.sliceSize());
    const float* in = v.slice(z);
    float* o = out.slice(z);
    for (int y = 0; y < v.ny; ++y) convolveLine(in + size_t(y) * v.nx, tmp.data() + size_t(y) * v.nx, v.nx, 1, kx);
    for (int x = 0; x < v.nx; ++x) convolveLine(tmp.data() + x, o + x, v.ny, v.nx, ky);
  });
  return out;
}

namespace {
// The two-sided model's local liver level and foreign levels (NaN where too
// few voxels): one foreign class, or with splitForeign three (above the
// liver, soft tissue below it, fat and air below fatHU).
struct LocalLevels {
  Volume<float> liver;
  std::vector<Volume<float>> foreign;
};

LocalLevels localLevels(const Volume<float>& s, const Mask& mask, double mu, double sigma,
                        const RefinementParameters& p, int threads) {
  const int rl = std::max(1, int(std::lround(p.localRadiusMM / s.spacing[0])));
  const int minCount = std::max(4, rl);
  const float t = float(p.outlierSigma * sigma);
  // Class of every voxel: 0 liver-like, 1 above, 2 soft below, 3 fat (1 = every outlier without the split).
  auto classOf = [&](float v) {
    if (std::fabs(v - float(mu)) <= t) return 0;
    if (!p.splitForeign) return 1;
    return v > float(mu) ? 1 : v > float(p.fatHU) ? 2 : 3;
  };
  LocalLevels out;
  Mask w(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  for (size_t i = 0; i < mask.size(); ++i) w.data[i] = mask.data[i] && classOf(s.data[i]) == 0;
  out.liver = boxMeanWhere(s, w, rl, minCount, threads);
  for (int c = 1; c <= (p.splitForeign ? 3 : 1); ++c) {
    for (size_t i = 0; i < mask.size(); ++i) w.data[i] = classOf(s.data[i]) == c;
    out.foreign.push_back(boxMeanWhere(s, w, rl, minCount, threads));
  }
  return out;
}

// The nearest foreign level to v at voxel i (NaN if no class is present).
float nearestForeign(const LocalLevels& l, size_t i, float v) {
  float best = std::numeric_limits<float>::quiet_NaN();
  for (const auto& f : l.foreign)
    if (std::isfinite(f.data[i]) && !(std::fabs(v - f.data[i]) >= std::fabs(v - best))) best = f.data[i];
  return best;
}
} // namespace

void refineBoundary(const Volume<float>& ct, Mask& mask, const RefinementParameters& p, int threads,
                    RefinementInfo* info) {
  if (!ct.sameGrid(mask) || mask.size() == 0) return;
  const Volume<float> s = smoothInPlane(ct, p.smoothingMM, threads);
  double mu = 0, sigma = 1;
  const int ri = std::max(1, int(std::lround(p.interiorMM / ct.spacing[0])));
  interiorStatistics(s, mask, ri, mu, sigma);
  // Local liver and foreign levels of the two-sided model.
  const LocalLevels levels = p.twoSided ? localLevels(s, mask, mu, sigma, p, threads) : LocalLevels{};
  const Volume<float>& liverLevel = levels.liver;
  auto foreignAt = [&](size_t i) { return nearestForeign(levels, i, s.data[i]); };
  auto liverLevelAt = [&](size_t i) {
    return p.twoSided && std::isfinite(liverLevel.data[i]) ? double(liverLevel.data[i]) : mu;
  };
  // Band: inside voxels near the background and outside voxels near the liver.
  auto px = [&](double mm, int axis) { return std::max(0, int(std::lround(mm / ct.spacing[axis]))); };
  const Mask nearBg = dilateBox(invert(mask), px(p.bandInsideMM, 0), px(p.bandInsideMM, 1), px(p.bandInsideMM, 2));
  const Mask nearLiver = dilateBox(mask, px(p.bandOutsideMM, 0), px(p.bandOutsideMM, 1), px(p.bandOutsideMM, 2));
  std::vector<int> node(mask.size(), -1);
  int count = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask.data[i] ? nearBg.data[i] : nearLiver.data[i]) node[i] = count++;
  if (info) *info = {mu, sigma, size_t(count)};
  if (count == 0) return;
  FlowGraph graph(count, count * 3);
  graph.add_node(count);
  const double cap = 0.5 * 9.0 * p.outlierSigma * p.outlierSigma;  // a voxel far off the liver costs at most 9 t^2/2
  const float dBg = float(0.5 * p.outlierSigma * p.outlierSigma);
  const float inv2e = float(1.0 / (2 * std::pow(p.edgeScale * sigma, 2)));
  const double unit = std::min({ct.spacing[0], ct.spacing[1], ct.spacing[2]});
  const int off[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int z = 0; z < ct.nz; ++z)
    for (int y = 0; y < ct.ny; ++y)
      for (int x = 0; x < ct.nx; ++x) {
        const size_t i = ct.index(x, y, z);
        const int id = node[i];
        if (id < 0) continue;
        const double level = liverLevelAt(i);
        float bg = dBg;
        if (p.twoSided) {
          const float foreign = foreignAt(i);
          if (std::isfinite(foreign)) {
            const double e = (s.data[i] - foreign) / sigma;
            bg = float(std::min(cap, 0.5 * e * e));
          }
        }
        const double d = (s.data[i] - level) / sigma;
        // Source = liver: the source capacity is paid when the voxel is background.
        float src = bg, snk = float(std::min(cap, 0.5 * d * d));
        for (int k = 0; k < 3; ++k)
          for (int sgn = -1; sgn <= 1; sgn += 2) {
            const int qx = x + sgn * off[k][0], qy = y + sgn * off[k][1], qz = z + sgn * off[k][2];
            if (!ct.contains(qx, qy, qz)) continue;
            const size_t j = ct.index(qx, qy, qz);
            if (node[j] >= 0 && sgn < 0) continue;
            const float diff = s.data[i] - s.data[j];
            const float w = float(p.beta * unit / ct.spacing[k]) * std::exp(-diff * diff * inv2e);
            if (node[j] >= 0)
              graph.add_edge(id, node[j], w, w);
            else if (mask.data[j])
              src += w;
            else
              snk += w;
          }
        graph.add_tweights(id, src, snk);
      }
  graph.maxflow();
  for (size_t i = 0; i < mask.size(); ++i)
    if (node[i] >= 0) mask.data[i] = graph.what_segment(node[i]) == FlowGraph::SOURCE ? 1 : 0;
}

} // namespace hepatica
