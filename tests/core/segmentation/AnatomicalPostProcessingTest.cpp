#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "SegTestUtil.h"
#include "segmentation/AnatomicalPostProcessing.h"

using namespace hepatica;
using namespace segtest;

namespace {
int area(const cv::Mat& m) { return cv::countNonZero(m); }
} // namespace

TEST(PostProcessing, BottleneckCutRemovesANoduleOnAThinNeck) {
  cv::Mat s = cv::Mat::zeros(200, 260, CV_8U);
  cv::circle(s, {90, 100}, 60, cv::Scalar(1), cv::FILLED);        // liver section
  cv::circle(s, {200, 100}, 28, cv::Scalar(1), cv::FILLED);       // nodule (e.g. IVC / stomach)
  cv::rectangle(s, cv::Rect(145, 94, 30, 12), cv::Scalar(1), cv::FILLED);  // neck 12 px wide
  PostProcessingParameters p;
  const int before = area(s);
  EXPECT_GE(removeBottlenecks(s.data, s.cols, s.rows, p), 1);
  EXPECT_EQ(s.at<uint8_t>(100, 200), 0);      // nodule centre gone
  EXPECT_EQ(s.at<uint8_t>(100, 90), 1);       // liver kept
  EXPECT_GT(area(s), before - int(3.1416 * 28 * 28) - 600);
  EXPECT_NEAR(area(s), 3.1416 * 60 * 60, 600);
}

TEST(PostProcessing, ConvexShapesAreKeptWhole) {
  cv::Mat s = cv::Mat::zeros(200, 300, CV_8U);
  cv::circle(s, {80, 100}, 60, cv::Scalar(1), cv::FILLED);
  cv::ellipse(s, {220, 100}, {70, 22}, 0, 0, 360, cv::Scalar(1), cv::FILLED);  // 3:1 ellipse, eps ~ 0.3
  const cv::Mat before = s.clone();
  EXPECT_EQ(removeBottlenecks(s.data, s.cols, s.rows, PostProcessingParameters{}), 0);
  EXPECT_EQ(area(s), area(before));
}

TEST(PostProcessing, HolesAreFilled) {
  cv::Mat s = cv::Mat::zeros(60, 60, CV_8U);
  cv::circle(s, {30, 30}, 20, cv::Scalar(1), cv::FILLED);
  cv::circle(s, {30, 30}, 5, cv::Scalar(0), cv::FILLED);  // a vessel
  fillHolesSlice(s.data, s.cols, s.rows);
  EXPECT_EQ(s.at<uint8_t>(30, 30), 1);
  EXPECT_EQ(s.at<uint8_t>(2, 2), 0);
}

TEST(PostProcessing, InterSliceThreshold) {
  PostProcessingParameters p;
  EXPECT_NEAR(interSliceThreshold(p, 1.0), 0.8, 1e-12);
  EXPECT_NEAR(interSliceThreshold(p, 3.0), 0.7, 1e-12);
}

TEST(PostProcessing, InterSliceConstraintDropsADetachedContour) {
  // A cylinder through all slices plus a blob that appears from slice 5 on
  // away from it, and a blob overlapping the cylinder only slightly.
  Mask m = maskOf(60, 60, 10, [](int x, int y, int z) {
    const bool cyl = (x - 20) * (x - 20) + (y - 30) * (y - 30) <= 100;
    const bool far = z >= 5 && (x - 48) * (x - 48) + (y - 30) * (y - 30) <= 25;
    return cyl || far;
  }, {1, 1, 1});
  // Make slice 3 the largest so the walk starts there.
  for (int y = 15; y < 45; ++y)
    for (int x = 5; x < 35; ++x)
      if ((x - 20) * (x - 20) + (y - 30) * (y - 30) <= 196) m.at(x, y, 3) = 1;
  interSliceConstraint(m, PostProcessingParameters{});
  EXPECT_EQ(m.at(48, 30, 7), 0);  // detached blob dropped
  EXPECT_EQ(m.at(20, 30, 9), 1);  // cylinder kept up to the top
  EXPECT_EQ(m.at(20, 30, 0), 1);
}

