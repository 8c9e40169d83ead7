// Tests of the additions beyond the first version (docs/segmentation.md,
// "Changes in the second round"): strided probability and VOI, seed
// protection and slice consistency of the bottleneck cut, the IVC hole rule,
// restoration of consistent pieces, the boundary refinement and the
// region-growing baseline.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "SegTestUtil.h"
#include "segmentation/AnatomicalPostProcessing.h"
#include "segmentation/BoundaryRefinement.h"
#include "segmentation/LiverSegmentationPipeline.h"
#include "segmentation/RegionGrowingBaseline.h"
#include "segmentation/SeedProbabilityModel.h"

using namespace hepatica;
using namespace segtest;

namespace {
bool inBall(int x, int y, int z, int cx, int cy, int cz, int r) {
  return (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) <= r * r;
}

// A liver section (big disc) and a lobe/nodule (small disc) joined by a thin neck.
cv::Mat neckSlice() {
  cv::Mat s = cv::Mat::zeros(200, 260, CV_8U);
  cv::circle(s, {90, 100}, 60, cv::Scalar(1), cv::FILLED);
  cv::circle(s, {200, 100}, 28, cv::Scalar(1), cv::FILLED);
  cv::rectangle(s, cv::Rect(145, 94, 30, 12), cv::Scalar(1), cv::FILLED);
  return s;
}
} // namespace

TEST(Improvements, StridedProbabilityEqualsTheFullMapAtItsSamples) {
  auto ct = twoRegion(41, 37, 9, 100.f, 20.f, [](int x, int y, int z) { return inBall(x, y, z, 20, 18, 4, 14); });
  addNoise(ct, 8.0);
  const std::vector<std::array<int, 3>> seeds{{20, 18, 4}};
  const auto full = seedProbability(ct, seeds, SeedModelParameters{}, 2);
  const auto coarse = seedProbabilityStrided(ct, seeds, SeedModelParameters{}, 2, 2);
  ASSERT_EQ(coarse.nx, 21);
  ASSERT_EQ(coarse.nz, 5);
  for (int k = 0; k < coarse.nz; ++k)
    for (int j = 0; j < coarse.ny; ++j)
      for (int i = 0; i < coarse.nx; ++i) ASSERT_FLOAT_EQ(coarse.at(i, j, k), full.at(2 * i, 2 * j, 2 * k));
}

TEST(Improvements, StridedVoiCoversTheSeedConnectedRegion) {
  Volume<float> prob(60, 50, 30, {1, 1, 1}, 0.f);
  for (int z = 5; z < 21; ++z)
    for (int y = 10; y < 31; ++y)
      for (int x = 12; x < 41; ++x) prob.at(x, y, z) = 1.f;
  prob.at(55, 45, 27) = 1.f;  // not connected: ignored
  Volume<float> coarse(30, 25, 15, {2, 2, 2}, 0.f);
  for (int k = 0; k < 15; ++k)
    for (int j = 0; j < 25; ++j)
      for (int i = 0; i < 30; ++i) coarse.at(i, j, k) = prob.at(2 * i, 2 * j, 2 * k);
  const Box b = volumeOfInterestStrided(coarse, 2, {60, 50, 30}, {1, 1, 1}, {{20, 20, 10}}, 0.5, 0.0);
  EXPECT_LE(b.lo[0], 12);
  EXPECT_GE(b.hi[0], 41);
  EXPECT_LE(b.lo[2], 5);
  EXPECT_GE(b.hi[2], 21);
  EXPECT_LT(b.hi[0], 45);  // the isolated voxel does not stretch the box
  EXPECT_LT(b.hi[2], 26);
}

TEST(Improvements, SegmentationWithTheStridedVoiMatchesTheFullMap) {
  auto ct = twoRegion(64, 60, 24, 100.f, -900.f, [](int x, int y, int z) { return inBall(x, y, z, 30, 30, 12, 16); });
  addNoise(ct, 10.0);
  ImageGeometry g;
  auto p = LiverSegmentationParameters::best();
  p.computeSurface = false;
  const auto a = segmentLiver(ct, g, {{30, 30, 12}}, p);
  p.voiStride = 1;
  const auto b = segmentLiver(ct, g, {{30, 30, 12}}, p);
  EXPECT_LT(voe(a.mask, b.mask), 1.0);
}

TEST(Improvements, ASeedKeepsItsSideOfANeck) {
  cv::Mat s = neckSlice();
  cv::Mat protect = cv::Mat::zeros(s.size(), CV_8U);
  protect.at<uint8_t>(100, 200) = 1;  // the user clicked into the small part: it is liver
  PostProcessingParameters p;
  const int before = cv::countNonZero(s);
  EXPECT_EQ(removeBottlenecks(s.data, s.cols, s.rows, p, nullptr, protect.data), 0);  // the seed vetoes the cut
  EXPECT_EQ(cv::countNonZero(s), before);
  // A seed in the big part does not stop the nodule from going.
  cv::Mat t = neckSlice();
  protect.at<uint8_t>(100, 200) = 0;
  protect.at<uint8_t>(100, 90) = 1;
  EXPECT_GE(removeBottlenecks(t.data, t.cols, t.rows, p, nullptr, protect.data), 1);
  EXPECT_EQ(t.at<uint8_t>(100, 200), 0);
}

