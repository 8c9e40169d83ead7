// SLIVER07 metrics against analytically known answers and against a
// brute-force implementation of the definition (docs/evaluation.md).
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "EvaluationTestUtil.h"
#include "evaluation/SegmentationMetrics.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

SegmentationMetrics evaluate(const MaskGrid& g, const std::vector<std::uint8_t>& seg,
                             const std::vector<std::uint8_t>& ref, int threads = 2) {
  EvaluationOptions o;
  o.threads = threads;
  return evaluateMasks(seg.data(), ref.data(), g.dims, g.spacing, o);
}

/// One side's border distances of cube [0,n)^3 against the same cube shifted
/// by k voxels (1 <= k <= n-2) along `axis` (both sides are mirror images, so
/// they have the same distances). Derivation (docs/evaluation.md): the
/// border of a box is its surface shell. With a = shift axis and u, v the
/// others, a shell voxel of A
///   - on the face c_a = 0 lies k voxels before B: distance k s_a (n^2 voxels);
///   - on the ring c_a = j, 1 <= j < k, lies k-j before B: (k-j) s_a (4(n-1) each);
///   - inside the face c_a = n-1 ((n-2)^2 voxels) lies inside B; its nearest
///     shell voxel of B is straight across the nearest face of B:
///     min(k s_a, (n-1-k) s_a, min(c_u, n-1-c_u) s_u, min(c_v, n-1-c_v) s_v);
///   - everywhere else on B's shell itself: 0.
std::vector<double> shiftedCubeSide(int n, int k, int axis, const Vec3& s) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  std::vector<double> d(size_t(n) * n, k * s[axis]);
  for (int j = 1; j < k; ++j) d.insert(d.end(), size_t(4) * (n - 1), (k - j) * s[axis]);
  for (int cu = 1; cu <= n - 2; ++cu)
    for (int cv = 1; cv <= n - 2; ++cv)
      d.push_back(std::min({k * s[axis], (n - 1 - k) * s[axis], std::min(cu, n - 1 - cu) * s[u],
                            std::min(cv, n - 1 - cv) * s[v]}));
  const size_t shell = size_t(n) * n * n - size_t(n - 2) * (n - 2) * (n - 2);
  d.resize(shell, 0.0);
  return d;
}

void expectSameDistances(const std::vector<BorderDistance>& fast, const std::vector<Dims>& border,
                         const std::vector<double>& brute) {
  ASSERT_EQ(fast.size(), border.size());
  for (size_t i = 0; i < fast.size(); ++i) {
    ASSERT_EQ(fast[i].ijk, border[i]) << i;
    ASSERT_NEAR(fast[i].mm, brute[i], 1e-9) << "voxel " << border[i][0] << "," << border[i][1] << "," << border[i][2];
  }
}

/// Fast and brute-force per-voxel distances agree, and so do the metrics.
void crossCheck(const MaskGrid& g, const std::vector<std::uint8_t>& seg, const std::vector<std::uint8_t>& ref) {
  EvaluationOptions o;
  o.threads = 2;
  const BorderDistances fast = borderDistances(seg.data(), ref.data(), g.dims, g.spacing, o);
  const auto borderA = bruteBorder(g, seg), borderB = bruteBorder(g, ref);
  const auto ab = bruteNearest(g, borderA, borderB), ba = bruteNearest(g, borderB, borderA);
  expectSameDistances(fast.segmentationToReference, borderA, ab);
  expectSameDistances(fast.referenceToSegmentation, borderB, ba);
  const PooledStats expected = pooled(ab, ba);
  const SegmentationMetrics m = evaluate(g, seg, ref);
  EXPECT_NEAR(m.asd, expected.asd, 1e-9);
  EXPECT_NEAR(m.rmsd, expected.rmsd, 1e-9);
  EXPECT_NEAR(m.msd, expected.msd, 1e-9);
  EXPECT_EQ(m.segmentationBorderVoxels, borderA.size());
  EXPECT_EQ(m.referenceBorderVoxels, borderB.size());
}

vtkSmartPointer<vtkImageData> imageOf(const MaskGrid& g, const std::vector<std::uint8_t>& m) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(g.dims[0], g.dims[1], g.dims[2]);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::copy(m.begin(), m.end(), static_cast<std::uint8_t*>(img->GetScalarPointer()));
  return img;
}

ImageGeometry geometryOf(const MaskGrid& g) {
  ImageGeometry geo;
  geo.spacing = g.spacing;
  geo.origin = {-120.5, 33.25, -900};
  return geo;
}

} // namespace

