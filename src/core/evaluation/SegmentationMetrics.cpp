#include "evaluation/SegmentationMetrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include "evaluation/DistanceTransform.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Dims = std::array<int, 3>;

int resolveThreads(const EvaluationOptions& options) {
  if (options.threads > 0) return options.threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

/// Axis-aligned voxel box [lo, hi) per axis.
struct Box {
  Dims lo{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  Dims hi{0, 0, 0};
  bool empty() const { return hi[0] <= lo[0]; }
  void add(int i, int j, int k) {
    lo = {std::min(lo[0], i), std::min(lo[1], j), std::min(lo[2], k)};
    hi = {std::max(hi[0], i + 1), std::max(hi[1], j + 1), std::max(hi[2], k + 1)};
  }
  void add(const Box& b) {
    if (b.empty()) return;
    add(b.lo[0], b.lo[1], b.lo[2]);
    add(b.hi[0] - 1, b.hi[1] - 1, b.hi[2] - 1);
  }
};

/// Voxel counts and bounding boxes of both masks.
struct Census {
  std::uint64_t a = 0, b = 0, ab = 0;
  Box boxA, boxB;
};

/// Counts and bounds of one row: counting vectorises; the bounds need the
/// first and last object voxel only.
void censusRow(const std::uint8_t* a, const std::uint8_t* b, int n, int j, int k, Census& c) {
  std::uint32_t na = 0, nb = 0, nab = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t inA = a[i] != 0, inB = b[i] != 0;
    na += inA;
    nb += inB;
    nab += inA & inB;
  }
  auto bounds = [&](const std::uint8_t* m, Box& box) {
    int lo = 0, hi = n - 1;
    while (!m[lo]) ++lo;
    while (!m[hi]) --hi;
    box.add(lo, j, k);
    box.add(hi, j, k);
  };
  if (na) bounds(a, c.boxA);
  if (nb) bounds(b, c.boxB);
  c.a += na;
  c.b += nb;
  c.ab += nab;
}

/// Per slice first, merged in slice order: integer counts, so any thread
/// split gives the same answer.
Census takeCensus(const std::uint8_t* a, const std::uint8_t* b, const Dims& d, int threads) {
  std::vector<Census> perSlice(d[2]);
  const size_t slice = size_t(d[0]) * d[1];
  parallelFor(0, d[2], threads, [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < d[1]; ++j) {
        const size_t row = k * slice + size_t(j) * d[0];
        censusRow(a + row, b + row, d[0], j, k, perSlice[k]);
      }
  });
  Census total;
  for (const Census& c : perSlice) {
    total.a += c.a;
    total.b += c.b;
    total.ab += c.ab;
    total.boxA.add(c.boxA);
    total.boxB.add(c.boxB);
  }
  return total;
}

/// A sub-grid of the image and copies of both masks (0/1) on it.
struct Roi {
  Dims lo{0, 0, 0}, n{0, 0, 0};
  size_t size() const { return size_t(n[0]) * n[1] * n[2]; }
  size_t index(int i, int j, int k) const { return (size_t(k) * n[1] + j) * n[0] + i; }
};

ByteMask cropBinary(const std::uint8_t* mask, const Dims& d, const Roi& roi, int threads) {
  ByteMask out(roi.size());
  parallelFor(0, roi.n[2], threads, [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < roi.n[1]; ++j) {
        const std::uint8_t* src = mask + (size_t(k + roi.lo[2]) * d[1] + (j + roi.lo[1])) * d[0] + roi.lo[0];
        std::uint8_t* dst = out.data() + roi.index(0, j, k);
        for (int i = 0; i < roi.n[0]; ++i) dst[i] = src[i] != 0;
      }
  });
  return out;
}

