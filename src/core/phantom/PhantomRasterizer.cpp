#include "phantom/PhantomRasterizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace hepatica::phantom {

namespace {

constexpr int kMaxTissues = 96;
// The shapes are distance-like, not exact distances (blends, tapers,
// lattices): their gradient may exceed 1, so widen the boundary band.
constexpr double kLipschitzSafety = 1.15;
// Blocks of a slice are classified first (quadtree from kRootBlock voxels).
constexpr int kRootBlock = 32;

/// Sub-samples per axis: about 0.4-0.7 mm apart, 2 to 4 per voxel.
int subsamples(double spacing) { return std::clamp(int(std::lround(spacing / 0.6)), 2, 4); }

/// Tissue indices in priority order (fixed capacity: no allocation per block).
struct TissueList {
  int ids[kMaxTissues];
  int count = 0;
  void push(int t) { ids[count++] = t; }
};

class SliceRasterizer {
public:
  SliceRasterizer(const Anatomy& a, const RasterGrid& g) : a_(a), g_(g) {
    if (a.tissues.size() >= size_t(kMaxTissues)) throw std::logic_error("phantom: too many tissues");
    const Vec3& s = g.spacing;
    const int n[3] = {subsamples(s[0]), subsamples(s[1]), subsamples(s[2])};
    double reach = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          offsets_.push_back({((i + 0.5) / n[0] - 0.5) * s[0], ((j + 0.5) / n[1] - 0.5) * s[1],
                              ((k + 0.5) / n[2] - 0.5) * s[2]});
          reach = std::max(reach, norm(offsets_.back()));
        }
    // A voxel needs supersampling only if a surface passes within reach of
    // its sub-samples (not of its corners: they are never sampled).
    margin_ = kLipschitzSafety * reach;
  }

  /// Noise-free HU, label and organ ids of slice k; returns the number of supersampled voxels.
  size_t slice(int k, float* hu, uint8_t* label, uint8_t* organ) const {
    Slice sl{g_.origin[2] + k * g_.spacing[2], hu, label, organ, 0};
    for (int j0 = 0; j0 < g_.size[1]; j0 += kRootBlock)
      for (int i0 = 0; i0 < g_.size[0]; i0 += kRootBlock) {
        const int w = std::min(kRootBlock, g_.size[0] - i0), h = std::min(kRootBlock, g_.size[1] - j0);
        TissueList list;
        for (int t = 0; t < int(a_.tissues.size()); ++t)
          if (overlaps(a_.tissues[t].box, i0, j0, w, h, sl.z)) list.push(t);
        block(i0, j0, w, h, list, sl);
      }
    return sl.supersampled;
  }

private:
  struct Slice {
    double z;
    float* hu;
    uint8_t* label;
    uint8_t* organ;
    size_t supersampled;
  };

  struct Classification {
    int base = -1;        // tissue containing the whole region (-1 = background)
    TissueList uncertain; // higher-priority tissues crossing the region
  };

  bool overlaps(const Box& b, int i0, int j0, int w, int h, double z) const {
    const Vec3& o = g_.origin;
    const Vec3& s = g_.spacing;
    const double m = margin_;
    return z >= b.lo[2] - m && z <= b.hi[2] + m && o[0] + (i0 + w - 1) * s[0] >= b.lo[0] - m &&
           o[0] + i0 * s[0] <= b.hi[0] + m && o[1] + (j0 + h - 1) * s[1] >= b.lo[1] - m &&
           o[1] + j0 * s[1] <= b.hi[1] + m;
  }