TEST(SliverScore, RaterErrorScores75AndClampsAtZero) {
  EXPECT_DOUBLE_EQ(sliverScore(6.4, sliver_rater::VOE), 75.0);
  EXPECT_DOUBLE_EQ(sliverScore(4.7, sliver_rater::RVD), 75.0);
  EXPECT_DOUBLE_EQ(sliverScore(-4.7, sliver_rater::RVD), 75.0);  // |RVD|
  EXPECT_DOUBLE_EQ(sliverScore(1.0, sliver_rater::ASD), 75.0);
  EXPECT_DOUBLE_EQ(sliverScore(1.8, sliver_rater::RMSD), 75.0);
  EXPECT_DOUBLE_EQ(sliverScore(19.0, sliver_rater::MSD), 75.0);
  EXPECT_DOUBLE_EQ(sliverScore(0.0, sliver_rater::ASD), 100.0);
  EXPECT_DOUBLE_EQ(sliverScore(2.0, sliver_rater::ASD), 50.0);
  EXPECT_DOUBLE_EQ(sliverScore(4.0, sliver_rater::ASD), 0.0);
  EXPECT_DOUBLE_EQ(sliverScore(7.5, sliver_rater::ASD), 0.0);
  EXPECT_DOUBLE_EQ(sliverScore(kInf, sliver_rater::MSD), 0.0);
  EXPECT_DOUBLE_EQ(sliverScore(std::nan(""), sliver_rater::MSD), 0.0);

  const SliverScores s = sliverScores(6.4, -4.7, 1.0, 1.8, 19.0);
  EXPECT_DOUBLE_EQ(s.total, 75.0);
  const SliverScores t = sliverScores(0.0, 0.0, 0.5, 1.8, 38.0);  // 100, 100, 87.5, 75, 50
  EXPECT_DOUBLE_EQ(t.asd, 87.5);
  EXPECT_DOUBLE_EQ(t.msd, 50.0);
  EXPECT_DOUBLE_EQ(t.total, (100 + 100 + 87.5 + 75 + 50) / 5.0);
}

TEST(SegmentationMetrics, IdenticalMasksAreAllZeroAndScore100) {
  MaskGrid g{{40, 30, 12}, {0.7, 0.8, 2.5}};
  const auto m = sphereMask(g, {14, 12, 15}, 9.0);
  const SegmentationMetrics r = evaluate(g, m, m);
  EXPECT_EQ(r.voe, 0.0);
  EXPECT_EQ(r.rvd, 0.0);
  EXPECT_EQ(r.asd, 0.0);
  EXPECT_EQ(r.rmsd, 0.0);
  EXPECT_EQ(r.msd, 0.0);
  EXPECT_EQ(r.scores.total, 100.0);
  EXPECT_EQ(r.scores.voe, 100.0);
  EXPECT_EQ(r.scores.msd, 100.0);
  EXPECT_GT(r.segmentationBorderVoxels, 0u);
}

TEST(SegmentationMetrics, BorderUses26Neighbours) {
  MaskGrid g{{9, 9, 9}, {1, 1, 1}};
  EXPECT_EQ(evaluate(g, boxMask(g, {2, 2, 2}, {3, 3, 3}), boxMask(g, {2, 2, 2}, {3, 3, 3})).segmentationBorderVoxels,
            26u);  // only the centre of a 3^3 cube is interior
  // 5^3 cube without one corner: (1,1,1) sees the missing corner only
  // diagonally, so it is a border voxel under the 26-neighbourhood (not under 6).
  auto cube = boxMask(g, {2, 2, 2}, {5, 5, 5});
  cube[g.index(2, 2, 2)] = 0;
  EXPECT_EQ(evaluate(g, cube, cube).segmentationBorderVoxels, 98u);  // 98 shell - 1 corner + 1
  // An object touching the image edge: voxels beyond the image count as outside.
  auto full = boxMask(g, {0, 0, 0}, {9, 9, 9});
  EXPECT_EQ(evaluate(g, full, full).segmentationBorderVoxels, 729u - 343u);
}