TEST(PostProcessing, LargestComponentAndReapply) {
  Mask m = maskOf(30, 30, 6, [](int x, int y, int z) {
    return (x < 12 && y < 12) || (x > 25 && y > 25 && z == 2);
  });
  // Erase a hole in one slice: reapply fills it and drops the small island.
  m.at(5, 5, 3) = 0;
  reapplyAnatomicalConstraints(m, PostProcessingParameters{}, 2);
  EXPECT_EQ(m.at(5, 5, 3), 1);
  EXPECT_EQ(m.at(27, 27, 2), 0);
  EXPECT_EQ(keepLargestComponent(m), size_t(12 * 12 * 6));
}

TEST(PostProcessing, FullStageDeterministic) {
  Mask m = maskOf(80, 80, 8, [](int x, int y, int z) {
    return (x - 40) * (x - 40) + (y - 40) * (y - 40) < 900 - 20 * z || (x > 70 && y > 70);
  });
  Mask a = m, b = m;
  anatomicalPostProcessing(a, PostProcessingParameters{}, 1);
  anatomicalPostProcessing(b, PostProcessingParameters{}, 3);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.at(75, 75, 3), 0);
  EXPECT_EQ(a.at(40, 40, 3), 1);
}

TEST(PostProcessing, HoleSizeLimitKeepsLargeHolesOpen) {
  cv::Mat s = cv::Mat::zeros(100, 100, CV_8U);
  cv::circle(s, {50, 50}, 40, cv::Scalar(1), cv::FILLED);
  cv::circle(s, {35, 50}, 3, cv::Scalar(0), cv::FILLED);   // vessel: ~29 px
  cv::circle(s, {62, 50}, 12, cv::Scalar(0), cv::FILLED);  // IVC-sized: ~450 px
  fillHolesSlice(s.data, s.cols, s.rows, 200);
  EXPECT_EQ(s.at<uint8_t>(50, 35), 1);
  EXPECT_EQ(s.at<uint8_t>(50, 62), 0);
  EXPECT_EQ(s.at<uint8_t>(1, 1), 0);
}

TEST(PostProcessing, SeedWalkAddsToThePiecesEarlierWalksKeptOnItsSlice) {
  // Slices 0-3: the large section (the first walk's start); from slice 4 on a
  // smaller section continues it. From slice 6 on a second piece appears
  // beside it, overlapping nothing below: only the walk from the seed in it
  // keeps it. On slice 6 both pieces must survive.
  auto inDisc = [](int x, int y, int cx, int cy, int r) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r; };
  Mask m = maskOf(70, 60, 9, [&](int x, int y, int z) {
    if (z < 4) return inDisc(x, y, 22, 30, 16);
    return inDisc(x, y, 22, 30, 10) || (z >= 6 && inDisc(x, y, 52, 30, 6));
  });
  PostProcessingParameters p;
  p.interSliceFromSeeds = true;
  const std::vector<std::array<int, 3>> seeds{{52, 30, 6}, {52, 31, 6}};  // the same piece twice
  interSliceConstraint(m, p, &seeds);
  for (int z = 0; z < 9; ++z) EXPECT_EQ(m.at(22, 30, z), 1) << "first walk's piece, slice " << z;
  for (int z = 6; z < 9; ++z) EXPECT_EQ(m.at(52, 30, z), 1) << "seed's piece, slice " << z;
}

namespace {
// A liver block (x < 30, 100 HU) and an organ beside it (30 <= x < 50, organHU)
// that the graph cut took on all 12 slices; the per-slice cuts removed the
// organ on slices 4-11 only (no neck found on 0-3).
struct CutOrgan {
  Volume<float> ct;
  Mask before, after;
  explicit CutOrgan(float organHU)
      : ct(twoRegion(60, 60, 12, 100.f, organHU, [](int x, int, int) { return x < 30; })),
        before(maskOf(60, 60, 12, [](int x, int y, int) { return x >= 4 && x < 50 && y >= 5 && y < 55; })),
        after(maskOf(60, 60, 12, [](int x, int y, int z) { return x >= 4 && x < (z < 4 ? 50 : 30) && y >= 5 && y < 55; })) {
    addNoise(ct, 5.0);
  }
};
} // namespace