/// AND of a voxel with its two neighbours along one axis (outside = 0):
/// three such passes give the 3x3x3 erosion, i.e. "all 26 neighbours inside".
/// Masks hold 0/1, so bitwise AND over whole rows vectorises.
void erodeAxis(const ByteMask& in, ByteMask& out, const Roi& roi, int axis, int threads) {
  const int n0 = roi.n[0];
  const size_t stride = axis == 1 ? size_t(n0) : size_t(n0) * roi.n[1];
  parallelFor(0, roi.n[2], threads, [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < roi.n[1]; ++j) {
        const std::uint8_t* c = in.data() + roi.index(0, j, k);
        std::uint8_t* o = out.data() + roi.index(0, j, k);
        if (axis == 0) {
          o[0] = o[n0 - 1] = 0;
          for (int i = 1; i + 1 < n0; ++i) o[i] = c[i - 1] & c[i] & c[i + 1];
          continue;
        }
        const int pos = axis == 1 ? j : k;
        if (pos == 0 || pos + 1 == roi.n[axis]) {
          std::fill(o, o + n0, std::uint8_t(0));
          continue;
        }
        const std::uint8_t *lo = c - stride, *hi = c + stride;
        for (int i = 0; i < n0; ++i) o[i] = lo[i] & c[i] & hi[i];
      }
  });
}

/// Border voxels: object voxels with at least one of their 26 neighbours
/// outside the object. The ROI holds every object voxel, so voxels beyond it
/// (beyond the image or just empty) are outside, as the definition requires.
ByteMask borderOf(const ByteMask& mask, const Roi& roi, int threads) {
  ByteMask e1(mask.size()), e2(mask.size());
  erodeAxis(mask, e1, roi, 0, threads);
  erodeAxis(e1, e2, roi, 1, threads);
  erodeAxis(e2, e1, roi, 2, threads);
  for (size_t p = 0; p < mask.size(); ++p) e1[p] = mask[p] && !e1[p];
  return e1;
}

/// Distances of one side, accumulated per slice and merged in slice order so
/// that the floating-point sums do not depend on the thread split.
struct SideStats {
  std::uint64_t count = 0;
  double sum = 0, sumSquares = 0, maxSquared = -1;
  Dims argMax{-1, -1, -1};

  void merge(const SideStats& s) {
    count += s.count;
    sum += s.sum;
    sumSquares += s.sumSquares;
    if (s.maxSquared > maxSquared) {
      maxSquared = s.maxSquared;
      argMax = s.argMax;
    }
  }
};

/// Calls visit(slice, i, j, k, squaredMm) for every border voxel of `query`
/// (ROI coordinates), slices split over threads.
template <class Visit>
void forEachBorderVoxel(const ByteMask& query, const VoxelBuffer& squaredDistance,
                        const Roi& roi, int threads, Visit visit) {
  parallelFor(0, roi.n[2], threads, [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < roi.n[1]; ++j) {
        const size_t row = roi.index(0, j, k);
        for (int i = 0; i < roi.n[0]; ++i)
          if (query[row + i]) visit(k, i, j, k, squaredDistance[row + i]);
      }
  });
}

SideStats sideStats(const ByteMask& query, const VoxelBuffer& squaredDistance,
                    const Roi& roi, int threads) {
  std::vector<SideStats> perSlice(roi.n[2]);
  forEachBorderVoxel(query, squaredDistance, roi, threads, [&](int slice, int i, int j, int k, double d2) {
    SideStats& s = perSlice[slice];
    ++s.count;
    s.sum += std::sqrt(d2);
    s.sumSquares += d2;
    if (d2 > s.maxSquared) {
      s.maxSquared = d2;
      s.argMax = {i + roi.lo[0], j + roi.lo[1], k + roi.lo[2]};
    }
  });
  SideStats total;
  for (const SideStats& s : perSlice) total.merge(s);
  return total;
}