TEST(Improvements, TheNeighbouringSliceDecidesTheSide) {
  PostProcessingParameters p;
  p.maxNoduleFraction = 0.5;
  // The neighbour holds the small part only: the big part is the new tissue.
  cv::Mat s = neckSlice(), prev = cv::Mat::zeros(s.size(), CV_8U);
  cv::circle(prev, {200, 100}, 28, cv::Scalar(1), cv::FILLED);
  EXPECT_GE(removeBottlenecks(s.data, s.cols, s.rows, p, prev.data), 1);
  EXPECT_EQ(s.at<uint8_t>(100, 200), 1);
  EXPECT_EQ(s.at<uint8_t>(100, 90), 0);
  // The neighbour holds both parts (a lobe): no cut.
  cv::Mat t = neckSlice(), both = neckSlice();
  EXPECT_EQ(removeBottlenecks(t.data, t.cols, t.rows, p, both.data), 0);
  EXPECT_EQ(cv::countNonZero(t), cv::countNonZero(neckSlice()));
}

TEST(Improvements, LargeBrightHolesStayOpen) {
  const int n = 80;
  cv::Mat s = cv::Mat::zeros(n, n, CV_8U);
  cv::circle(s, {40, 40}, 35, cv::Scalar(1), cv::FILLED);
  std::vector<float> ct(size_t(n) * n, 100.f);
  auto hole = [&](int cx, int cy, int r, float hu) {
    cv::circle(s, {cx, cy}, r, cv::Scalar(0), cv::FILLED);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) ct[size_t(y) * n + x] = hu;
  };
  hole(25, 40, 9, 165.f);  // IVC: large and bright
  hole(55, 30, 9, 50.f);   // tumour: large and dark
  hole(55, 55, 3, 190.f);  // vessel: bright but small
  fillHolesSlice(s.data, n, n, 0, ct.data(), 100, 140);
  EXPECT_EQ(s.at<uint8_t>(40, 25), 0);
  EXPECT_EQ(s.at<uint8_t>(30, 55), 1);
  EXPECT_EQ(s.at<uint8_t>(55, 55), 1);
}

TEST(Improvements, RestorationBringsBackAPieceTheNeighbourHolds) {
  Mask before = maskOf(40, 40, 3, [](int x, int y, int) { return x >= 5 && x < 35 && y >= 5 && y < 35; });
  Mask after = before;
  for (int y = 5; y < 35; ++y)
    for (int x = 25; x < 35; ++x) after.at(x, y, 1) = 0;  // cut off on the middle slice only
  after.at(30, 30, 0) = 1;
  restoreConsistentPieces(after, before, 0.5);
  EXPECT_EQ(after.at(30, 20, 1), 1);
  // A piece no neighbour covers stays cut.
  Mask lone = before;
  for (int z : {0, 2})
    for (int y = 5; y < 35; ++y)
      for (int x = 25; x < 35; ++x) lone.at(x, y, z) = 0;
  Mask cut = lone;
  for (int y = 5; y < 35; ++y)
    for (int x = 25; x < 35; ++x) cut.at(x, y, 1) = 0;
  restoreConsistentPieces(cut, lone, 0.5);
  EXPECT_EQ(cut.at(30, 20, 1), 0);
}

// What it is for: a shell of foreign tissue the cut included (here 2 voxels
// of -100 HU) is removed, the liver's interior stays. (It also takes about
// one voxel of liver at a strong edge: the smoothed CT there is far from the
// liver's level; docs/segmentation.md.)
TEST(Improvements, RefinementRemovesAForeignShellAndKeepsTheInterior) {
  auto inside = [](int x, int y, int z) { return inBall(x, y, z, 30, 30, 10, 14); };
  auto ct = twoRegion(60, 60, 20, 100.f, -100.f, inside);
  addNoise(ct, 10.0);
  Mask m = maskOf(60, 60, 20, [](int x, int y, int z) { return inBall(x, y, z, 30, 30, 10, 16); });
  RefinementParameters p;
  p.enabled = true;
  RefinementInfo info;
  refineBoundary(ct, m, p, 2, &info);
  EXPECT_NEAR(info.mean, 100.0, 3.0);
  size_t shell = 0, interior = 0, interiorKept = 0;
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 60; ++x) {
        if (inBall(x, y, z, 30, 30, 10, 16) && !inBall(x, y, z, 30, 30, 10, 15)) shell += m.at(x, y, z);
        if (inBall(x, y, z, 30, 30, 10, 12)) ++interior, interiorKept += m.at(x, y, z);
      }
  EXPECT_EQ(shell, 0u);
  EXPECT_GE(double(interiorKept), 0.995 * double(interior));  // a few noise outliers may go
}