TEST(SegmentationMetrics, CubeShiftedAlongXHandComputed) {
  // n = 10, k = 2 along i, spacing 0.5 x 1.25 x 2 mm (k s_x = 1 <= the other
  // spacings, so every inner-face distance is k s_x). Per side: 488 border
  // voxels; 100 + 64 at 1.0 mm, 36 at 0.5 mm, the rest 0.
  //   sum = 2 (164 * 1.0 + 36 * 0.5) = 364,  sum of squares = 2 (164 + 36 * 0.25) = 346
  MaskGrid g{{16, 14, 14}, {0.5, 1.25, 2.0}};
  const auto a = boxMask(g, {2, 2, 2}, {10, 10, 10}), b = boxMask(g, {4, 2, 2}, {10, 10, 10});
  const SegmentationMetrics m = evaluate(g, a, b);
  EXPECT_EQ(m.segmentationBorderVoxels, 488u);
  EXPECT_EQ(m.referenceBorderVoxels, 488u);
  EXPECT_NEAR(m.voe, 100.0 * (1.0 - 800.0 / 1200.0), 1e-12);
  EXPECT_EQ(m.rvd, 0.0);
  EXPECT_NEAR(m.asd, 364.0 / 976.0, 1e-9);
  EXPECT_NEAR(m.rmsd, std::sqrt(346.0 / 976.0), 1e-9);
  EXPECT_NEAR(m.msd, 1.0, 1e-9);
  EXPECT_EQ(m.scores.voe, 0.0);  // 33.3 % is more than 4 x 6.4 %
  EXPECT_EQ(m.scores.rvd, 100.0);
}

TEST(SegmentationMetrics, CubeShiftedAlongEachAxisOnAnisotropicGrid) {
  const Vec3 spacing{0.8, 1.1, 2.5};
  const int n = 12;
  for (int axis = 0; axis < 3; ++axis)
    for (int k : {1, 3, 5}) {
      MaskGrid g{{n + 8, n + 8, n + 8}, spacing};
      Dims shifted{2, 2, 2};
      shifted[axis] += k;
      const auto a = boxMask(g, {2, 2, 2}, {n, n, n}), b = boxMask(g, shifted, {n, n, n});
      const auto side = shiftedCubeSide(n, k, axis, spacing);
      const PooledStats expected = pooled(side, side);
      const SegmentationMetrics m = evaluate(g, a, b);
      SCOPED_TRACE("axis " + std::to_string(axis) + " shift " + std::to_string(k));
      EXPECT_EQ(m.segmentationBorderVoxels, side.size());
      // |A∩B| = (n-k) n^2, |A∪B| = (n+k) n^2
      EXPECT_NEAR(m.voe, 100.0 * (1.0 - double(n - k) / (n + k)), 1e-12);
      EXPECT_EQ(m.rvd, 0.0);
      EXPECT_NEAR(m.asd, expected.asd, 1e-9);
      EXPECT_NEAR(m.rmsd, expected.rmsd, 1e-9);
      EXPECT_NEAR(m.msd, expected.msd, 1e-9);
      EXPECT_NEAR(m.msd, k * spacing[axis], 1e-9);  // the face c_a = 0; nothing is farther
    }
}

TEST(SegmentationMetrics, CubeTouchingTheImageEdgeAndShiftedDiagonally) {
  MaskGrid g{{14, 13, 9}, {0.7, 0.9, 2.5}};
  crossCheck(g, boxMask(g, {0, 0, 0}, {9, 8, 6}), boxMask(g, {2, 1, 1}, {12, 12, 8}));
}

TEST(SegmentationMetrics, VolumeOverlapOfNestedBoxes) {
  MaskGrid g{{20, 20, 20}, {0.6, 0.6, 3.0}};
  const auto inner = boxMask(g, {5, 5, 5}, {5, 5, 5}), outer = boxMask(g, {5, 5, 5}, {10, 5, 5});
  const SegmentationMetrics under = evaluate(g, inner, outer);
  EXPECT_NEAR(under.voe, 50.0, 1e-12);
  EXPECT_NEAR(under.rvd, -50.0, 1e-12);  // under-segmentation is negative
  const SegmentationMetrics over = evaluate(g, outer, inner);
  EXPECT_NEAR(over.rvd, 100.0, 1e-12);
  EXPECT_EQ(over.scores.rvd, 0.0);
}