  /// A w x h block of voxels: classified at its centre; homogeneous blocks
  /// are filled at once, others split in four with only the tissues that
  /// may still matter, down to single voxels.
  void block(int i0, int j0, int w, int h, const TissueList& list, Slice& sl) const {
    const Vec3& s = g_.spacing;
    const Vec3 c{g_.origin[0] + (i0 + 0.5 * (w - 1)) * s[0], g_.origin[1] + (j0 + 0.5 * (h - 1)) * s[1], sl.z};
    if (w == 1 && h == 1) {
      sl.supersampled += voxel(c, list, sl.hu[index(i0, j0)], sl.label[index(i0, j0)], sl.organ[index(i0, j0)]);
      return;
    }
    const double hx = 0.5 * w * s[0], hy = 0.5 * h * s[1], hz = 0.5 * s[2];
    const double m = kLipschitzSafety * std::sqrt(hx * hx + hy * hy + hz * hz);
    const Classification bc = classify(c, list, m);
    const double liverAtCentre = needsLiver(bc) ? a_.liverEval(c) : -1e9;
    if (bc.uncertain.count == 0 && std::abs(liverAtCentre) > m) {
      fill(i0, j0, w, h, bc.base, liverAtCentre < 0, sl);
      return;
    }
    TissueList reduced = bc.uncertain;
    if (bc.base >= 0) reduced.push(bc.base);
    const int w0 = (w + 1) / 2, h0 = (h + 1) / 2;
    block(i0, j0, w0, h0, reduced, sl);
    if (w > w0) block(i0 + w0, j0, w - w0, h0, reduced, sl);
    if (h > h0) block(i0, j0 + h0, w0, h - h0, reduced, sl);
    if (w > w0 && h > h0) block(i0 + w0, j0 + h0, w - w0, h - h0, reduced, sl);
  }

  size_t index(int i, int j) const { return size_t(j) * g_.size[0] + i; }

  void fill(int i0, int j0, int w, int h, int t, bool inLiver, Slice& sl) const {
    uint8_t l, o;
    labelOf(t, inLiver, l, o);
    const bool field = t >= 0 && a_.tissues[t].field;
    const float value = float(tissueHU(t, {0, 0, 0}));
    for (int j = j0; j < j0 + h; ++j)
      for (int i = i0; i < i0 + w; ++i) {
        const size_t v = index(i, j);
        sl.hu[v] = field ? float(tissueHU(t, {g_.origin[0] + i * g_.spacing[0], g_.origin[1] + j * g_.spacing[1], sl.z}))
                         : value;
        sl.label[v] = l, sl.organ[v] = o;
      }
  }

  /// Tissues of `list` (priority order) that may cover the ball of radius
  /// m around p: the first one containing all of it, and those before it
  /// that cross it.
  Classification classify(const Vec3& p, const TissueList& list, double m) const {
    Classification c;
    for (int n = 0; n < list.count; ++n) {
      const int t = list.ids[n];
      const double d = a_.tissues[t].shape->eval(p);
      if (d < -m) {
        c.base = t; // lower priorities cannot show through
        break;
      }
      if (d <= m) c.uncertain.push(t);
    }
    return c;
  }

  double tissueHU(int t, const Vec3& p) const {
    if (t < 0) return a_.backgroundHU;
    const Tissue& s = a_.tissues[t];
    return s.field ? s.hu + s.field->sample(p) : s.hu;
  }

  /// Label and organ of tissue t at a point where the liver's insideness is known.
  void labelOf(int t, bool inLiver, uint8_t& label, uint8_t& organ) const {
    if (t < 0) {
      label = 0, organ = uint8_t(Organ::Background);
      return;
    }
    const Tissue& s = a_.tissues[t];
    const bool inherit = s.label == LabelMode::InheritLiver;
    label = s.label == LabelMode::Liver || (inherit && inLiver);
    organ = uint8_t(inherit && !inLiver ? s.organOutsideLiver : s.organ);
  }

  bool needsLiver(const Classification& c) const {
    auto inherits = [&](int t) { return t >= 0 && a_.tissues[t].label == LabelMode::InheritLiver; };
    if (inherits(c.base)) return true;
    for (int u = 0; u < c.uncertain.count; ++u)
      if (inherits(c.uncertain.ids[u])) return true;
    return false;
  }

