#include "editing/SegmentEditing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <vtkImageData.h>

#include "editing/LabelRegion.h"
#include "editing/VoxelChange.h"
#include "scene/SegmentationNode.h"

namespace hepatica {

namespace {

using V3 = std::array<double, 3>;

double dot3(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 sub3(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross3(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 normalized(const V3& a) {
  const double n = std::sqrt(dot3(a, a));
  if (n == 0) throw std::invalid_argument("plane normal must not be zero");
  return {a[0] / n, a[1] / n, a[2] / n};
}

// The segment's layer and label, and the grid, resolved once per edit. Edits
// work in the grid frame: q = spacing * index (mm along the grid's axes), in
// which distances are those of LPS because the direction is orthonormal.
struct Target {
  SegmentationNode& node;
  vtkImageData* layer;
  int layerIndex;
  unsigned char* voxels;
  unsigned char label;
  int dims[3];
  V3 spacing;

  Target(SegmentationNode& n, const std::string& id) : node(n) {
    const Segment* s = n.segment(id);
    if (!s) throw std::invalid_argument("no segment '" + id + "' in " + n.name());
    if (!n.hasGrid()) throw std::invalid_argument("segmentation '" + n.name() + "' has no grid");
    layerIndex = s->layer;
    layer = n.layer(s->layer);
    voxels = static_cast<unsigned char*>(layer->GetScalarPointer());
    label = static_cast<unsigned char>(s->labelValue);
    n.dimensions(dims);
    spacing = n.geometry().spacing;
  }
  V3 toGrid(const Vec3& lps) const {
    const Vec3 idx = node.geometry().physicalToIndex(lps);
    return {idx[0] * spacing[0], idx[1] * spacing[1], idx[2] * spacing[2]};
  }
  V3 directionToGrid(const Vec3& lpsDirection) const {
    const Mat3& D = node.geometry().direction; // columns = axes
    V3 out{};
    for (int a = 0; a < 3; ++a) out[a] = D[0][a] * lpsDirection[0] + D[1][a] * lpsDirection[1] + D[2][a] * lpsDirection[2];
    return out;
  }
  size_t index(int i, int j, int k) const { return (size_t(k) * dims[1] + j) * dims[0] + i; }
  // Half the extent of a voxel along a (grid-frame) unit normal.
  double halfThickness(const V3& n) const {
    return 0.5 * (std::abs(n[0]) * spacing[0] + std::abs(n[1]) * spacing[1] + std::abs(n[2]) * spacing[2]) + 1e-6;
  }
};

// Applies the action to one voxel and grows the result.
struct Writer {
  Target& t;
  EditAction action;
  VoxelChangeRecorder* recorder;
  EditResult result;
  Writer(Target& target, EditAction a, VoxelChangeRecorder* rec = nullptr) : t(target), action(a), recorder(rec) {
    if (rec && &rec->node() != &t.node) throw std::invalid_argument("the change recorder belongs to another segmentation");
    result.box = Box{{t.dims[0], t.dims[1], t.dims[2]}, {0, 0, 0}};
  }
  void apply(int i, int j, int k) {
    const size_t index = t.index(i, j, k);
    unsigned char& v = t.voxels[index];
    if ((action == EditAction::Paint) == (v == t.label)) return;
    if (recorder) recorder->aboutToWrite(t.layerIndex, index);
    v = action == EditAction::Paint ? t.label : 0;
    ++result.changed;
    Box& b = result.box;
    b.lo = {std::min(b.lo[0], i), std::min(b.lo[1], j), std::min(b.lo[2], k)};
    b.hi = {std::max(b.hi[0], i + 1), std::max(b.hi[1], j + 1), std::max(b.hi[2], k + 1)};
  }
  EditResult finish() {
    if (result.changed == 0) {
      result.box = Box{};
      return result;
    }
    t.layer->Modified();
    t.node.Modified();
    return result;
  }
};

// Integer i in [0, n) with lo <= a + b i <= hi.
void clipRange(double a, double b, double lo, double hi, int n, int& first, int& last) {
  if (b == 0) {
    if (a < lo || a > hi) first = 0, last = -1;
    return;
  }
  double t0 = (lo - a) / b, t1 = (hi - a) / b;
  if (t0 > t1) std::swap(t0, t1);
  first = std::max(first, static_cast<int>(std::ceil(t0 - 1e-9)));
  last = std::min(last, static_cast<int>(std::floor(t1 + 1e-9)));
  last = std::min(last, n - 1);
}

// The polygon rasterised on its plane (even-odd rule at pixel centres).
class PolygonRaster {
public:
  PolygonRaster(const std::vector<std::array<double, 2>>& pts, double pixel) {
    xmin_ = xmax_ = pts[0][0];
    ymin_ = ymax_ = pts[0][1];
    for (auto& p : pts) {
      xmin_ = std::min(xmin_, p[0]), xmax_ = std::max(xmax_, p[0]);
      ymin_ = std::min(ymin_, p[1]), ymax_ = std::max(ymax_, p[1]);
    }
    constexpr int kMaxPixels = 4096;
    h_ = std::max({pixel, (xmax_ - xmin_) / kMaxPixels, (ymax_ - ymin_) / kMaxPixels, 1e-9});
    nx_ = static_cast<int>(std::ceil((xmax_ - xmin_) / h_)) + 1;
    ny_ = static_cast<int>(std::ceil((ymax_ - ymin_) / h_)) + 1;
    inside_.assign(size_t(nx_) * ny_, 0);
    std::vector<double> xs;
    for (int r = 0; r < ny_; ++r) {
      const double y = ymin_ + (r + 0.5) * h_;
      xs.clear();
      for (size_t e = 0; e < pts.size(); ++e) {
        const auto& a = pts[e];
        const auto& b = pts[(e + 1) % pts.size()];
        if ((a[1] <= y) == (b[1] <= y)) continue; // half-open rule: no double counts at vertices
        xs.push_back(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
      }
      std::sort(xs.begin(), xs.end());
      for (size_t c = 0; c + 1 < xs.size(); c += 2) {
        const int c0 = std::max(0, static_cast<int>(std::ceil((xs[c] - xmin_) / h_ - 0.5)));
        const int c1 = std::min(nx_ - 1, static_cast<int>(std::ceil((xs[c + 1] - xmin_) / h_ - 0.5)) - 1);
        for (int col = c0; col <= c1; ++col) inside_[size_t(r) * nx_ + col] = 1;
      }
    }
  }
  bool contains(double x, double y) const {
    const double fx = (x - xmin_) / h_, fy = (y - ymin_) / h_;
    if (fx < 0 || fy < 0) return false;
    const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
    return cx < nx_ && cy < ny_ && inside_[size_t(cy) * nx_ + cx];
  }
  double xmin() const { return xmin_; }
  double xmax() const { return xmax_; }
  double ymin() const { return ymin_; }
  double ymax() const { return ymax_; }

private:
  double xmin_, xmax_, ymin_, ymax_, h_;
  int nx_, ny_;
  std::vector<unsigned char> inside_;
};

// Unit in-plane axes for a unit normal.
void planeAxes(const V3& n, V3& u, V3& v) {
  int least = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(n[a]) < std::abs(n[least])) least = a;
  V3 e{0, 0, 0};
  e[least] = 1;
  u = normalized(cross3(n, e));
  v = cross3(n, u);
}

// 6-connected components of the segment inside its bounding box.
class Islands {
public:
  explicit Islands(Target& t) : t_(t) {
    box_ = labelBounds(t.layer, t.label);
    if (box_.empty()) return;
  }
  /// Labels every island (the constructor only finds the bounding box).
  void findAll() {
    if (box_.empty()) return;
    visited_.assign(box_.voxels(), 0);
    Target& t = t_;
    for (int k = box_.lo[2]; k < box_.hi[2]; ++k)
      for (int j = box_.lo[1]; j < box_.hi[1]; ++j)
        for (int i = box_.lo[0]; i < box_.hi[0]; ++i)
          if (t.voxels[t.index(i, j, k)] == t.label && !visited_[local(i, j, k)])
            islands_.push_back({{i, j, k}, flood({i, j, k}, nullptr)});
  }
  struct Island {
    std::array<int, 3> seed;
    size_t size;
  };
  const std::vector<Island>& islands() const { return islands_; }

  /// Visits the island of `seed`; with a writer, erases it.
  size_t flood(const std::array<int, 3>& seed, Writer* erase) {
    std::vector<std::array<int, 3>> stack{seed};
    if (!erase) visited_[local(seed[0], seed[1], seed[2])] = 1;
    else erase->apply(seed[0], seed[1], seed[2]);
    size_t count = 0;
    static const int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    while (!stack.empty()) {
      const auto p = stack.back();
      stack.pop_back();
      ++count;
      for (const auto& s : step) {
        const int i = p[0] + s[0], j = p[1] + s[1], k = p[2] + s[2];
        if (i < box_.lo[0] || j < box_.lo[1] || k < box_.lo[2] || i >= box_.hi[0] || j >= box_.hi[1] || k >= box_.hi[2])
          continue;
        if (t_.voxels[t_.index(i, j, k)] != t_.label) continue;
        if (erase) {
          erase->apply(i, j, k); // erased voxels no longer match: visited
        } else {
          unsigned char& seen = visited_[local(i, j, k)];
          if (seen) continue;
          seen = 1;
        }
        stack.push_back({i, j, k});
      }
    }
    return count;
  }

private:
  size_t local(int i, int j, int k) const {
    return (size_t(k - box_.lo[2]) * box_.size(1) + (j - box_.lo[1])) * box_.size(0) + (i - box_.lo[0]);
  }
  Target& t_;
  Box box_;
  std::vector<unsigned char> visited_;
  std::vector<Island> islands_;
};

} // namespace

EditResult paintBrush(SegmentationNode& node, const std::string& segmentId, const Vec3& from, const Vec3& to,
                      double radiusMM, BrushShape shape, const Vec3& planeNormal, EditAction action,
                      VoxelChangeRecorder* recorder) {
  Target t(node, segmentId);
  const double minSpacing = std::min({t.spacing[0], t.spacing[1], t.spacing[2]});
  const double r = std::max(radiusMM, 0.5 * minSpacing);
  const V3 a = t.toGrid(from), b = t.toGrid(to);
  const V3 ab = sub3(b, a);
  const double ab2 = dot3(ab, ab);
  const bool disc = shape == BrushShape::Disc;
  const V3 n = disc ? normalized(t.directionToGrid(planeNormal)) : V3{0, 0, 1};
  const double half = t.halfThickness(n);
  int lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = std::max(0, static_cast<int>(std::floor((std::min(a[c], b[c]) - r) / t.spacing[c])));
    hi[c] = std::min(t.dims[c] - 1, static_cast<int>(std::ceil((std::max(a[c], b[c]) + r) / t.spacing[c])));
  }
  Writer w(t, action, recorder);
  const double r2 = r * r * (1 + 1e-9);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const V3 q{i * t.spacing[0], j * t.spacing[1], k * t.spacing[2]};
        const V3 qa = sub3(q, a);
        const double s = ab2 > 0 ? std::clamp(dot3(qa, ab) / ab2, 0.0, 1.0) : 0.0;
        const V3 d{qa[0] - s * ab[0], qa[1] - s * ab[1], qa[2] - s * ab[2]};
        double d2 = dot3(d, d);
        if (disc) {
          const double off = dot3(qa, n); // both ends lie on the plane
          if (std::abs(off) > half) continue;
          d2 -= dot3(d, n) * dot3(d, n);
        }
        if (d2 <= r2) w.apply(i, j, k);
      }
  return w.finish();
}

EditResult editPolygon(SegmentationNode& node, const std::string& segmentId, const std::vector<Vec3>& polygon,
                       const Vec3& planeNormal, PolygonRegion region, PolygonExtent extent, EditAction action,
                       VoxelChangeRecorder* recorder) {
  Target t(node, segmentId);
  Writer w(t, action, recorder);
  if (polygon.size() < 3) return w.finish();
  const V3 n = normalized(t.directionToGrid(planeNormal));
  V3 u, v;
  planeAxes(n, u, v);
  std::vector<std::array<double, 2>> pts;
  double w0 = 0;
  for (const Vec3& p : polygon) {
    const V3 q = t.toGrid(p);
    pts.push_back({dot3(q, u), dot3(q, v)});
    w0 += dot3(q, n) / polygon.size();
  }
  const double minSpacing = std::min({t.spacing[0], t.spacing[1], t.spacing[2]});
  const PolygonRaster raster(pts, minSpacing / 4);
  const bool slice = extent == PolygonExtent::Slice, inside = region == PolygonRegion::Inside;
  const double half = t.halfThickness(n);
  const double s0 = t.spacing[0];
  for (int k = 0; k < t.dims[2]; ++k)
    for (int j = 0; j < t.dims[1]; ++j) {
      // Along a grid row every plane coordinate is linear in i: clip the row
      // to the slab and (inside) to the polygon's bounding box first.
      const V3 q0{0, j * t.spacing[1], k * t.spacing[2]};
      const double x0 = dot3(q0, u), y0 = dot3(q0, v), z0 = dot3(q0, n) - w0;
      int first = 0, last = t.dims[0] - 1;
      if (slice) clipRange(z0, n[0] * s0, -half, half, t.dims[0], first, last);
      if (inside) {
        clipRange(x0, u[0] * s0, raster.xmin(), raster.xmax(), t.dims[0], first, last);
        clipRange(y0, v[0] * s0, raster.ymin(), raster.ymax(), t.dims[0], first, last);
      }
      for (int i = first; i <= last; ++i)
        if (raster.contains(x0 + u[0] * s0 * i, y0 + v[0] * s0 * i) == inside) w.apply(i, j, k);
    }
  return w.finish();
}

EditResult removeIsland(SegmentationNode& node, const std::string& segmentId, const std::array<int, 3>& voxel,
                        VoxelChangeRecorder* recorder) {
  Target t(node, segmentId);
  Writer w(t, EditAction::Erase, recorder);
  for (int a = 0; a < 3; ++a)
    if (voxel[a] < 0 || voxel[a] >= t.dims[a]) return w.finish();
  if (t.voxels[t.index(voxel[0], voxel[1], voxel[2])] != t.label) return w.finish();
  Islands(t).flood(voxel, &w);
  return w.finish();
}

EditResult keepLargestIsland(SegmentationNode& node, const std::string& segmentId, VoxelChangeRecorder* recorder) {
  Target t(node, segmentId);
  Writer w(t, EditAction::Erase, recorder);
  Islands islands(t);
  islands.findAll();
  const auto& list = islands.islands();
  if (list.size() > 1) {
    size_t largest = 0;
    for (size_t c = 1; c < list.size(); ++c)
      if (list[c].size > list[largest].size) largest = c;
    for (size_t c = 0; c < list.size(); ++c)
      if (c != largest) islands.flood(list[c].seed, &w);
  }
  return w.finish();
}

std::optional<EditResult> replaceSegmentVoxels(SegmentationNode& node, const std::string& segmentId, const Mask& mask,
                                               VoxelChangeRecorder* recorder) {
  Target t(node, segmentId);
  if (mask.nx != t.dims[0] || mask.ny != t.dims[1] || mask.nz != t.dims[2])
    throw std::invalid_argument("mask grid differs from the grid of segmentation '" + node.name() + "'");
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask.data[i] && t.voxels[i] != 0 && t.voxels[i] != t.label) return std::nullopt;
  Writer w(t, EditAction::Paint, recorder);
  for (int k = 0; k < t.dims[2]; ++k)
    for (int j = 0; j < t.dims[1]; ++j)
      for (int i = 0; i < t.dims[0]; ++i) {
        w.action = mask.data[t.index(i, j, k)] ? EditAction::Paint : EditAction::Erase;
        w.apply(i, j, k);
      }
  return w.finish();
}

int countIslands(const SegmentationNode& node, const std::string& segmentId) {
  Target t(const_cast<SegmentationNode&>(node), segmentId);
  Islands islands(t);
  islands.findAll();
  return static_cast<int>(islands.islands().size());
}

bool voxelAt(const SegmentationNode& node, const Vec3& lps, std::array<int, 3>& ijk) {
  if (!node.hasGrid()) return false;
  int dims[3];
  node.dimensions(dims);
  const Vec3 idx = node.geometry().physicalToIndex(lps);
  for (int a = 0; a < 3; ++a) {
    ijk[a] = static_cast<int>(std::lround(idx[a]));
    if (ijk[a] < 0 || ijk[a] >= dims[a]) return false;
  }
  return true;
}

} // namespace hepatica