TEST(PostProcessing, CutOffBrighterOrganIsAlsoRemovedWhereNoNeckWasFound) {
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  CutOrgan c(110.f);
  Mask m = c.after;
  reassessCutPieces(m, c.before, c.ct, p);
  for (int z = 0; z < 4; ++z)
    for (int x = 34; x < 50; ++x) EXPECT_EQ(m.at(x, 30, z), 0) << "organ kept at x " << x << ", slice " << z;
  for (int z = 0; z < 12; ++z)
    for (int x = 4; x < 24; ++x) EXPECT_EQ(m.at(x, 30, z), 1) << "liver lost at x " << x << ", slice " << z;
  // Off (the paper) and a reach of 0 leave the cuts as they are.
  Mask off = c.after;
  reassessCutPieces(off, c.before, c.ct, PostProcessingParameters{});
  EXPECT_EQ(off.data, c.after.data);
  p.pieceReachMM = 0;
  Mask noReach = c.after;
  reassessCutPieces(noReach, c.before, c.ct, p);
  EXPECT_EQ(noReach.data, c.after.data);
}

TEST(PostProcessing, CutOffPieceAtTheLiversLevelOrDarkerTakesNothingWithIt) {
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  for (float hu : {101.f, 80.f}) {  // within t of the liver; a darker organ
    CutOrgan c(hu);
    Mask m = c.after;
    reassessCutPieces(m, c.before, c.ct, p);
    EXPECT_EQ(m.data, c.after.data) << hu << " HU";
  }
}

TEST(PostProcessing, CutOffPieceOfUnevenLevelTakesNothingWithIt) {
  // The cut-off part rises from 104 to 124 HU across x (liver tissue brightened
  // unevenly, as by its vessels' partial volume): its Otsu classes are both
  // brighter than the liver but ~10 HU apart. An organ is even: with
  // pieceMaxSpreadHU 6 nothing of the kept ramp goes; without, its bright half does.
  CutOrgan c(100.f);
  for (int z = 0; z < 12; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 30; x < 60; ++x) c.ct.at(x, y, z) += 4.f + 20.f * float(std::min(x, 49) - 30) / 19.f;
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  Mask unbounded = c.after;
  reassessCutPieces(unbounded, c.before, c.ct, p);
  EXPECT_EQ(unbounded.at(46, 30, 1), 0) << "the rule without the spread limit should take the kept ramp's bright end";
  p.pieceMaxSpreadHU = 6;
  Mask m = c.after;
  reassessCutPieces(m, c.before, c.ct, p);
  EXPECT_EQ(m.data, c.after.data);
}

TEST(PostProcessing, WindowIgnoresTheLiversVesselsInTheLevels) {
  // The liver next to the organ (20 <= x < 30) holds a vessel in every other
  // column (190 HU). Smoothed with them the kept liver's level rises to the
  // 110 HU organ's and the rule no longer sees the organ as brighter. With
  // pieceWindowHU 50 the vessels weigh nothing: the organ's kept part goes,
  // the liver with its vessels stays.
  CutOrgan c(110.f);
  for (int z = 0; z < 12; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 20; x < 30; x += 2) c.ct.at(x, y, z) += 90.f;
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  Mask all = c.after;
  reassessCutPieces(all, c.before, c.ct, p);
  EXPECT_EQ(all.at(40, 30, 1), 1) << "without the window the vessels should hide the organ";
  p.pieceWindowHU = 50;
  Mask m = c.after;
  reassessCutPieces(m, c.before, c.ct, p);
  for (int z = 0; z < 12; ++z)
    for (int x = 4; x < 28; ++x) EXPECT_EQ(m.at(x, 30, z), 1) << "liver lost at x " << x << ", slice " << z;
  for (int z = 0; z < 4; ++z)
    for (int x = 32; x < 50; ++x) EXPECT_EQ(m.at(x, 30, z), 0) << "organ kept at x " << x << ", slice " << z;
}

TEST(PostProcessing, LeftPositionGateTakesOnlyAnOrganAtTheLiversLeftEnd) {
  // The 110 HU organ lies at the kept liver's high-x end (its centroid ~0.8 of
  // the way along the kept extent). With the image's x axis pointing to the
  // patient's left that is the left end, where the spleen meets the liver: the
  // organ's kept part goes. With x pointing to the patient's right (a NIfTI
  // stored RAS) the same piece lies at the right end: nothing changes.
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  p.pieceMaxSpreadHU = 6;
  p.pieceMinLeftPosition = 0.75;
  CutOrgan c(110.f);
  Mask left = c.after;
  reassessCutPieces(left, c.before, c.ct, p, {1, 0, 0});
  for (int z = 0; z < 4; ++z)
    for (int x = 34; x < 50; ++x) EXPECT_EQ(left.at(x, 30, z), 0) << "organ kept at x " << x << ", slice " << z;
  for (int z = 0; z < 12; ++z)
    for (int x = 4; x < 24; ++x) EXPECT_EQ(left.at(x, 30, z), 1) << "liver lost at x " << x << ", slice " << z;
  Mask right = c.after;
  reassessCutPieces(right, c.before, c.ct, p, {-1, 0, 0});
  EXPECT_EQ(right.data, c.after.data);
  // The y axis carries no left-right extent here: every piece sits mid-liver.
  Mask sideways = c.after;
  reassessCutPieces(sideways, c.before, c.ct, p, {0, 1, 0});
  EXPECT_EQ(sideways.data, c.after.data);
}