TEST(Improvements, RegionGrowingBaselineFindsABrightBall) {
  auto inside = [](int x, int y, int z) { return inBall(x, y, z, 24, 24, 10, 12); };
  auto ct = twoRegion(48, 48, 20, 100.f, -50.f, inside);
  addNoise(ct, 10.0);
  const Mask m = regionGrowingBaseline(ct, {{24, 24, 10}});
  EXPECT_LT(voe(m, maskOf(48, 48, 20, inside)), 5.0);
  EXPECT_THROW(regionGrowingBaseline(ct, {}), std::invalid_argument);
  EXPECT_THROW(regionGrowingBaseline(ct, {{99, 0, 0}}), std::invalid_argument);
}

namespace {
// Liver ball (100 HU, radius 14) in fat (-100 HU) with partial volume from
// 4x4x4 sub-samples per voxel.
Volume<float> liverInFat() {
  Volume<float> ct(60, 60, 24, {1, 1, 1});
  for (int z = 0; z < ct.nz; ++z)
    for (int y = 0; y < ct.ny; ++y)
      for (int x = 0; x < ct.nx; ++x) {
        int in = 0;
        for (int k = 0; k < 64; ++k) {
          const double px = x - 0.375 + 0.25 * (k % 4), py = y - 0.375 + 0.25 * (k / 4 % 4),
                       pz = z - 0.375 + 0.25 * (k / 16);
          in += (px - 30) * (px - 30) + (py - 30) * (py - 30) + (pz - 12) * (pz - 12) <= 14 * 14;
        }
        ct.at(x, y, z) = float(-100.0 + 200.0 * in / 64);
      }
  addNoise(ct, 8.0);
  return ct;
}
} // namespace

TEST(Improvements, TwoSidedRefinementKeepsThePartialVolumeBorderTheOneSidedErodes) {
  const auto ct = liverInFat();
  const Mask truth = maskOf(60, 60, 24, [](int x, int y, int z) { return inBall(x, y, z, 30, 30, 12, 14); });
  RefinementParameters p;
  p.enabled = true;
  p.smoothingMM = 1.0;
  Mask one = truth, two = truth;
  refineBoundary(ct, one, p, 2);
  p.twoSided = true;
  p.localRadiusMM = 2.5;
  refineBoundary(ct, two, p, 2);
  // The smoothed border voxels are far from the liver's level (one-sided:
  // eroded) but nearer to it than to the fat's (two-sided: kept).
  std::cout << "one-sided VOE " << voe(one, truth) << " %, two-sided " << voe(two, truth) << " %\n";
  EXPECT_GT(voe(one, truth), 20.0);
  EXPECT_LT(voe(two, truth), 10.0);
}

TEST(Improvements, SameTissueOnBothSidesOfANeckVetoesTheCut) {
  const cv::Mat shape = neckSlice();
  auto run = [&](float noduleHU) {
    cv::Mat s = shape.clone();
    std::vector<float> ct(size_t(s.total()));
    for (int y = 0; y < s.rows; ++y)
      for (int x = 0; x < s.cols; ++x)
        ct[size_t(y) * s.cols + x] = !s.at<uint8_t>(y, x) ? -100.f : x > 150 ? noduleHU : 100.f;  // neck and nodule
    PostProcessingParameters p;  // cuts this nodule (Improvements.ASeedKeepsItsSideOfANeck)
    p.sameTissueHU = 10;
    p.sameTissueRadiusMM = 20;
    const int cuts = removeBottlenecks(s.data, s.cols, s.rows, p, nullptr, nullptr, ct.data(), 1.0);
    return std::make_pair(cuts, s.at<uint8_t>(100, 200));
  };
  // A nodule of the liver's CT number is a lobe: kept.
  const auto same = run(100.f);
  EXPECT_EQ(same.first, 0);
  EXPECT_EQ(same.second, 1);
  // 60 HU brighter (an IVC or a kidney): cut off as without the rule.
  const auto other = run(160.f);
  EXPECT_GE(other.first, 1);
  EXPECT_EQ(other.second, 0);
}

TEST(Improvements, InterSliceWalkAlsoStartsAtTheSeeds) {
  // Slices 0-3: the large section (the walk's start); slice 4: a section
  // that overlaps neither neighbour by T_s (shifted); slices 5-8: the part
  // the seed is in.
  Mask m = maskOf(60, 60, 9, [](int x, int y, int z) {
    if (z < 4) return inBall(x, y, 0, 22, 30, 0, 16);
    if (z == 4) return inBall(x, y, 0, 46, 30, 0, 6);
    return inBall(x, y, 0, 30, 30, 0, 10);
  });
  const std::vector<std::array<int, 3>> seeds{{30, 30, 6}};
  PostProcessingParameters p;
  Mask paper = m;
  interSliceConstraint(paper, p, &seeds);  // interSliceFromSeeds off: the paper's single walk
  EXPECT_EQ(paper.at(30, 30, 6), 0);
  EXPECT_EQ(paper.at(22, 30, 2), 1);
  p.interSliceFromSeeds = true;
  Mask both = m;
  interSliceConstraint(both, p, &seeds);
  EXPECT_EQ(both.at(22, 30, 2), 1);
  for (int z = 5; z < 9; ++z) EXPECT_EQ(both.at(30, 30, z), 1) << z;
  EXPECT_EQ(both.at(46, 30, 4), 0);  // overlaps no kept section by T_s
}
