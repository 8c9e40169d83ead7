#include "segmentation/BoundaryRefinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "segmentation/FlowGraph.h"
#include "segmentation/MaskBox.h"

namespace hepatica {

namespace {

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

// Box dilation (x, y, z radii) of a mask via running counts: O(1) per voxel
// and axis; the lines of an axis in parallel (each writes only its own voxels).
Mask dilateBox(const Mask& m, int rx, int ry, int rz, int threads) {
  Mask cur = m;
  const std::array<int, 3> n{m.nx, m.ny, m.nz}, rad{rx, ry, rz};
  const std::array<std::ptrdiff_t, 3> stride{1, m.nx, std::ptrdiff_t(m.nx) * m.ny};
  for (int axis = 0; axis < 3; ++axis) {
    if (rad[axis] <= 0) continue;
    Mask next = cur;
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
    const int len = n[size_t(axis)], r = rad[size_t(axis)];
    const std::ptrdiff_t step = stride[size_t(axis)], s1 = stride[size_t(a1)], s2 = stride[size_t(a2)];
    const int lines = n[size_t(a1)];
    parallelFor(0, n[size_t(a2)], threads, [&cur, &next, len, r, step, s1, s2, lines](int v) {
      std::vector<int> prefix(size_t(len) + 1);
      for (int u = 0; u < lines; ++u) {
        const std::ptrdiff_t base = u * s1 + v * s2;
        for (int i = 0; i < len; ++i) prefix[size_t(i + 1)] = prefix[size_t(i)] + (cur.data[size_t(base + i * step)] != 0);
        for (int i = 0; i < len; ++i) {
          const int lo = std::max(0, i - r), hi = std::min(len, i + r + 1);
          next.data[size_t(base + i * step)] = prefix[size_t(hi)] > prefix[size_t(lo)];
        }
      }
    });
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
void interiorStatistics(const Volume<float>& s, const Mask& mask, int r, int threads, double& mu, double& sigma) {
  const Mask outside = dilateBox(invert(mask), r, r, 0, threads);
  VoxelStorage<float> v;
  v.reserve(countNonZero(mask));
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
} // namespace

Volume<float> smoothInPlane(const Volume<float>& v, double sigmaMM, int threads) {
  if (!(sigmaMM > 0)) return v;
  const auto kx = gaussianKernel(sigmaMM / v.spacing[0]), ky = gaussianKernel(sigmaMM / v.spacing[1]);
  Volume<float> out(v.nx, v.ny, v.nz, v.spacing);
  const int ry = int(ky.size() / 2);
  parallelFor(0, v.nz, threads, [&](int z) {
    std::vector<float> tmp(v.sliceSize());
    const float* in = v.slice(z);
    float* o = out.slice(z);
    for (int y = 0; y < v.ny; ++y) convolveLine(in + size_t(y) * v.nx, tmp.data() + size_t(y) * v.nx, v.nx, 1, kx);
    // Along y row by row (contiguous, vectorisable), the taps summed in the
    // order of convolveLine.
    for (int y = 0; y < v.ny; ++y) {
      float* row = o + size_t(y) * v.nx;
      std::fill(row, row + v.nx, 0.f);
      for (int j = -ry; j <= ry; ++j) {
        const float kj = ky[size_t(j + ry)];
        const float* src = tmp.data() + size_t(std::clamp(y + j, 0, v.ny - 1)) * v.nx;
        for (int x = 0; x < v.nx; ++x) row[x] += kj * src[x];
      }
    }
  });
  return out;
}

namespace {
// Voxel class of the two-sided model: 0 liver-like, 1 above, 2 soft tissue
// below the liver, 3 fat / air (1 = every outlier without splitForeign).
struct Classifier {
  float mu, t, fat;
  bool split;
  int operator()(float v) const {
    if (std::fabs(v - mu) <= t) return 0;
    if (!split) return 1;
    return v > mu ? 1 : v > fat ? 2 : 3;
  }
};

// The two-sided model's local levels at the band voxels only (NaN where too
// few voxels): the liver level (mean S of the liver-like mask voxels within
// the in-plane box of radius r) and one or three foreign levels (classes
// 1..3 anywhere). Per slice, integral images of S and of the class counts,
// queried only at the band's voxels (the session-4 version filled four
// volume-sized maps).
struct BandLevels {
  std::vector<float> liver;
  std::vector<std::vector<float>> foreign;  // [class - 1][node]
};

BandLevels bandLevels(const Volume<float>& s, const Mask& mask, const VoxelStorage<int>& node, int count,
                      const Classifier& classOf, int r, int minCount, int threads) {
  const int classes = classOf.split ? 3 : 1;
  BandLevels out;
  out.liver.resize(size_t(count));
  out.foreign.assign(size_t(classes), std::vector<float>(size_t(count)));
  const int nx = s.nx, ny = s.ny;
  const size_t w = size_t(nx + 1);
  parallelFor(0, s.nz, threads, [&](int z) {
    const size_t base = s.index(0, 0, z);
    const int* nd = node.data() + base;
    int y0 = ny, y1 = -1;
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (nd[size_t(y) * nx + x] >= 0) y0 = std::min(y0, y), y1 = std::max(y1, y);
    if (y1 < 0) return;
    // Integral rows up to the last one a band voxel's box reads.
    const int rows = std::min(ny, y1 + r + 1);
    const float* sv = s.slice(z);
    const uint8_t* mv = mask.slice(z);
    std::vector<uint8_t> cls(size_t(nx) * rows);
    for (size_t i = 0; i < cls.size(); ++i) cls[i] = uint8_t(classOf(sv[i]) == 0 ? (mv[i] ? 0 : 255) : classOf(sv[i]));
    std::vector<double> sum(w * (rows + 1));
    std::vector<int> cnt(w * (rows + 1));
    auto at = [&](int x, int y) { return size_t(y) * w + x; };
    for (int c = 0; c <= classes; ++c) {
      std::fill(sum.begin(), sum.begin() + ptrdiff_t(w), 0.0);
      std::fill(cnt.begin(), cnt.begin() + ptrdiff_t(w), 0);
      for (int y = 0; y < rows; ++y) {
        sum[at(0, y + 1)] = 0.0;
        cnt[at(0, y + 1)] = 0;
        for (int x = 0; x < nx; ++x) {
          const size_t i = size_t(y) * nx + x;
          const bool in = cls[i] == c;
          sum[at(x + 1, y + 1)] = sum[at(x, y + 1)] + sum[at(x + 1, y)] - sum[at(x, y)] + (in ? sv[i] : 0.0);
          cnt[at(x + 1, y + 1)] = cnt[at(x, y + 1)] + cnt[at(x + 1, y)] - cnt[at(x, y)] + (in ? 1 : 0);
        }
      }
      std::vector<float>& level = c == 0 ? out.liver : out.foreign[size_t(c - 1)];
      for (int y = y0; y <= y1; ++y)
        for (int x = 0; x < nx; ++x) {
          const int id = nd[size_t(y) * nx + x];
          if (id < 0) continue;
          const int xa = std::max(0, x - r), xb = std::min(nx, x + r + 1), ya = std::max(0, y - r),
                    yb = std::min(ny, y + r + 1);
          const int n = cnt[at(xb, yb)] - cnt[at(xa, yb)] - cnt[at(xb, ya)] + cnt[at(xa, ya)];
          const double v = sum[at(xb, yb)] - sum[at(xa, yb)] - sum[at(xb, ya)] + sum[at(xa, ya)];
          level[size_t(id)] = n >= minCount ? float(v / n) : std::numeric_limits<float>::quiet_NaN();
        }
    }
  });
  return out;
}

// The nearest foreign level to v at node `id` (NaN if no class is present).
float nearestForeign(const BandLevels& l, int id, float v) {
  float best = std::numeric_limits<float>::quiet_NaN();
  for (const auto& f : l.foreign) {
    const float fi = f[size_t(id)];
    if (std::isfinite(fi) && !(std::fabs(v - fi) >= std::fabs(v - best))) best = fi;
  }
  return best;
}

// S at the band voxels from only the in-plane neighbours whose raw CT lies
// within `range` of the voxel's own (same Gaussian weights as smoothInPlane):
// the Gaussian alone pulls a liver voxel next to fat 30-40 HU toward the fat.
void edgeStoppedAtBand(const Volume<float>& ct, Volume<float>& s, const VoxelStorage<int>& node, double sigmaMM,
                       double range, int threads) {
  const auto kx = gaussianKernel(sigmaMM / ct.spacing[0]), ky = gaussianKernel(sigmaMM / ct.spacing[1]);
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  const float r = float(range);
  parallelFor(0, ct.nz, threads, [&](int z) {
    for (int y = 0; y < ct.ny; ++y)
      for (int x = 0; x < ct.nx; ++x) {
        const size_t i = ct.index(x, y, z);
        if (node[i] < 0) continue;
        const float c = ct.data[i];
        double sum = 0, wsum = 0;
        for (int dy = -ry; dy <= ry; ++dy) {
          const float* row = ct.slice(z) + size_t(std::clamp(y + dy, 0, ct.ny - 1)) * ct.nx;
          for (int dx = -rx; dx <= rx; ++dx) {
            const float v = row[std::clamp(x + dx, 0, ct.nx - 1)];
            if (std::fabs(v - c) > r) continue;
            const double w = double(kx[size_t(dx + rx)]) * ky[size_t(dy + ry)];
            sum += w * v, wsum += w;
          }
        }
        s.data[i] = float(sum / wsum);  // wsum > 0: the voxel itself always counts
      }
  });
}

// The voxels of the 6-connected pieces of `m` whose median `s` exceeds
// `above`. A piece's median, not its voxels: the spleen is only a few HU
// brighter than the liver, far below one voxel's noise.
Mask brightPieces(const Mask& m, const Volume<float>& s, float above) {
  Mask out(m.nx, m.ny, m.nz, m.spacing, 0);
  std::vector<uint8_t> seen(m.size(), 0);
  std::vector<size_t> piece, stack;
  std::vector<float> level;
  const std::ptrdiff_t step[3] = {1, m.nx, std::ptrdiff_t(m.sliceSize())};
  for (size_t start = 0; start < m.size(); ++start) {
    if (!m.data[start] || seen[start]) continue;
    piece.clear();
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      piece.push_back(i);
      const int c[3] = {int(i % m.nx), int((i / m.nx) % m.ny), int(i / m.sliceSize())}, n[3] = {m.nx, m.ny, m.nz};
      for (int k = 0; k < 3; ++k)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          if (c[k] + sgn < 0 || c[k] + sgn >= n[k]) continue;
          const size_t j = size_t(std::ptrdiff_t(i) + sgn * step[k]);
          if (m.data[j] && !seen[j]) seen[j] = 1, stack.push_back(j);
        }
    }
    level.clear();
    for (size_t i : piece) level.push_back(s.data[i]);
    auto mid = level.begin() + std::ptrdiff_t(level.size() / 2);
    std::nth_element(level.begin(), mid, level.end());
    if (*mid > above)
      for (size_t i : piece) out.data[i] = 1;
  }
  return out;
}

// The box of the mask grown in-plane by the radius a smoothing of sigmaMM
// reads: every voxel the smoothing at a mask voxel reads lies inside it or
// off the volume on both grids, so a statistic over the mask voxels is the
// same on the box as on the whole VOI.
Box smoothingBox(const Mask& mask, double sigmaMM, int interiorPx) {
  Box b = nonzeroBox(mask, 0);
  if (b.empty()) return b;
  const int n[2] = {mask.nx, mask.ny};
  for (int a = 0; a < 2; ++a) {
    const int r = std::max(interiorPx, int(gaussianKernel(sigmaMM / mask.spacing[size_t(a)]).size() / 2));
    b.lo[size_t(a)] = std::max(0, b.lo[size_t(a)] - r);
    b.hi[size_t(a)] = std::min(n[a], b.hi[size_t(a)] + r);
  }
  return b;
}

// MAD-sigma over the interior of S smoothed in-plane over sigmaMM within the
// mask only (sum G (S M) / sum G M: no surrounding tissue mixed in), on the
// mask's box: the VOI around it holds 2-4x as many voxels.
double tissueSpread(const Volume<float>& sAll, const Mask& maskAll, double sigmaMM, int interiorPx, int threads) {
  const Box box = smoothingBox(maskAll, sigmaMM, interiorPx);
  if (box.empty()) return 0;
  const Volume<float> s = crop(sAll, box);
  const Mask mask = crop(maskAll, box);
  Volume<float> inside(s.nx, s.ny, s.nz, s.spacing), weight(s.nx, s.ny, s.nz, s.spacing);
  for (size_t i = 0; i < s.size(); ++i) {
    weight.data[i] = mask.data[i] ? 1.f : 0.f;
    inside.data[i] = weight.data[i] * s.data[i];
  }
  Volume<float> slow = smoothInPlane(inside, sigmaMM, threads);
  weight = smoothInPlane(weight, sigmaMM, threads);
  for (size_t i = 0; i < s.size(); ++i) slow.data[i] = weight.data[i] > 0 ? slow.data[i] / weight.data[i] : 0.f;
  double mu = 0, spread = 0;
  interiorStatistics(slow, mask, interiorPx, threads, mu, spread);
  return spread;
}

// Half-width of the two-sided model's liver-like class: t s, at most
// liverClassMaxHU, but (liverClassTissueMM) never narrower than
// liverClassTissueSigma x the spread over the interior of S smoothed within
// the mask over that radius (mask voxels only: the surroundings do not widen
// it). `tissue` = that spread (0 = not measured).
double liverClassHalfWidth(const Volume<float>& s, const Mask& mask, int interiorPx, double sigma,
                           const RefinementParameters& p, int threads, double& tissue) {
  tissue = 0;
  const double wide = p.outlierSigma * sigma;
  if (!(p.liverClassMaxHU > 0)) return wide;
  if (!(p.liverClassTissueMM > 0)) return std::min(wide, p.liverClassMaxHU);
  tissue = tissueSpread(s, mask, p.liverClassTissueMM, interiorPx, threads);
  return std::min(wide, std::max(p.liverClassMaxHU, p.liverClassTissueSigma * tissue));
}

// A band voxel's terminal capacities and its links to the next voxel along
// x, y and z (< 0: that neighbour is no band voxel, or lies outside).
struct NodeTerms {
  float src = 0, snk = 0;
  std::array<float, 3> link{-1.f, -1.f, -1.f};
};
} // namespace

void refineBoundary(const Volume<float>& ct, Mask& mask, const RefinementParameters& p, int threads,
                    RefinementInfo* info, const Mask* graphCut, Progress& progress) {
  if (!ct.sameGrid(mask) || mask.size() == 0) return;
  const bool withCut = graphCut && graphCut->sameGrid(mask);
  const Volume<float> s = smoothInPlane(ct, p.smoothingMM, threads);
  progress.check();
  double mu = 0, sigma = 1;
  const int ri = std::max(1, int(std::lround(p.interiorMM / ct.spacing[0])));
  interiorStatistics(s, mask, ri, threads, mu, sigma);
  // Fixed background besides the outside of the band: every erased voxel
  // (keepErasedOut) or the erased pieces brighter than the liver.
  Mask keepOut;
  if (withCut && (p.keepErasedOut || p.erasedBrighterHU > 0)) {
    keepOut = *graphCut;
    for (size_t i = 0; i < mask.size(); ++i) keepOut.data[i] = graphCut->data[i] && !mask.data[i];
    if (!p.keepErasedOut) keepOut = brightPieces(keepOut, s, float(mu + p.erasedBrighterHU));
  }
  // Band: inside voxels near the background and outside voxels near the liver.
  auto px = [&](double mm, int axis) { return std::max(0, int(std::lround(mm / ct.spacing[axis]))); };
  VoxelStorage<int> node(mask.size(), -1);  // volume-sized: on huge pages
  int count = 0;
  {
    const Mask nearBg =
        dilateBox(invert(mask), px(p.bandInsideMM, 0), px(p.bandInsideMM, 1), px(p.bandInsideMM, 2), threads);
    const Mask nearLiver =
        dilateBox(mask, px(p.bandOutsideMM, 0), px(p.bandOutsideMM, 1), px(p.bandOutsideMM, 2), threads);
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask.data[i] ? nearBg.data[i] : nearLiver.data[i] && !(keepOut.size() && keepOut.data[i])) node[i] = count++;
  }
  if (info) *info = {mu, sigma, size_t(count), 0.0, 0.0};
  if (count == 0) return;
  Volume<float> sEdge;
  if (p.edgeStopSigma > 0 && p.smoothingMM > 0) {
    double rawMu = 0, rawSigma = 1;
    interiorStatistics(ct, mask, ri, threads, rawMu, rawSigma);
    sEdge = s;
    edgeStoppedAtBand(ct, sEdge, node, p.smoothingMM, p.edgeStopSigma * rawSigma, threads);
  }
  // The band's data and boundary terms read sEdge (the class levels around a voxel keep S).
  const Volume<float>& sb = sEdge.size() ? sEdge : s;
  // Local liver and foreign levels of the two-sided model, at the band voxels.
  BandLevels levels;
  if (p.twoSided) {
    const int rl = std::max(1, int(std::lround(p.localRadiusMM / s.spacing[0])));
    double tissue = 0;
    const double halfWidth = liverClassHalfWidth(s, mask, ri, sigma, p, threads, tissue);
    if (info) info->tissueSigma = tissue, info->liverHalfWidth = halfWidth;
    const Classifier classOf{float(mu), float(halfWidth), float(p.fatHU), p.splitForeign};
    levels = bandLevels(s, mask, node, count, classOf, rl, std::max(4, rl), threads);
    progress.check();
  }
  const double cap = 0.5 * 9.0 * p.outlierSigma * p.outlierSigma;  // a voxel far off the liver costs at most 9 t^2/2
  const float dBg = float(0.5 * p.outlierSigma * p.outlierSigma);
  const float inv2e = float(1.0 / (2 * std::pow(p.edgeScale * sigma, 2)));
  const double unit = std::min({ct.spacing[0], ct.spacing[1], ct.spacing[2]});
  const int off[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  // The capacities in parallel (each node's own sums, in a fixed order), the
  // graph then filled serially in node order: the same graph on any thread count.
  VoxelStorage<NodeTerms> terms(static_cast<size_t>(count));
  parallelFor(0, ct.nz, threads, [&](int z) {
    for (int y = 0; y < ct.ny; ++y)
      for (int x = 0; x < ct.nx; ++x) {
        const size_t i = ct.index(x, y, z);
        const int id = node[i];
        if (id < 0) continue;
        const float liverLevel = p.twoSided ? levels.liver[size_t(id)] : 0.f;
        const double level = p.twoSided && std::isfinite(liverLevel) ? double(liverLevel) : mu;
        float bg = dBg;
        if (p.twoSided) {
          const float foreign = nearestForeign(levels, id, sb.data[i]);
          if (std::isfinite(foreign)) {
            const double e = (sb.data[i] - foreign) / sigma;
            bg = float(std::min(cap, 0.5 * e * e));
          }
        }
        const double d = (sb.data[i] - level) / sigma;
        // Source = liver: the source capacity is paid when the voxel is background.
        NodeTerms& t = terms[size_t(id)];
        t.src = bg;
        t.snk = float(std::min(cap, 0.5 * d * d));
        for (int k = 0; k < 3; ++k)
          for (int sgn = -1; sgn <= 1; sgn += 2) {
            const int qx = x + sgn * off[k][0], qy = y + sgn * off[k][1], qz = z + sgn * off[k][2];
            if (!ct.contains(qx, qy, qz)) continue;
            const size_t j = ct.index(qx, qy, qz);
            if (node[j] >= 0 && sgn < 0) continue;
            const float diff = sb.data[i] - sb.data[j];
            const float w = float(p.beta * unit / ct.spacing[k]) * std::exp(-diff * diff * inv2e);
            if (node[j] >= 0)
              t.link[size_t(k)] = w;
            else if (mask.data[j])
              t.src += w;
            else
              t.snk += w;
          }
      }
  });
  progress.check();
  auto graph = std::make_shared<FlowGraph>(count, count * 3);
  adviseArcHugePages(*graph, size_t(6) * size_t(count)); // 3 edges per node
  graph->add_node(count);
  for (size_t i = 0; i < mask.size(); ++i) {
    const int id = node[i];
    if (id < 0) continue;
    const NodeTerms& t = terms[size_t(id)];
    const size_t step[3] = {1, size_t(ct.nx), ct.sliceSize()};
    for (int k = 0; k < 3; ++k)
      if (t.link[size_t(k)] >= 0.f) graph->add_edge(id, node[i + step[k]], t.link[size_t(k)], t.link[size_t(k)]);
    graph->add_tweights(id, t.src, t.snk);
  }
  // About a second on a CT: Cancel abandons it.
  progress.report(0.5, "boundary refinement: max-flow");
  const FlowResult r = solveFlowAbandonable(std::move(graph), count, progress);
  for (size_t i = 0; i < mask.size(); ++i)
    if (node[i] >= 0) mask.data[i] = r.source[size_t(node[i])];
}

} // namespace hepatica