TEST(PostProcessing, BrightLeftCoreGoesWhereNoNeckWasCut) {
  // The graph cut took the 110 HU organ at the liver's left end (image x =
  // patient left) and no cut erased any of it: without leftCoreMinVolumeMM3
  // the rule has no piece to start from and changes nothing; with it the
  // organ goes and the liver stays. An organ at the liver's level, or a
  // bright part smaller than the minimum volume, stays.
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  p.pieceMaxSpreadHU = 6;
  p.pieceMinLeftPosition = 0.75;
  CutOrgan c(110.f);
  Mask off = c.before;
  reassessCutPieces(off, c.before, c.ct, p);
  EXPECT_EQ(off.data, c.before.data);
  p.leftCoreMinVolumeMM3 = 2000;  // the organ's part beyond 0.75: ~12 x 50 x 12 = 7200 mm^3
  Mask m = c.before;
  reassessCutPieces(m, c.before, c.ct, p);
  for (int z = 0; z < 12; ++z) {
    for (int x = 34; x < 50; ++x) EXPECT_EQ(m.at(x, 30, z), 0) << "organ kept at x " << x << ", slice " << z;
    for (int x = 4; x < 24; ++x) EXPECT_EQ(m.at(x, 30, z), 1) << "liver lost at x " << x << ", slice " << z;
  }
  Mask small = c.before;
  p.leftCoreMinVolumeMM3 = 20000;
  reassessCutPieces(small, c.before, c.ct, p);
  EXPECT_EQ(small.data, c.before.data);
  p.leftCoreMinVolumeMM3 = 2000;
  CutOrgan even(101.f);
  Mask same = even.before;
  reassessCutPieces(same, even.before, even.ct, p);
  EXPECT_EQ(same.data, even.before.data);
}

TEST(PostProcessing, LeftCoreEdgeGateTellsAnOrganFromTheLiversOwnBrightening) {
  // No cut anywhere. (a) The liver brightens slowly toward its left end
  // (0.25 HU per mm from x = 20: +7 HU at x = 49): its bright end passes the
  // level gates, but the kept tissue around it is only ~2.6 HU darker, no
  // step: with leftCoreEdgeHU 3 it stays, without it goes. (b) A 110 HU organ
  // at x >= 42 beyond 100 HU liver ends in a ~10 HU step: it goes.
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  p.pieceMaxSpreadHU = 6;
  p.pieceMinLeftPosition = 0.75;
  p.leftCoreMinVolumeMM3 = 2000;
  CutOrgan ramp(100.f);
  for (int z = 0; z < 12; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 20; x < 60; ++x) ramp.ct.at(x, y, z) += 0.25f * float(x - 20);
  Mask ungated = ramp.before;
  reassessCutPieces(ungated, ramp.before, ramp.ct, p);
  EXPECT_EQ(ungated.at(47, 30, 6), 0) << "without the edge gate the bright end should go";
  p.leftCoreEdgeHU = 3;
  Mask gated = ramp.before;
  reassessCutPieces(gated, ramp.before, ramp.ct, p);
  EXPECT_EQ(gated.data, ramp.before.data);
  Volume<float> ct = twoRegion(60, 60, 12, 100.f, 110.f, [](int x, int, int) { return x < 42; });
  addNoise(ct, 5.0);
  const Mask kept = maskOf(60, 60, 12, [](int x, int y, int) { return x >= 4 && x < 50 && y >= 5 && y < 55; });
  Mask m = kept;
  reassessCutPieces(m, kept, ct, p);
  for (int z = 0; z < 12; ++z) {
    for (int x = 45; x < 50; ++x) EXPECT_EQ(m.at(x, 30, z), 0) << "organ kept at x " << x << ", slice " << z;
    for (int x = 4; x < 36; ++x) EXPECT_EQ(m.at(x, 30, z), 1) << "liver lost at x " << x << ", slice " << z;
  }
}