void validateInput(const std::uint8_t* a, const std::uint8_t* b, const Dims& d, const Vec3& spacing) {
  if (!a || !b) throw std::invalid_argument("evaluateMasks: null mask buffer");
  for (int c = 0; c < 3; ++c) {
    if (d[c] <= 0) throw std::invalid_argument("evaluateMasks: grid dimensions must be positive");
    if (!(spacing[c] > 0) || !std::isfinite(spacing[c]))
      throw std::invalid_argument("evaluateMasks: voxel spacing must be positive and finite");
  }
}

/// The state shared by the metrics and the per-voxel distance listing: ROI,
/// both masks and their borders.
struct Prepared {
  Census census;
  Roi roi;
  ByteMask borderA, borderB;
};

Prepared prepare(const std::uint8_t* a, const std::uint8_t* b, const Dims& d, const Vec3& spacing, int threads,
                 Progress& progress) {
  validateInput(a, b, d, spacing);
  Prepared p;
  p.census = takeCensus(a, b, d, threads);
  if (p.census.a == 0 && p.census.b == 0)
    throw std::invalid_argument("segmentation and reference are both empty: nothing to evaluate");
  progress.report(0.05, "border voxels");
  Box box = p.census.boxA;
  box.add(p.census.boxB);
  p.roi.lo = box.lo;
  for (int c = 0; c < 3; ++c) p.roi.n[c] = box.hi[c] - box.lo[c];
  p.borderA = borderOf(cropBinary(a, d, p.roi, threads), p.roi, threads);
  p.borderB = borderOf(cropBinary(b, d, p.roi, threads), p.roi, threads);
  progress.report(0.15, "border voxels");
  return p;
}

double percentVOE(const Census& c) {
  const double unionCount = double(c.a + c.b - c.ab);
  return 100.0 * (1.0 - double(c.ab) / unionCount);
}

double percentRVD(const Census& c) {
  if (c.b == 0) return kInf;  // |A| > 0 here: infinitely larger than nothing
  return 100.0 * (double(c.a) - double(c.b)) / double(c.b);
}

std::uint64_t countOf(const ByteMask& mask) {
  return std::uint64_t(std::count(mask.begin(), mask.end(), std::uint8_t(1)));
}

std::string describeGrid(const Dims& d, const ImageGeometry& g) {
  std::ostringstream s;
  s.precision(9);
  s << d[0] << "x" << d[1] << "x" << d[2] << " voxels, spacing " << g.spacing[0] << "x" << g.spacing[1] << "x"
    << g.spacing[2] << " mm, origin (" << g.origin[0] << ", " << g.origin[1] << ", " << g.origin[2] << ")";
  return s.str();
}

Dims dimsOf(vtkImageData* image, const char* what) {
  if (!image || !image->GetPointData()->GetScalars())
    throw std::invalid_argument(std::string(what) + " image has no voxel data");
  if (image->GetNumberOfScalarComponents() != 1)
    throw std::invalid_argument(std::string(what) + " image must have one component");
  Dims d;
  image->GetDimensions(d.data());
  return d;
}

} // namespace

double sliverScore(double error, double raterError) {
  const double e = std::abs(error);
  if (!std::isfinite(e)) return 0.0;
  return std::max(100.0 - 25.0 * e / raterError, 0.0);
}

SliverScores sliverScores(double voe, double rvd, double asd, double rmsd, double msd) {
  SliverScores s;
  s.voe = sliverScore(voe, sliver_rater::VOE);
  s.rvd = sliverScore(rvd, sliver_rater::RVD);
  s.asd = sliverScore(asd, sliver_rater::ASD);
  s.rmsd = sliverScore(rmsd, sliver_rater::RMSD);
  s.msd = sliverScore(msd, sliver_rater::MSD);
  s.total = (s.voe + s.rvd + s.asd + s.rmsd + s.msd) / 5.0;
  return s;
}

