#include "phantom/VesselTree.h"

#include <algorithm>
#include <cmath>

namespace hepatica::phantom {

namespace {

constexpr double kMinRadius = 1.5;
constexpr size_t kMaxSegmentsPerTree = 1200;

struct Grower {
  const LiverModel& liver;
  std::mt19937_64 rng;
  std::vector<VesselSegment>& out;
  VesselKind kind;
  size_t count = 0;

  double uniform(double lo, double hi) { return phantom::uniform(rng, lo, hi); }

  Vec3 inwardGradient(const Vec3& p) const {
    const double e = 1.0;
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      Vec3 p1 = p, p0 = p;
      p1[a] += e, p0[a] -= e;
      g[a] = (liver.eval(p1) - liver.eval(p0)) / (2 * e);
    }
    return g;
  }

  static Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
    // Rodrigues' formula.
    const double c = std::cos(angle), s = std::sin(angle);
    return add(add(mul(v, c), mul(cross(axis, v), s)), mul(axis, dot(axis, v) * (1 - c)));
  }

  Vec3 randomPerpendicular(const Vec3& d) {
    const Vec3 u{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    Vec3 c = cross(d, u);
    if (norm(c) < 1e-6) c = cross(d, {0, 0, 1});
    return normalized(c);
  }

  bool fits(const Vec3& p, double r) const { return liver.eval(p) < -(r + 1.5); }

  /// One segment from a, then its children; `tail` counts the segments a
  /// minimum-radius twig may still add.
  void grow(const Vec3& a, Vec3 dir, double r, int depth, int tail = 3) {
    if (count >= kMaxSegmentsPerTree || depth > 24 || tail <= 0) return;
    double length = std::clamp(r * uniform(4.0, 7.0), 5.0, 26.0);
    const double rb = std::max(kMinRadius, r * 0.94);
    for (int attempt = 0; attempt < 12; ++attempt) {
      Vec3 d = dir;
      if (attempt > 0) d = rotate(dir, randomPerpendicular(dir), uniform(0.1, 0.35) * (1 + attempt / 3));
      if (attempt % 4 == 3) length = std::max(4.0, length * 0.7); // squeeze into thin parts
      // Pull away from the surface so that branches fill the parenchyma.
      d = normalized(sub(d, mul(inwardGradient(a), 0.5)));
      const Vec3 b = add(a, mul(d, length));
      if (!fits(b, rb) || !fits(add(a, mul(d, length * 0.5)), r)) continue;
      out.push_back({a, b, r, rb, kind, depth, true});
      ++count;
      branch(b, d, rb, depth, tail);
      return;
    }
  }

  void branch(const Vec3& p, const Vec3& dir, double r, int depth, int tail) {
    const Vec3 axis = randomPerpendicular(dir);
    if (r < 1.25 * kMinRadius) { // a twig: a few more thin segments, gently bending
      grow(p, rotate(dir, axis, uniform(-0.3, 0.3)), kMinRadius, depth + 1, tail - 1);
      return;
    }
    // Murray's law r^3 = r1^3 + r2^3 with a random asymmetry; children are
    // clamped to the minimum radius so that thin vessels still branch.
    const double alpha = uniform(0.5, 0.95);
    const double r1 = std::max(kMinRadius, r / std::cbrt(1 + alpha * alpha * alpha));
    const double r2 = std::max(kMinRadius, alpha * r1);
    const double t1 = uniform(0.25, 0.5) * (1.1 - alpha * 0.6), t2 = uniform(0.55, 0.95);
    grow(p, rotate(dir, axis, t1), r1, depth + 1);
    grow(p, rotate(dir, axis, -t2), r2, depth + 1);
  }
};

} // namespace