TEST(PostProcessing, LeftCorePosteriorGateKeepsTheAnteriorLeftLobe) {
  // No cut anywhere; a 110 HU part at the kept liver's left end (x >= 36 of
  // 4..49) lies either posterior (image y >= 35 of 5..54: the spleen's side)
  // or anterior (y < 25: where the left lobe's tip lies). Without the gate
  // both go; with leftCoreMinPosteriorPosition 0.25 only the posterior one
  // does. With image y = patient anterior (posterior axis {0, -1, 0}) the
  // roles swap.
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  p.pieceMaxSpreadHU = 6;
  p.pieceMinLeftPosition = 0.75;
  p.leftCoreMinVolumeMM3 = 1000;
  p.leftCoreEdgeHU = 3;
  const Mask kept = maskOf(60, 60, 12, [](int x, int y, int) { return x >= 4 && x < 50 && y >= 5 && y < 55; });
  auto organAt = [](bool posterior) {
    Volume<float> ct = twoRegion(60, 60, 12, 100.f, 110.f, [posterior](int x, int y, int) {
      return x < 36 || (posterior ? y < 35 : y >= 25);
    });
    addNoise(ct, 5.0);
    return ct;
  };
  const Volume<float> back = organAt(true), front = organAt(false);
  auto organGone = [](const Mask& m, int y) {
    for (int z = 0; z < 12; ++z)
      for (int x = 42; x < 50; ++x)
        if (m.at(x, y, z)) return false;
    return true;
  };
  auto liverKept = [](const Mask& m) {
    for (int z = 0; z < 12; ++z)
      for (int x = 4; x < 28; ++x)
        if (!m.at(x, 30, z)) return false;
    return true;
  };
  for (const Volume<float>* ct : {&back, &front}) {
    Mask ungated = kept;
    reassessCutPieces(ungated, kept, *ct, p);
    EXPECT_TRUE(organGone(ungated, ct == &back ? 45 : 14)) << "without the gate the part should go";
    EXPECT_TRUE(liverKept(ungated));
  }
  p.leftCoreMinPosteriorPosition = 0.25;
  Mask m = kept;
  reassessCutPieces(m, kept, back, p);
  EXPECT_TRUE(organGone(m, 45)) << "the posterior part is the spleen's side";
  EXPECT_TRUE(liverKept(m));
  Mask anterior = kept;
  reassessCutPieces(anterior, kept, front, p);
  EXPECT_EQ(anterior.data, kept.data) << "the anterior part is left lobe";
  const PosteriorAxis yAnterior{0, -1, 0};
  Mask flippedBack = kept, flippedFront = kept;
  reassessCutPieces(flippedBack, kept, back, p, kIndexAxesLPS, yAnterior);
  EXPECT_EQ(flippedBack.data, kept.data);
  reassessCutPieces(flippedFront, kept, front, p, kIndexAxesLPS, yAnterior);
  EXPECT_TRUE(organGone(flippedFront, 14));
}

TEST(PostProcessing, SpreadLimitKeepsAnEvenOrganAnOrgan) {
  PostProcessingParameters p;
  p.pieceContrastHU = 3;
  p.pieceReachMM = 30;
  p.pieceMaxSpreadHU = 6;
  CutOrgan c(110.f);
  Mask m = c.after;
  reassessCutPieces(m, c.before, c.ct, p);
  for (int z = 0; z < 4; ++z)
    for (int x = 34; x < 50; ++x) EXPECT_EQ(m.at(x, 30, z), 0) << "organ kept at x " << x << ", slice " << z;
}

namespace {
// The liver (x < 30) continues into a lobe (30 <= x < 42, also liver, 100 HU)
// pressed into a brighter organ (42 <= x < 58, organHU); the per-slice cuts
// erased lobe and organ together on every slice: one 3D piece.
struct CutLobeAndOrgan {
  Volume<float> ct;
  Mask before, after;
  explicit CutLobeAndOrgan(float organHU)
      : ct(twoRegion(64, 60, 10, 100.f, organHU, [](int x, int, int) { return x < 42; })),
        before(maskOf(64, 60, 10, [](int x, int y, int) { return x >= 4 && x < 58 && y >= 5 && y < 55; })),
        after(maskOf(64, 60, 10, [](int x, int y, int) { return x >= 4 && x < 30 && y >= 5 && y < 55; })) {
    addNoise(ct, 5.0);
  }
};
} // namespace