TEST(SegmentationMetrics, ConcentricSpheresOnAnisotropicGrid) {
  // Radii 40 and 38 mm: every exact surface distance is 2 mm. Voxelised,
  // the 26-neighbour border of each sphere is a shell one neighbour step
  // thick; towards the poles (surface normal along the 2.5 mm axis) it
  // widens into in-plane annuli, and the annuli of the two shells overlap in
  // plane, so the nearest border voxel of the other shell is found within
  // the same slice at less than 2 mm. This biases ASD low by about half the
  // slice-weighted voxel size: the note's public 26-neighbour tools show the
  // same bias (1.49 instead of 2.00 mm for the offset spheres on this grid).
  // Tolerance: |ASD - 2| <= 0.6 mm. MSD is reached near the equator, where
  // the shells are one in-plane step (0.7 mm) thick: 2 <= MSD <= 2 + 2 * 0.7.
  MaskGrid g{{125, 125, 40}, {0.7, 0.7, 2.5}};
  const Vec3 c{62 * 0.7, 62 * 0.7, 19 * 2.5};
  const auto outer = sphereMask(g, c, 40.0), inner = sphereMask(g, c, 38.0);
  const SegmentationMetrics m = evaluate(g, outer, inner);
  RecordProperty("ASD", std::to_string(m.asd));
  RecordProperty("MSD", std::to_string(m.msd));
  std::printf("concentric spheres: ASD %.4f RMSD %.4f MSD %.4f mm, borders %llu / %llu\n", m.asd, m.rmsd, m.msd,
              (unsigned long long)m.segmentationBorderVoxels, (unsigned long long)m.referenceBorderVoxels);
  EXPECT_NEAR(m.asd, 2.0, 0.6);
  EXPECT_LT(m.asd, 2.0);  // the bias has a known sign
  EXPECT_GE(m.msd, 2.0 - 1e-9);
  EXPECT_LE(m.msd, 2.0 + 2 * 0.7 + 1e-9);
  EXPECT_GE(m.msd, m.rmsd);
  EXPECT_GE(m.rmsd, m.asd);
  // The volume error is the discretisation of (40/38)^3 - 1 = 16.6 %.
  EXPECT_NEAR(m.rvd, 100.0 * (std::pow(40.0 / 38.0, 3) - 1.0), 1.0);
}

TEST(SegmentationMetrics, ConcentricSpheresOnFineIsotropicGridApproachTwoMillimetres) {
  // The discretisation error shrinks with the voxel size: on 0.5 mm voxels
  // ASD must be within one voxel (0.5 mm) of the exact 2 mm, MSD too.
  MaskGrid g{{100, 100, 100}, {0.5, 0.5, 0.5}};
  const Vec3 c{24.75, 24.8, 25.1};
  const SegmentationMetrics m = evaluate(g, sphereMask(g, c, 20.0), sphereMask(g, c, 18.0));
  std::printf("fine concentric spheres (20/18 mm): ASD %.4f MSD %.4f\n", m.asd, m.msd);
  EXPECT_NEAR(m.asd, 2.0, 0.5);
  EXPECT_NEAR(m.msd, 2.0, 0.5);
}

TEST(SegmentationMetrics, TwoSpheresOfTheNoteMatchBruteForce) {
  // ../shared/notes/sliver07-metrics.md: radii 40 and 38 mm, centres 1.4 mm
  // apart, spacing 0.7 x 0.7 x 2.5 mm (exact ASSD 2.00, Hausdorff 3.40;
  // public 26-neighbour tools: 1.49 / 3.75).
  MaskGrid g{{127, 125, 40}, {0.7, 0.7, 2.5}};
  const Vec3 c{62 * 0.7, 62 * 0.7, 19 * 2.5};
  const auto seg = sphereMask(g, {c[0] + 1.4, c[1], c[2]}, 38.0), ref = sphereMask(g, c, 40.0);
  crossCheck(g, seg, ref);
  const SegmentationMetrics m = evaluate(g, seg, ref);
  std::printf("two spheres of the note: ASD %.4f RMSD %.4f MSD %.4f mm\n", m.asd, m.rmsd, m.msd);
  // The values the note reports for public tools with 26-neighbour borders.
  EXPECT_NEAR(m.asd, 1.49, 0.01);
  EXPECT_NEAR(m.msd, 3.75, 0.01);
}