std::vector<VesselSegment> growVesselTrees(const LiverModel& liver, const VesselRoots& roots, uint64_t seed) {
  std::vector<VesselSegment> out;
  // Portal vein: extrahepatic trunk to the hilum, then right and left branches.
  {
    Grower g{liver, std::mt19937_64(mixSeed(seed, 201)), out, VesselKind::Portal};
    out.push_back({roots.portalStart, liver.hilum, 6.5, 6.0, VesselKind::Portal, 0, false});
    g.grow(liver.hilum, normalized(sub(liver.rightLobe, liver.hilum)), 5.5, 1);
    g.grow(liver.hilum, normalized(sub(liver.leftLobe, liver.hilum)), 4.5, 1);
  }
  // Hepatic veins: right, middle and left, fanning out downwards from the IVC.
  {
    Grower g{liver, std::mt19937_64(mixSeed(seed, 202)), out, VesselKind::Hepatic};
    const Vec3& c = roots.hepaticConfluence;
    const Vec3 targets[3] = {{liver.rightLobe[0] - 15, liver.rightLobe[1], liver.rightLobe[2] - 10},
                             {-35, -40, c[2] - 45},
                             {liver.leftLobe[0], liver.leftLobe[1], liver.leftLobe[2] - 10}};
    const double radius[3] = {6.0, 5.5, 5.0};
    for (int v = 0; v < 3; ++v) {
      const Vec3 d = normalized(sub(targets[v], c));
      // The stem crosses the IVC wall, so it is placed without the inside test.
      const Vec3 start = add(c, mul(d, 16.0));
      out.push_back({c, start, radius[v], radius[v] * 0.95, VesselKind::Hepatic, 0, false});
      g.grow(start, d, radius[v] * 0.95, 1);
    }
  }
  return out;
}

VesselField::VesselField(const std::vector<VesselSegment>& segments, VesselKind kind, double cap) : cap_(cap) {
  for (auto& s : segments)
    if (s.kind == kind) segs_.push_back({s.a, s.b, s.ra, s.rb});
  if (segs_.empty()) return;
  auto segBox = [&](const Seg& s) {
    Box b{s.a, s.a};
    for (int a = 0; a < 3; ++a) b.lo[a] = std::min(s.a[a], s.b[a]), b.hi[a] = std::max(s.a[a], s.b[a]);
    return b.inflated(std::max(s.ra, s.rb) + cap_);
  };
  box_ = segBox(segs_[0]);
  for (auto& s : segs_) box_ = box_.merged(segBox(s));
  for (int a = 0; a < 3; ++a) n_[a] = std::max(1, int(std::ceil((box_.hi[a] - box_.lo[a]) / cell_)));
  const size_t cells = size_t(n_[0]) * n_[1] * n_[2];
  std::vector<std::vector<uint32_t>> lists(cells);
  for (uint32_t i = 0; i < segs_.size(); ++i) {
    const Box b = segBox(segs_[i]);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(int((b.lo[a] - box_.lo[a]) / cell_), 0, n_[a] - 1);
      hi[a] = std::clamp(int((b.hi[a] - box_.lo[a]) / cell_), 0, n_[a] - 1);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int c = lo[0]; c <= hi[0]; ++c) lists[(size_t(k) * n_[1] + j) * n_[0] + c].push_back(i);
  }
  cellStart_.resize(cells + 1, 0);
  for (size_t c = 0; c < cells; ++c) cellStart_[c + 1] = cellStart_[c] + uint32_t(lists[c].size());
  cellItems_.reserve(cellStart_.back());
  for (auto& l : lists) cellItems_.insert(cellItems_.end(), l.begin(), l.end());
}

double VesselField::eval(const Vec3& p) const {
  // Segments not listed in p's cell are farther than cap_ (boxes were inflated by it).
  if (segs_.empty() || !box_.contains(p)) return cap_;
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = std::min(int((p[a] - box_.lo[a]) / cell_), n_[a] - 1);
  const size_t cell = (size_t(c[2]) * n_[1] + c[1]) * n_[0] + c[0];
  double d = cap_;
  for (uint32_t i = cellStart_[cell]; i < cellStart_[cell + 1]; ++i) {
    const Seg& s = segs_[cellItems_[i]];
    d = std::min(d, tubeDistance(p, s.a, s.b, s.ra, s.rb));
  }
  return d;
}

} // namespace hepatica::phantom