TEST(PostProcessing, SplitCutPieceGivesBackTheLobeButNotTheBrighterOrgan) {
  PostProcessingParameters p;
  p.splitPieceHU = 3;
  CutLobeAndOrgan c(110.f);
  Mask m = c.after;
  splitCutPieces(m, c.before, c.ct, p);
  for (int z = 0; z < 10; ++z) {
    for (int x = 30; x < 39; ++x) EXPECT_EQ(m.at(x, 30, z), 1) << "lobe lost at x " << x << ", slice " << z;
    for (int x = 45; x < 58; ++x) EXPECT_EQ(m.at(x, 30, z), 0) << "organ back at x " << x << ", slice " << z;
    EXPECT_EQ(m.at(32, 5, z), 1) << "lobe rim (piece border) lost, slice " << z;
    EXPECT_EQ(m.at(50, 5, z), 0) << "organ rim back, slice " << z;
  }
  Mask off = c.after;
  splitCutPieces(off, c.before, c.ct, PostProcessingParameters{});
  EXPECT_EQ(off.data, c.after.data);
}

TEST(PostProcessing, SplitCutPieceLeavesAPieceWithoutABrighterPartErased) {
  // All at the liver's level (nothing to split off: a lobe or nodule the cut
  // decided on) and a darker organ: the rule gives nothing back.
  PostProcessingParameters p;
  p.splitPieceHU = 3;
  for (float hu : {100.f, 80.f}) {
    CutLobeAndOrgan c(hu);
    Mask m = c.after;
    splitCutPieces(m, c.before, c.ct, p);
    EXPECT_EQ(m.data, c.after.data) << hu << " HU";
  }
}

namespace {
// A kept liver block (x 10..49, y 5..54, 100 HU) and four pieces the graph cut
// held and the post-processing erased: A at its left end, posterior (y >= 35),
// 106 HU on slices 0-3; C at the same place at the liver's level on slices
// 6-9; B at the left end, anterior (y < 20), 106 HU; D at the right end
// (x < 10), posterior, 106 HU.
struct ErasedPieces {
  static bool inA(int x, int y, int z) { return x >= 50 && x < 62 && y >= 35 && y < 55 && z < 4; }
  static bool inC(int x, int y, int z) { return x >= 50 && x < 62 && y >= 35 && y < 55 && z >= 6; }
  static bool inB(int x, int y, int) { return x >= 50 && x < 62 && y >= 5 && y < 20; }
  static bool inD(int x, int y, int) { return x >= 2 && x < 10 && y >= 35 && y < 55; }
  static bool inKept(int x, int y, int) { return x >= 10 && x < 50 && y >= 5 && y < 55; }
  Volume<float> ct = twoRegion(70, 60, 10, 106.f, 100.f,
                               [](int x, int y, int z) { return inA(x, y, z) || inB(x, y, z) || inD(x, y, z); });
  Mask kept = maskOf(70, 60, 10, inKept);
  Mask cut = maskOf(70, 60, 10, [](int x, int y, int z) {
    return inKept(x, y, z) || inA(x, y, z) || inB(x, y, z) || inC(x, y, z) || inD(x, y, z);
  });
  ErasedPieces() { addNoise(ct, 5.0); }
  static PostProcessingParameters params() {
    PostProcessingParameters p;
    p.guardOrganHU = 2;
    p.pieceMinVolumeMM3 = 200;
    return p;
  }
};
} // namespace

TEST(PostProcessing, OrganGuardTakesOnlyTheBrighterPosteriorPieceAtTheLeftEnd) {
  const ErasedPieces s;
  const Mask organ = erasedOrganPieces(s.cut, s.kept, s.ct, ErasedPieces::params());
  ASSERT_TRUE(organ.sameGrid(s.kept));
  size_t wrong = 0, inA = 0;
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 70; ++x) {
        wrong += organ.at(x, y, z) != uint8_t(ErasedPieces::inA(x, y, z));
        inA += ErasedPieces::inA(x, y, z);
      }
  EXPECT_EQ(wrong, 0u) << "the organ is A only: C is at the liver's level, B anterior, D at the right end";
  // The rule off, or a guard above the organ's contrast: nothing.
  PostProcessingParameters off = ErasedPieces::params();
  off.guardOrganHU = 0;
  EXPECT_EQ(erasedOrganPieces(s.cut, s.kept, s.ct, off).size(), 0u);
  off.guardOrganHU = 10;
  EXPECT_EQ(countNonZero(erasedOrganPieces(s.cut, s.kept, s.ct, off)), 0u);
  // What the refinement grew back of A goes again, the rest stays.
  Mask grown = maskOf(70, 60, 10, [](int x, int y, int z) {
    return ErasedPieces::inKept(x, y, z) || ErasedPieces::inA(x, y, z) || ErasedPieces::inB(x, y, z);
  });
  EXPECT_EQ(keepOrganOut(grown, organ), inA);
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 70; ++x)
        ASSERT_EQ(grown.at(x, y, z), uint8_t(ErasedPieces::inKept(x, y, z) || ErasedPieces::inB(x, y, z)));
  EXPECT_EQ(keepOrganOut(grown, Mask()), 0u) << "an empty organ mask erases nothing";
}