SegmentationMetrics evaluateMasks(const std::uint8_t* segmentation, const std::uint8_t* reference, const Dims& dims,
                                  const Vec3& spacing, const EvaluationOptions& options, Progress& progress) {
  const int threads = resolveThreads(options);
  Prepared p = prepare(segmentation, reference, dims, spacing, threads, progress);
  SegmentationMetrics m;
  m.segmentationVoxels = p.census.a;
  m.referenceVoxels = p.census.b;
  m.intersectionVoxels = p.census.ab;
  m.segmentationBorderVoxels = countOf(p.borderA);
  m.referenceBorderVoxels = countOf(p.borderB);
  m.voe = percentVOE(p.census);
  m.rvd = percentRVD(p.census);
  if (p.census.a == 0 || p.census.b == 0) {
    m.asd = m.rmsd = m.msd = kInf;
  } else {
    VoxelBuffer d2;
    squaredDistanceTransform(p.borderB, p.roi.n, spacing, threads, d2);
    progress.report(0.55, "distances to the reference");
    const SideStats ab = sideStats(p.borderA, d2, p.roi, threads);
    squaredDistanceTransform(p.borderA, p.roi.n, spacing, threads, d2);
    progress.report(0.95, "distances to the segmentation");
    const SideStats ba = sideStats(p.borderB, d2, p.roi, threads);
    const double n = double(ab.count + ba.count);
    m.asd = (ab.sum + ba.sum) / n;
    m.rmsd = std::sqrt((ab.sumSquares + ba.sumSquares) / n);
    m.msdOnSegmentation = ab.maxSquared >= ba.maxSquared;
    m.msd = std::sqrt(std::max(ab.maxSquared, ba.maxSquared));
    m.msdVoxel = m.msdOnSegmentation ? ab.argMax : ba.argMax;
  }
  m.scores = sliverScores(m.voe, m.rvd, m.asd, m.rmsd, m.msd);
  progress.report(1.0, "done");
  return m;
}

BorderDistances borderDistances(const std::uint8_t* segmentation, const std::uint8_t* reference, const Dims& dims,
                                const Vec3& spacing, const EvaluationOptions& options, Progress& progress) {
  const int threads = resolveThreads(options);
  Prepared p = prepare(segmentation, reference, dims, spacing, threads, progress);
  VoxelBuffer d2(p.roi.size(), kInf);
  auto collect = [&](const ByteMask& query) {
    std::vector<std::vector<BorderDistance>> perSlice(p.roi.n[2]);
    forEachBorderVoxel(query, d2, p.roi, threads, [&](int slice, int i, int j, int k, double sq) {
      perSlice[slice].push_back({{i + p.roi.lo[0], j + p.roi.lo[1], k + p.roi.lo[2]}, std::sqrt(sq)});
    });
    std::vector<BorderDistance> out;
    for (auto& s : perSlice) out.insert(out.end(), s.begin(), s.end());
    return out;
  };
  BorderDistances out;
  if (p.census.b > 0) squaredDistanceTransform(p.borderB, p.roi.n, spacing, threads, d2);
  out.segmentationToReference = collect(p.borderA);
  std::fill(d2.data(), d2.data() + d2.size(), kInf);
  if (p.census.a > 0) squaredDistanceTransform(p.borderA, p.roi.n, spacing, threads, d2);
  out.referenceToSegmentation = collect(p.borderB);
  progress.report(1.0, "done");
  return out;
}

std::vector<std::uint8_t> labelMask(vtkImageData* image, int label) {
  dimsOf(image, "label");
  vtkDataArray* a = image->GetPointData()->GetScalars();
  const vtkIdType n = a->GetNumberOfTuples();
  std::vector<std::uint8_t> out(n);
  switch (a->GetDataType()) {
    vtkTemplateMacro({
      const auto* p = static_cast<const VTK_TT*>(a->GetVoidPointer(0));
      for (vtkIdType i = 0; i < n; ++i)
        out[i] = label == 0 ? p[i] != VTK_TT(0) : double(p[i]) == double(label);
    });
  default: throw std::invalid_argument("unsupported voxel type " + std::string(a->GetDataTypeAsString()));
  }
  return out;
}