  bool voxel(const Vec3& p, const TissueList& list, float& hu, uint8_t& label, uint8_t& organ) const {
    const Classification c = classify(p, list, margin_);
    // Whether the liver shape contains the voxel matters only for "inherit" tissues.
    int liverState = 1; // -1 outside, 1 inside, 0 uncertain
    if (needsLiver(c)) {
      const double d = a_.liverEval(p);
      liverState = d < -margin_ ? 1 : d > margin_ ? -1 : 0;
    }
    if (c.uncertain.count == 0 && liverState != 0) {
      hu = float(tissueHU(c.base, p));
      labelOf(c.base, liverState > 0, label, organ);
      return false;
    }
    supersample(p, c, liverState, hu, label, organ);
    return true;
  }

  void supersample(const Vec3& p, const Classification& c, int liverState, float& hu, uint8_t& label,
                   uint8_t& organ) const {
    double sum = 0;
    int inLabel = 0;
    int votes[int(Organ::Count)] = {};
    for (const Vec3& o : offsets_) {
      const Vec3 q = add(p, o);
      int top = c.base;
      for (int u = 0; u < c.uncertain.count; ++u)
        if (a_.tissues[c.uncertain.ids[u]].shape->eval(q) < 0) {
          top = c.uncertain.ids[u];
          break;
        }
      bool inLiver = liverState > 0;
      if (liverState == 0 && top >= 0 && a_.tissues[top].label == LabelMode::InheritLiver)
        inLiver = a_.liverEval(q) < 0;
      uint8_t l, org;
      labelOf(top, inLiver, l, org);
      sum += tissueHU(top, q);
      inLabel += l;
      ++votes[org];
    }
    const int n = int(offsets_.size());
    hu = float(sum / n);
    label = 2 * inLabel >= n;
    organ = majorityOrgan(votes, label);
  }

  /// Most frequent organ, restricted to liver organs when the voxel is labelled liver (and vice versa).
  static uint8_t majorityOrgan(const int* votes, bool liver) {
    auto isLiver = [](int o) { return o == int(Organ::Liver) || o == int(Organ::LiverVessel) || o == int(Organ::Tumour); };
    int best = -1, bestVotes = -1;
    for (int o = 0; o < int(Organ::Count); ++o)
      if (isLiver(o) == liver && votes[o] > bestVotes) best = o, bestVotes = votes[o];
    return uint8_t(best);
  }

  const Anatomy& a_;
  const RasterGrid& g_;
  double margin_;
  std::vector<Vec3> offsets_;
};

std::vector<float> gaussianKernel(double sigmaVoxels) {
  const int r = std::max(1, int(std::ceil(3 * sigmaVoxels)));
  std::vector<float> w(2 * r + 1);
  double s = 0;
  for (int i = -r; i <= r; ++i) s += (w[i + r] = float(std::exp(-0.5 * i * i / (sigmaVoxels * sigmaVoxels))));
  for (auto& v : w) v = float(v / s);
  return w;
}

double sumSquares(const std::vector<float>& w) {
  double s = 0;
  for (float v : w) s += double(v) * v;
  return s;
}

/// Correlated noise of one slice: white noise (one mt19937_64 draw per voxel,
/// four 16-bit uniforms summed: Irwin-Hall, made Gaussian by the filter's
/// averaging) filtered with a separable in-plane Gaussian, scaled to sigma.
class SliceNoise {
public:
  SliceNoise(const RasterGrid& g, const RasterSettings& s)
      : nx_(g.size[0]), ny_(g.size[1]), seed_(s.seed),
        wx_(gaussianKernel(std::max(0.3, s.noiseCorrelationMM / g.spacing[0]))),
        wy_(gaussianKernel(std::max(0.3, s.noiseCorrelationMM / g.spacing[1]))) {
    scale_ = s.noiseSigma / std::sqrt(sumSquares(wx_) * sumSquares(wy_));
  }