TEST(PostProcessing, OrganGuardIsTheSameOnAnyThreadCount) {
  // The smoothing runs over slices in parallel (and only on the rows the
  // pieces' levels read): the organ mask must not depend on the split.
  const ErasedPieces s;
  PostProcessingParameters p = ErasedPieces::params();
  p.guardVoxelHU = 1;  // per-voxel levels: any difference in the smoothing shows
  const Mask one = erasedOrganPieces(s.cut, s.kept, s.ct, p, kIndexAxesLPS, kIndexAxesLPSPosterior, 1);
  ASSERT_GT(countNonZero(one), 0u);
  for (int threads : {2, 3, 7})
    EXPECT_EQ(erasedOrganPieces(s.cut, s.kept, s.ct, p, kIndexAxesLPS, kIndexAxesLPSPosterior, threads).data, one.data)
        << threads << " threads";
}

namespace {
// A kept liver block (100 HU) holding three 150 HU parts: K at its inferior
// (low z), posterior (high y) corner (the kidney the cut took), V at the same
// place at its superior end (a vessel trunk), A inferior but anterior.
struct BrightParts {
  static bool inK(int x, int y, int z) { return x >= 10 && x < 25 && y >= 42 && y < 55 && z < 8; }
  static bool inV(int x, int y, int z) { return x >= 10 && x < 25 && y >= 42 && y < 55 && z >= 22; }
  static bool inA(int x, int y, int z) { return x >= 10 && x < 25 && y >= 5 && y < 18 && z < 8; }
  static bool inKept(int x, int y, int) { return x >= 5 && x < 55 && y >= 5 && y < 55; }
  Volume<float> ct = twoRegion(60, 60, 30, 150.f, 100.f,
                               [](int x, int y, int z) { return inK(x, y, z) || inV(x, y, z) || inA(x, y, z); });
  Mask kept = maskOf(60, 60, 30, inKept);
  BrightParts() { addNoise(ct, 5.0); }
  static PostProcessingParameters params() {
    PostProcessingParameters p;
    p.brightPartHU = 15;
    p.brightPartMinVolumeMM3 = 500;
    return p;
  }
  // Erased voxels inside the part's box, and erased voxels farther than 3 voxels from it.
  static std::pair<size_t, size_t> erased(const Mask& before, const Mask& after, bool (*part)(int, int, int)) {
    size_t inside = 0, away = 0;
    for (int z = 0; z < before.nz; ++z)
      for (int y = 0; y < before.ny; ++y)
        for (int x = 0; x < before.nx; ++x) {
          if (!before.at(x, y, z) || after.at(x, y, z)) continue;
          bool near = false;
          for (int d = -3; d <= 3 && !near; ++d)
            near = part(x + d, y, z) || part(x, y + d, z) || part(x, y, z + d);
          if (part(x, y, z)) ++inside;
          else if (!near) ++away;
        }
    return {inside, away};
  }
};
} // namespace