TEST(SegmentationMetrics, RandomBlobsMatchBruteForce) {
  std::mt19937 rng(20240607);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    MaskGrid g{{20 + int(uni(rng) * 25), 18 + int(uni(rng) * 20), 6 + int(uni(rng) * 14)},
               {0.5 + uni(rng), 0.5 + uni(rng), 0.8 + 2.5 * uni(rng)}};
    auto blob = [&] {
      // A union of random ellipsoids, some cut by the image edge, plus salt
      // noise (single voxels and holes exercise the border definition).
      std::vector<std::uint8_t> m(g.size());
      const Vec3 extent{g.dims[0] * g.spacing[0], g.dims[1] * g.spacing[1], g.dims[2] * g.spacing[2]};
      for (int e = 0; e < 4; ++e) {
        Vec3 c, r;
        for (int a = 0; a < 3; ++a) {
          c[a] = uni(rng) * extent[a];
          r[a] = (0.1 + 0.3 * uni(rng)) * extent[a];
        }
        const auto part = maskWhere(g, [&](double x, double y, double z) {
          const double u = (x - c[0]) / r[0], v = (y - c[1]) / r[1], w = (z - c[2]) / r[2];
          return u * u + v * v + w * w <= 1.0;
        });
        for (size_t i = 0; i < m.size(); ++i) m[i] |= part[i];
      }
      for (auto& v : m)
        if (uni(rng) < 0.01) v ^= 1;
      return m;
    };
    const auto a = blob(), b = blob();
    SCOPED_TRACE("trial " + std::to_string(trial));
    crossCheck(g, a, b);
  }
}

TEST(SegmentationMetrics, DeterministicForEveryThreadCount) {
  MaskGrid g{{70, 60, 30}, {0.7, 0.75, 2.0}};
  const auto a = sphereMask(g, {24, 22, 30}, 17.0), b = sphereMask(g, {25.3, 21.1, 31}, 16.0);
  const SegmentationMetrics one = evaluate(g, a, b, 1);
  for (int t : {2, 3, 7}) {
    const SegmentationMetrics m = evaluate(g, a, b, t);
    EXPECT_EQ(m.asd, one.asd) << t;
    EXPECT_EQ(m.rmsd, one.rmsd) << t;
    EXPECT_EQ(m.msd, one.msd) << t;
    EXPECT_EQ(m.msdVoxel, one.msdVoxel) << t;
  }
}

TEST(SegmentationMetrics, LargestErrorVoxelHasTheMaximumDistance) {
  MaskGrid g{{40, 40, 20}, {0.8, 0.8, 2.0}};
  auto ref = sphereMask(g, {16, 16, 20}, 10.0), seg = ref;
  seg[g.index(35, 30, 15)] = 1;  // an island far from the reference
  const SegmentationMetrics m = evaluate(g, seg, ref);
  EXPECT_EQ(m.msdVoxel, (Dims{35, 30, 15}));
  EXPECT_TRUE(m.msdOnSegmentation);
}

TEST(SegmentationMetrics, EmptyMasksHaveDefinedResults) {
  MaskGrid g{{10, 10, 10}, {1, 1, 2}};
  const auto none = std::vector<std::uint8_t>(g.size(), 0), box = boxMask(g, {2, 2, 2}, {4, 4, 4});
  const SegmentationMetrics emptySeg = evaluate(g, none, box);
  EXPECT_EQ(emptySeg.voe, 100.0);
  EXPECT_EQ(emptySeg.rvd, -100.0);
  EXPECT_EQ(emptySeg.asd, kInf);
  EXPECT_EQ(emptySeg.rmsd, kInf);
  EXPECT_EQ(emptySeg.msd, kInf);
  EXPECT_EQ(emptySeg.scores.total, 0.0);
  EXPECT_EQ(emptySeg.msdVoxel, (Dims{-1, -1, -1}));
  const SegmentationMetrics emptyRef = evaluate(g, box, none);
  EXPECT_EQ(emptyRef.voe, 100.0);
  EXPECT_EQ(emptyRef.rvd, kInf);
  EXPECT_EQ(emptyRef.asd, kInf);
  EXPECT_EQ(emptyRef.scores.total, 0.0);
  EXPECT_THROW(evaluate(g, none, none), std::invalid_argument);
  const BorderDistances d = borderDistances(none.data(), box.data(), g.dims, g.spacing);
  EXPECT_TRUE(d.segmentationToReference.empty());
  ASSERT_EQ(d.referenceToSegmentation.size(), 56u);  // 4^3 - 2^3
  EXPECT_EQ(d.referenceToSegmentation.front().mm, kInf);
}

TEST(SegmentationMetrics, InvalidArguments) {
  MaskGrid g{{4, 4, 4}, {1, 1, 1}};
  const auto m = boxMask(g, {1, 1, 1}, {2, 2, 2});
  EXPECT_THROW(evaluateMasks(m.data(), m.data(), {4, 4, 0}, g.spacing), std::invalid_argument);
  EXPECT_THROW(evaluateMasks(m.data(), m.data(), g.dims, {1, 0, 1}), std::invalid_argument);
  EXPECT_THROW(evaluateMasks(nullptr, m.data(), g.dims, g.spacing), std::invalid_argument);
}