  void add(int k, float* hu) const {
    const size_t n = size_t(nx_) * ny_;
    // Reused per thread: fresh large allocations cost page faults per slice.
    thread_local std::vector<float> white, tmp, row;
    white.resize(n), tmp.resize(n);
    std::mt19937_64 gen(mixSeed(seed_, 0x5EED0000ull + uint64_t(k)));
    const float mean = 4 * 32767.5f, inv = float(std::sqrt(3.0) / 65536.0);
    for (size_t i = 0; i < n; ++i) {
      const uint64_t r = gen();
      const uint32_t s = uint32_t(r & 0xffff) + uint32_t((r >> 16) & 0xffff) + uint32_t((r >> 32) & 0xffff) +
                         uint32_t(r >> 48);
      white[i] = (float(s) - mean) * inv;
    }
    // Horizontal pass on an edge-padded copy of each row.
    const int rx = int(wx_.size()) / 2, ry = int(wy_.size()) / 2;
    row.resize(size_t(nx_) + 2 * rx);
    for (int j = 0; j < ny_; ++j) {
      const float* in = white.data() + size_t(j) * nx_;
      for (int i = -rx; i < nx_ + rx; ++i) row[i + rx] = in[std::clamp(i, 0, nx_ - 1)];
      float* out = tmp.data() + size_t(j) * nx_;
      for (int i = 0; i < nx_; ++i) {
        float acc = 0;
        for (int t = 0; t <= 2 * rx; ++t) acc += wx_[t] * row[i + t];
        out[i] = acc;
      }
    }
    // Vertical pass, row by row (vectorises over x).
    const float scale = float(scale_);
    for (int j = 0; j < ny_; ++j) {
      float* out = hu + size_t(j) * nx_;
      for (int t = -ry; t <= ry; ++t) {
        const float w = wy_[t + ry] * scale;
        const float* in = tmp.data() + size_t(std::clamp(j + t, 0, ny_ - 1)) * nx_;
        for (int i = 0; i < nx_; ++i) out[i] += w * in[i];
      }
    }
  }

private:
  int nx_, ny_;
  uint64_t seed_;
  std::vector<float> wx_, wy_;
  double scale_;
};

} // namespace

double noiseNeighbourCorrelation(double correlationMM, double spacingMM) {
  const auto w = gaussianKernel(std::max(0.3, correlationMM / spacingMM));
  double lag0 = 0, lag1 = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    lag0 += double(w[i]) * w[i];
    if (i + 1 < w.size()) lag1 += double(w[i]) * w[i + 1];
  }
  return lag1 / lag0;
}

RasterStats rasterize(const Anatomy& anatomy, const RasterGrid& grid, const RasterSettings& settings,
                      const RasterOutput& out, Progress& progress) {
  const int nx = grid.size[0], ny = grid.size[1], nz = grid.size[2];
  const size_t sliceSize = size_t(nx) * ny;
  const SliceRasterizer raster(anatomy, grid);
  const SliceNoise noise(grid, settings);
  const int slab = std::max(1, nz / 32);
  RasterStats stats;
  for (int k0 = 0; k0 < nz; k0 += slab) {
    // Outside the parallel region: report() throws Cancelled.
    progress.report(double(k0) / nz, "Generating phantom slices");
    const int k1 = std::min(nz, k0 + slab);
    size_t super = 0, liver = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : super, liver)
    for (int k = k0; k < k1; ++k) {
      thread_local std::vector<float> hu;
      thread_local std::vector<uint8_t> organ;
      hu.resize(sliceSize);
      if (!out.organs) organ.resize(sliceSize);
      uint8_t* organs = out.organs ? out.organs + k * sliceSize : organ.data();
      uint8_t* label = out.liver + k * sliceSize;
      super += raster.slice(k, hu.data(), label, organs);
      if (settings.noiseSigma > 0) noise.add(k, hu.data());
      int16_t* ct = out.ct + k * sliceSize;
      for (size_t i = 0; i < sliceSize; ++i) {
        ct[i] = int16_t(std::clamp(std::lround(hu[i]), -1024L, 3071L));
        liver += label[i];
      }
    }
    stats.supersampledVoxels += super;
    stats.liverVoxels += liver;
  }
  progress.report(1.0, "Phantom generated");
  return stats;
}

} // namespace hepatica::phantom