TEST(PostProcessing, BrightInferiorPosteriorPartOfTheKeptMaskIsErased) {
  const BrightParts s;
  Mask m = s.kept;
  eraseBrightInferiorParts(m, s.ct, BrightParts::params());
  size_t kCore = 0, kLeft = 0, vOrA = 0;
  for (int z = 0; z < 30; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 60; ++x) {
        const bool core = x >= 12 && x < 23 && y >= 44 && y < 53 && z < 6;
        kCore += core;
        kLeft += core && m.at(x, y, z);
        vOrA += (BrightParts::inV(x, y, z) || BrightParts::inA(x, y, z)) && !m.at(x, y, z);
      }
  EXPECT_EQ(kLeft, 0u) << "of " << kCore << " core voxels of the inferior posterior part";
  EXPECT_EQ(vOrA, 0u) << "the superior and the anterior part are liver";
  EXPECT_EQ(BrightParts::erased(s.kept, m, BrightParts::inK).second, 0u) << "nothing erased away from it";
  // Superior = -z: the part at high z is now the inferior one.
  Mask flipped = s.kept;
  eraseBrightInferiorParts(flipped, s.ct, BrightParts::params(), kIndexAxesLPSPosterior, {0, 0, -1});
  EXPECT_GT(BrightParts::erased(s.kept, flipped, BrightParts::inV).first, 0u);
  EXPECT_EQ(BrightParts::erased(s.kept, flipped, BrightParts::inV).second, 0u);
  // Off, or a contrast above the parts': nothing.
  PostProcessingParameters off = BrightParts::params();
  off.brightPartHU = 0;
  Mask same = s.kept;
  eraseBrightInferiorParts(same, s.ct, off);
  EXPECT_EQ(same.data, s.kept.data);
  off.brightPartHU = 60;
  eraseBrightInferiorParts(same, s.ct, off);
  EXPECT_EQ(same.data, s.kept.data);
}

TEST(PostProcessing, OrganGuardFollowsThePatientAxes) {
  // With image x = patient right, D lies at the liver's left end (and is
  // posterior): D is the organ, A (now at the right end) is not.
  const ErasedPieces s;
  const LeftAxis xRight{-1, 0, 0};
  const Mask organ = erasedOrganPieces(s.cut, s.kept, s.ct, ErasedPieces::params(), xRight);
  size_t wrong = 0;
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 70; ++x) wrong += organ.at(x, y, z) != uint8_t(ErasedPieces::inD(x, y, z));
  EXPECT_EQ(wrong, 0u);
  // With image y = patient anterior, B is the posterior piece at the left end.
  const Mask flipped = erasedOrganPieces(s.cut, s.kept, s.ct, ErasedPieces::params(), kIndexAxesLPS, {0, -1, 0});
  wrong = 0;
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 70; ++x) wrong += flipped.at(x, y, z) != uint8_t(ErasedPieces::inB(x, y, z));
  EXPECT_EQ(wrong, 0u);
}

TEST(PostProcessing, OrganGuardVoxelLevelLetsTheLiverOfAMixedPieceBack) {
  // One erased piece at the left, posterior end: 106 HU on slices 0-4 (the
  // organ), the liver's 100 HU on slices 5-9 (liver cut off with it). Its
  // median is brighter than the liver, so the whole piece is an organ; with
  // guardVoxelHU only its bright voxels are (slices 4-5 lie in between: the
  // level is smoothed over three slices).
  auto inPiece = [](int x, int y, int) { return x >= 50 && x < 62 && y >= 35 && y < 55; };
  Volume<float> ct = twoRegion(70, 60, 10, 106.f, 100.f, [&](int x, int y, int z) { return inPiece(x, y, z) && z < 6; });
  addNoise(ct, 5.0);
  const Mask kept = maskOf(70, 60, 10, ErasedPieces::inKept);
  const Mask cut = maskOf(70, 60, 10, [&](int x, int y, int z) { return ErasedPieces::inKept(x, y, z) || inPiece(x, y, z); });
  PostProcessingParameters p = ErasedPieces::params();
  const Mask whole = erasedOrganPieces(cut, kept, ct, p);
  p.guardVoxelHU = 2;
  const Mask bright = erasedOrganPieces(cut, kept, ct, p);
  size_t wholeWrong = 0, brightMissed = 0, liverTaken = 0;
  for (int z = 0; z < 10; ++z)
    for (int y = 35; y < 55; ++y)
      for (int x = 50; x < 62; ++x) {
        wholeWrong += !whole.at(x, y, z);
        if (z <= 3) brightMissed += !bright.at(x, y, z);
        if (z >= 7) liverTaken += bright.at(x, y, z);
      }
  EXPECT_EQ(wholeWrong, 0u) << "guardVoxelHU 0: the whole piece stays out";
  EXPECT_EQ(brightMissed, 0u);
  EXPECT_EQ(liverTaken, 0u) << "the liver part of the piece may come back";
  EXPECT_EQ(countNonZero(bright) + 0, countNonZero(maskOf(70, 60, 10, [&](int x, int y, int z) { return bright.at(x, y, z) && inPiece(x, y, z); })));
}