TEST(SegmentationMetrics, MismatchedGridsNameBothGrids) {
  MaskGrid a{{10, 10, 10}, {0.7, 0.7, 2.5}}, b{{10, 10, 11}, {0.7, 0.7, 2.5}};
  const auto ma = boxMask(a, {2, 2, 2}, {4, 4, 4}), mb = boxMask(b, {2, 2, 2}, {4, 4, 4});
  try {
    evaluateMasks(imageOf(a, ma), geometryOf(a), imageOf(b, mb), geometryOf(b));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("10x10x10"), std::string::npos) << what;
    EXPECT_NE(what.find("10x10x11"), std::string::npos) << what;
    EXPECT_NE(what.find("dimensions"), std::string::npos) << what;
  }
  MaskGrid c{{10, 10, 10}, {0.7, 0.7, 3.0}};
  try {
    evaluateMasks(imageOf(a, ma), geometryOf(a), imageOf(c, ma), geometryOf(c));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("0.7x0.7x2.5"), std::string::npos) << what;
    EXPECT_NE(what.find("0.7x0.7x3"), std::string::npos) << what;
  }
  ImageGeometry moved = geometryOf(a);
  moved.origin[1] += 1.0;
  EXPECT_THROW(evaluateMasks(imageOf(a, ma), geometryOf(a), imageOf(a, ma), moved), std::invalid_argument);
  ImageGeometry almost = geometryOf(a);
  almost.origin[0] += 1e-6;  // float rounding in file headers is tolerated
  EXPECT_NO_THROW(evaluateMasks(imageOf(a, ma), geometryOf(a), imageOf(a, ma), almost));
}

TEST(SegmentationMetrics, SegmentationNodesAndLabelVolumesAgreeWithBuffers) {
  MaskGrid g{{30, 28, 12}, {0.7, 0.8, 2.5}};
  const auto a = sphereMask(g, {10, 11, 15}, 7.0), b = sphereMask(g, {11, 10.5, 14}, 7.5);
  const SegmentationMetrics expected = evaluate(g, a, b);
  const ImageGeometry geo = geometryOf(g);

  vtkNew<SegmentationNode> segNode, refNode;
  segNode->setGrid(g.dims.data(), geo);
  refNode->setGrid(g.dims.data(), geo);
  const std::string segId = segNode->addSegment("liver", {1, 0.5, 0});
  refNode->addSegment("other", {0, 0, 1});
  const std::string refId = refNode->addSegment("liver", {0, 1, 0});
  segNode->setSegmentMask(segId, imageOf(g, a));
  refNode->setSegmentMask(refId, imageOf(g, b));
  const SegmentationMetrics fromNodes = evaluateSegmentation(*segNode, segId, *refNode, refId);
  EXPECT_EQ(fromNodes.asd, expected.asd);
  EXPECT_EQ(fromNodes.voe, expected.voe);
  EXPECT_THROW(evaluateSegmentation(*segNode, "nope", *refNode, refId), std::invalid_argument);

  // A multi-label short volume: label 5 = b, label 2 elsewhere; and a float segmentation.
  auto labels = vtkSmartPointer<vtkImageData>::New();
  labels->SetDimensions(g.dims.data());
  labels->AllocateScalars(VTK_SHORT, 1);
  auto* lp = static_cast<short*>(labels->GetScalarPointer());
  auto seg = vtkSmartPointer<vtkImageData>::New();
  seg->SetDimensions(g.dims.data());
  seg->AllocateScalars(VTK_FLOAT, 1);
  auto* sp = static_cast<float*>(seg->GetScalarPointer());
  for (size_t i = 0; i < g.size(); ++i) {
    lp[i] = b[i] ? 5 : (i % 7 == 0 ? 2 : 0);
    sp[i] = a[i] ? 1.0f : 0.0f;
  }
  vtkNew<VolumeNode> refVol, segVol;
  refVol->setImageData(labels, geo);
  segVol->setImageData(seg, geo);
  const SegmentationMetrics fromLabels = evaluateLabelVolumes(*segVol, 0, *refVol, 5);
  EXPECT_EQ(fromLabels.asd, expected.asd);
  EXPECT_EQ(fromLabels.rvd, expected.rvd);
  const SegmentationMetrics anyLabel = evaluateLabelVolumes(*segVol, 0, *refVol, 0);
  EXPECT_GT(anyLabel.referenceVoxels, expected.referenceVoxels);  // label 2 counts too
}