void requireSameGrid(const Dims& segDims, const ImageGeometry& segGeom, const Dims& refDims,
                     const ImageGeometry& refGeom) {
  std::string what;
  const double minSpacing = std::min({refGeom.spacing[0], refGeom.spacing[1], refGeom.spacing[2]});
  for (int c = 0; c < 3 && what.empty(); ++c) {
    if (segDims[c] != refDims[c]) what = "dimensions differ";
    else if (std::abs(segGeom.spacing[c] - refGeom.spacing[c]) > 1e-5 * std::abs(refGeom.spacing[c]))
      what = "spacings differ";
    else if (std::abs(segGeom.origin[c] - refGeom.origin[c]) > 1e-3 * minSpacing) what = "origins differ";
    for (int r = 0; r < 3 && what.empty(); ++r)
      if (std::abs(segGeom.direction[r][c] - refGeom.direction[r][c]) > 1e-5) what = "directions differ";
  }
  if (!what.empty())
    throw std::invalid_argument("segmentation and reference are on different grids (" + what + "): segmentation " +
                                describeGrid(segDims, segGeom) + "; reference " + describeGrid(refDims, refGeom) +
                                " (resample one onto the other first)");
}

SegmentationMetrics evaluateMasks(vtkImageData* segmentation, const ImageGeometry& segmentationGeometry,
                                  vtkImageData* reference, const ImageGeometry& referenceGeometry,
                                  const EvaluationOptions& options, Progress& progress) {
  const Dims sd = dimsOf(segmentation, "segmentation"), rd = dimsOf(reference, "reference");
  requireSameGrid(sd, segmentationGeometry, rd, referenceGeometry);
  // Binary unsigned char images are used in place; anything else is thresholded into a copy.
  auto buffer = [](vtkImageData* image, std::vector<std::uint8_t>& storage) -> const std::uint8_t* {
    if (image->GetScalarType() == VTK_UNSIGNED_CHAR) return static_cast<const std::uint8_t*>(image->GetScalarPointer());
    storage = labelMask(image, 0);
    return storage.data();
  };
  std::vector<std::uint8_t> segStorage, refStorage;
  return evaluateMasks(buffer(segmentation, segStorage), buffer(reference, refStorage), sd,
                       segmentationGeometry.spacing, options, progress);
}

SegmentationMetrics evaluateSegmentation(const SegmentationNode& segmentation, const std::string& segmentId,
                                         const SegmentationNode& reference, const std::string& referenceId,
                                         const EvaluationOptions& options, Progress& progress) {
  auto maskOf = [](const SegmentationNode& node, const std::string& id, const char* what) {
    auto mask = node.hasGrid() ? node.segmentMask(id) : nullptr;
    if (!mask)
      throw std::invalid_argument(std::string(what) + " '" + node.name() + "' has no segment '" + id + "'");
    return mask;
  };
  auto seg = maskOf(segmentation, segmentId, "segmentation");
  auto ref = maskOf(reference, referenceId, "reference");
  return evaluateMasks(seg, segmentation.geometry(), ref, reference.geometry(), options, progress);
}

SegmentationMetrics evaluateLabelVolumes(const VolumeNode& segmentation, int segmentationLabel,
                                         const VolumeNode& reference, int referenceLabel,
                                         const EvaluationOptions& options, Progress& progress) {
  const Dims sd = dimsOf(segmentation.imageData(), "segmentation");
  const Dims rd = dimsOf(reference.imageData(), "reference");
  requireSameGrid(sd, segmentation.geometry(), rd, reference.geometry());
  const auto seg = labelMask(segmentation.imageData(), segmentationLabel);
  const auto ref = labelMask(reference.imageData(), referenceLabel);
  return evaluateMasks(seg.data(), ref.data(), sd, segmentation.geometry().spacing, options, progress);
}

} // namespace hepatica
