// FLASH landmark alignment, point location on the sphere and registration
// through the sphere on generated shapes with known answers.
#include <algorithm>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkPolyData.h>

#include "MappingTestMeshes.h"
#include "mapping/FlashMap.h"
#include "mapping/MapQuality.h"
#include "mapping/MappingGeometry.h"
#include "mapping/MappingLandmarks.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/SphericalRegistration.h"

using namespace hepatica;

TEST(FlashMapTest, BringsLandmarksTogetherWithoutFolds) {
  const TriMesh source = test::liverLike(24);
  const TriMesh target = test::twistedBlob(source, 0.009);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const std::vector<int> lmSource = test::sixExtremes(source), lmTarget = test::sixExtremes(target);
  ASSERT_NE(lmSource, lmTarget) << "the test needs landmarks that are not trivially aligned";
  const FlashResult r = flashMap(source, s1.sphere, lmSource, test::landmarkRows(s2.sphere, lmTarget));
  const double edge = meanEdgeLength(r.sphere, source.F);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  EXPECT_GT(r.before.mean, 3 * edge);
  EXPECT_TRUE(r.exactLandmarks);
  EXPECT_LT(r.after.mean, 0.01 * edge) << "before " << r.before.mean << ", after similarity " << r.afterSimilarity.mean;
  const double angle = evaluateMap(source, r.sphere).angleDistortionMean;
  EXPECT_LT(angle, 5.0);
  RecordProperty("angle_distortion_mean_deg", std::to_string(angle));
  std::printf("FLASH: mismatch %.4g -> %.4g -> %.3g (mean edge %.4g), %d iterations, angle distortion %.3f deg, %.3f s\n",
              r.before.mean, r.afterSimilarity.mean, r.after.mean, edge, r.iterations, angle, r.seconds);
}

// The default repairs the folds and moves the landmarks on patches, the rest
// of the harmonic map held: every system is smaller than half the mesh, and
// the map is as good as the whole-sphere loop's (bijective, exact landmarks,
// angle distortion no larger).
TEST(FlashMapTest, LocalRepairSolvesSmallSystemsAndKeepsTheQuality) {
  const TriMesh source = test::liverLike(24);
  const TriMesh target = test::twistedBlob(source, 0.009);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const std::vector<int> lm = test::sixExtremes(source);
  const Matrix3Xr targets = test::landmarkRows(s2.sphere, test::sixExtremes(target));
  FlashOptions whole;
  whole.localRepair = false;
  const FlashResult a = flashMap(source, s1.sphere, lm, targets, whole);
  const FlashResult b = flashMap(source, s1.sphere, lm, targets);
  ASSERT_GT(b.initialOverlaps, 0) << "the test needs a harmonic map that folds";
  EXPECT_EQ(a.patches, 0);
  EXPECT_GT(b.patches, 0);
  EXPECT_GT(b.largestPatch, 0);
  EXPECT_LT(b.largestPatch, source.vertexCount() / 2);
  EXPECT_EQ(b.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(source, b.sphere).flippedTriangles, 0);
  EXPECT_TRUE(b.exactLandmarks);
  const double edge = meanEdgeLength(b.sphere, source.F);
  EXPECT_LT(b.after.mean, 0.01 * edge);
  const double angleWhole = evaluateMap(source, a.sphere).angleDistortionMean;
  const double angleLocal = evaluateMap(source, b.sphere).angleDistortionMean;
  EXPECT_LE(angleLocal, angleWhole);
  std::printf("local repair: %d patches (largest %d free vertices of %d), angle distortion %.3f deg (whole sphere %.3f), "
              "factorisations %d (whole sphere %d)\n",
              b.patches, b.largestPatch, source.vertexCount(), angleLocal, angleWhole, b.solves.factorizations,
              a.solves.factorizations);
}

// A patch that would cover more than half the sphere is not worth it: the
// loop runs on the whole sphere instead, and says so.
TEST(FlashMapTest, LocalRepairFallsBackToTheWholeSphere) {
  const TriMesh source = test::liverLike(10);
  const TriMesh target = test::twistedBlob(source, 0.008);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  FlashOptions o;
  o.patchRings = 1000;
  const FlashResult r = flashMap(source, s1.sphere, test::sixExtremes(source), test::landmarkRows(s2.sphere, test::sixExtremes(target)), o);
  EXPECT_EQ(r.patches, 0);
  EXPECT_NE(std::find(r.notes.begin(), r.notes.end(), "local repair did not succeed; bijectivity loop on the whole sphere"),
            r.notes.end());
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_LT(r.after.mean, 0.01 * meanEdgeLength(r.sphere, source.F));
}

// A coarse mesh (1,002 vertices) once left a sliver with |mu| = 0.9991 in the
// plane that turned over on the sphere: fold-freeness is now checked on the
// sphere too, and the loop goes on until both hold.
TEST(FlashMapTest, CoarseMeshIsFoldFreeOnTheSphere) {
  const TriMesh source = test::liverLike(10);
  const TriMesh target = test::twistedBlob(source, 0.008);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const std::vector<int> lmSource = test::sixExtremes(source), lmTarget = test::sixExtremes(target);
  const FlashResult r = flashMap(source, s1.sphere, lmSource, test::landmarkRows(s2.sphere, lmTarget));
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  EXPECT_LT(r.after.mean, 0.01 * meanEdgeLength(r.sphere, source.F));
}

// FLASH with the bijectivity loop, the continuations and the pole fix off:
// at a twist of 0.008 rad/mm the landmark-constrained harmonic map folds.
namespace {
FlashOptions switchedOffFlash() {
  FlashOptions o;
  o.maxIterations = 0;
  o.exactLandmarks = false;
  o.poleFix = false;
  return o;
}
} // namespace

// With the bijectivity loop and the continuations switched off the
// landmark-constrained harmonic map folds: it is refused with the count,
// never returned.
TEST(FlashMapTest, FoldedMapIsRefusedWithTheCount) {
  const TriMesh source = test::liverLike(10);
  const TriMesh target = test::twistedBlob(source, 0.008);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  FlashOptions o = switchedOffFlash();
  o.closestFoldFree = false; // the strict behaviour: no fold-free fallback
  try {
    flashMap(source, s1.sphere, test::sixExtremes(source), test::landmarkRows(s2.sphere, test::sixExtremes(target)), o);
    FAIL() << "a folded map was returned";
  } catch (const FoldedMapError& e) {
    EXPECT_GT(e.foldedTriangles, 0);
    EXPECT_NE(std::string(e.what()).find(std::to_string(e.foldedTriangles) + " triangles stay folded"), std::string::npos)
        << e.what();
  }
  o.requireBijective = false;
  const FlashResult r = flashMap(source, s1.sphere, test::sixExtremes(source), test::landmarkRows(s2.sphere, test::sixExtremes(target)), o);
  EXPECT_GT(r.flippedTriangles, 0);
}

// The same switched-off FLASH by default: no flow to run (exactLandmarks
// off), so the fold-free map it returns is the aligned conformal map, with
// the landmarks it leaves short named.
TEST(FlashMapTest, FoldedMapFallsBackToTheAlignedConformalMap) {
  const TriMesh source = test::liverLike(10);
  const TriMesh target = test::twistedBlob(source, 0.008);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const FlashOptions o = switchedOffFlash();
  const FlashResult r = flashMap(source, s1.sphere, test::sixExtremes(source), test::landmarkRows(s2.sphere, test::sixExtremes(target)), o);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_TRUE(r.closestFoldFree);
  EXPECT_EQ(r.flowSteps, 0);
  EXPECT_NEAR(r.after.mean, r.afterSimilarity.mean, 1e-9) << "not the aligned conformal map";
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings.front().find("landmarks not met"), std::string::npos) << r.warnings.front();
}

// A twist three times the other tests' (0.024 rad/mm): the local repair and
// the whole-sphere loop leave hundreds of folds (FoldedMapError before
// session 5); the landmark flow on the sphere carries the landmarks from the
// aligned conformal map to their targets instead.
TEST(FlashMapTest, LargeTwistThatFoldedIsCarriedToExactLandmarks) {
  const TriMesh source = test::liverLike(24);
  const TriMesh target = test::twistedBlob(source, 0.024);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const FlashResult r = flashMap(source, s1.sphere, test::sixExtremes(source), test::landmarkRows(s2.sphere, test::sixExtremes(target)));
  EXPECT_GT(r.flowSteps, 0);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  EXPECT_TRUE(r.exactLandmarks);
  EXPECT_LT(r.after.mean, 0.01 * meanEdgeLength(r.sphere, source.F));
  EXPECT_NE(std::find_if(r.notes.begin(), r.notes.end(), [](const std::string& n) { return n.find("flow on the sphere") != std::string::npos; }),
            r.notes.end());
}

/// liverLike(10) on the sphere with its six extreme vertices as landmarks,
/// and targets where the first and third (+x and +y) are swapped: the
/// landmark triangles would have to turn inside out to meet them all.
struct SwappedExtremes {
  TriMesh source = test::liverLike(10);
  SphericalConformalResult s1 = sphericalConformalMap(source);
  std::vector<int> lm = test::sixExtremes(source);
  Matrix3Xr targets = test::landmarkRows(s1.sphere, swappedFirstAndThird(lm));
  static std::vector<int> swappedFirstAndThird(std::vector<int> v) {
    std::swap(v[0], v[2]);
    return v;
  }
};

// Two landmarks' targets swapped: the map would have to turn triangles of
// landmarks inside out, so no fold-free map meets them all. gamma being a
// soft weight, FLASH returns the closest fold-free map it finds, with a
// warning naming the landmarks not met and the turned-over triangles.
TEST(FlashMapTest, SwappedLandmarksGiveTheClosestFoldFreeMapWithAWarning) {
  const SwappedExtremes c;
  const TriMesh& source = c.source;
  const auto& s1 = c.s1;
  const std::vector<int>& lm = c.lm;
  const Matrix3Xr& targets = c.targets;
  const FlashResult r = flashMap(source, s1.sphere, lm, targets);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  EXPECT_TRUE(r.closestFoldFree);
  EXPECT_FALSE(r.exactLandmarks);
  ASSERT_FALSE(r.unmetLandmarks.empty());
  ASSERT_FALSE(r.crossedTriangles.empty());
  const double edge = meanEdgeLength(r.sphere, source.F);
  for (size_t i = 0; i < lm.size(); ++i) {
    const double d = (r.sphere.row(lm[i]) - targets.row(Eigen::Index(i))).norm();
    const bool listed = std::any_of(r.unmetLandmarks.begin(), r.unmetLandmarks.end(), [&](const UnmetLandmark& u) {
      return u.index == int(i) && std::abs(u.distance - d) < 1e-12;
    });
    EXPECT_EQ(listed, d > 0.01 * edge) << "landmark " << i + 1 << " at " << d / edge << " mean edges";
  }
  ASSERT_EQ(r.warnings.size(), 1u);
  const std::string& w = r.warnings.front();
  EXPECT_NE(w.find("landmarks not met"), std::string::npos) << w;
  EXPECT_NE(w.find("closest fold-free map"), std::string::npos) << w;
  EXPECT_NE(w.find(std::to_string(r.unmetLandmarks.front().index + 1) + " ("), std::string::npos) << w;
  EXPECT_NE(w.find("do not lie in the same order"), std::string::npos) << w;
  std::printf("swapped landmarks: %s\n", w.c_str());
}

// The swap puts landmark triangles in opposite order; leaving out the
// fewest landmarks that make the others agree (here the swapped pair and a
// third), FLASH meets the others exactly. Without the leave-out (session 6)
// the closest flow misses more.
TEST(FlashMapTest, SwappedLandmarksLeftOutTheOthersMetExactly) {
  const SwappedExtremes c;
  const TriMesh& source = c.source;
  const auto& s1 = c.s1;
  const std::vector<int>& lm = c.lm;
  const Matrix3Xr& targets = c.targets;
  const FlashResult r = flashMap(source, s1.sphere, lm, targets);
  const std::vector<int>& out = r.leftOutLandmarks;
  ASSERT_FALSE(out.empty());
  EXPECT_LE(out.size(), 3u);
  auto isOut = [&](int i) { return std::find(out.begin(), out.end(), i) != out.end(); };
  EXPECT_TRUE(isOut(0) || isOut(2)) << "neither of the swapped pair left out";
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  EXPECT_TRUE(r.closestFoldFree);
  EXPECT_FALSE(r.exactLandmarks);
  const double edge = meanEdgeLength(r.sphere, source.F);
  for (size_t i = 0; i < lm.size(); ++i)
    if (!isOut(int(i))) EXPECT_LT((r.sphere.row(lm[i]) - targets.row(Eigen::Index(i))).norm(), 0.01 * edge) << "landmark " << i + 1;
  ASSERT_FALSE(r.unmetLandmarks.empty());
  for (const UnmetLandmark& u : r.unmetLandmarks) EXPECT_TRUE(isOut(u.index)) << "landmark " << u.index + 1 << " unmet";
  ASSERT_EQ(r.warnings.size(), 1u);
  std::string named = std::to_string(out.front() + 1);
  for (size_t i = 1; i < out.size(); ++i) named += ", " + std::to_string(out[i] + 1);
  EXPECT_NE(r.warnings.front().find(named + " left out"), std::string::npos) << r.warnings.front();

  FlashOptions session6;
  session6.leaveOutCrossed = false;
  const FlashResult old = flashMap(source, s1.sphere, lm, targets, session6);
  EXPECT_TRUE(old.leftOutLandmarks.empty());
  EXPECT_GT(old.unmetLandmarks.size(), r.unmetLandmarks.size());
  std::printf("swapped, left out: angle %.2f deg, unmet %zu; without leaving out: angle %.2f deg, unmet %zu\n",
              evaluateMap(source, r.sphere).angleDistortionMean, r.unmetLandmarks.size(),
              evaluateMap(source, old.sphere).angleDistortionMean, old.unmetLandmarks.size());
}

// Landmark triangles in opposite order: the whole-sphere loop and the
// coarse-to-fine repair cannot turn them over, so after the local repair
// FLASH goes straight to the landmark flow (crossedToFlow). The same closest
// fold-free map, with the unmet landmarks named, for far fewer solves: no
// loop iterations (before: the 40 of the whole-sphere loop).
TEST(FlashMapTest, CrossedLandmarksSkipTheWholeSphereLoop) {
  const SwappedExtremes c;
  const TriMesh& source = c.source;
  const auto& s1 = c.s1;
  const std::vector<int>& lm = c.lm;
  const Matrix3Xr& targets = c.targets;
  FlashOptions before;
  before.crossedToFlow = false;
  const FlashResult r = flashMap(source, s1.sphere, lm, targets), old = flashMap(source, s1.sphere, lm, targets, before);
  auto solves = [](const FlashResult& f) { return f.solves.factorizations + f.solves.directSolves + f.solves.iterativeSolves; };
  auto noted = [](const FlashResult& f, const std::string& what) {
    return std::any_of(f.notes.begin(), f.notes.end(), [&](const std::string& n) { return n.find(what) != std::string::npos; });
  };
  ASSERT_FALSE(r.crossedTriangles.empty());
  EXPECT_TRUE(noted(r, "lie in opposite order on the two spheres: the landmark flow next (no whole-sphere loop)"));
  EXPECT_FALSE(noted(r, "bijectivity loop on the whole sphere"));
  EXPECT_TRUE(noted(old, "bijectivity loop on the whole sphere")) << "the test needs a case where the loop ran before";
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  EXPECT_TRUE(r.closestFoldFree);
  ASSERT_FALSE(r.unmetLandmarks.empty());
  ASSERT_EQ(r.warnings.size(), 1u);
  for (const UnmetLandmark& u : r.unmetLandmarks)
    EXPECT_NE(r.warnings.front().find(std::to_string(u.index + 1) + " ("), std::string::npos) << r.warnings.front();
  EXPECT_EQ(r.unmetLandmarks.size(), old.unmetLandmarks.size());
  EXPECT_LE(solves(r), 200) << "solves before: " << solves(old);
  EXPECT_LT(solves(r), solves(old));
  std::printf("crossed landmarks: %d solves, %d flow steps (before %d solves, %d loop iterations, %d flow steps); angle %.3f deg "
              "(before %.3f), unmet %zu\n",
              solves(r), r.flowSteps, solves(old), old.iterations, old.flowSteps, evaluateMap(source, r.sphere).angleDistortionMean,
              evaluateMap(source, old.sphere).angleDistortionMean, r.unmetLandmarks.size());
}

// With closestFoldFree off, the same pair is refused with the turned-over
// landmark triangles named, as before.
TEST(FlashMapTest, SwappedLandmarksAreNamedInTheErrorWhenStrict) {
  const SwappedExtremes c;
  FlashOptions o;
  o.closestFoldFree = false;
  try {
    const FlashResult r = flashMap(c.source, c.s1.sphere, c.lm, c.targets, o);
    FAIL() << "a map was returned for swapped landmarks (flips " << r.flippedTriangles << ")";
  } catch (const FoldedMapError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("do not lie in the same order"), std::string::npos) << m;
    EXPECT_NE(m.find("(1, "), std::string::npos) << m;
  }
}

// Where FLASH meets the landmarks without the flow, the new fallbacks do not
// run: the same map to the last bit with closestFoldFree and relaxFlow on or
// off, and no warning.
TEST(FlashMapTest, ConsistentPairIsUnchangedByTheFallbacks) {
  const TriMesh source = test::liverLike(24);
  const TriMesh target = test::twistedBlob(source, 0.009);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const Matrix3Xr targets = test::landmarkRows(s2.sphere, test::sixExtremes(target));
  const FlashResult r = flashMap(source, s1.sphere, test::sixExtremes(source), targets);
  FlashOptions off;
  off.closestFoldFree = false, off.relaxFlow = false, off.leaveOutCrossed = false;
  const FlashResult strict = flashMap(source, s1.sphere, test::sixExtremes(source), targets, off);
  EXPECT_EQ(r.flowSteps, 0);
  EXPECT_FALSE(r.closestFoldFree);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(r.unmetLandmarks.empty());
  EXPECT_EQ((r.sphere - strict.sphere).cwiseAbs().maxCoeff(), 0.0);
}

// A map the landmark flow rescued (the large twist above) is relaxed with the
// landmarks held: lower angle distortion, still no flip, landmarks exact.
TEST(FlashMapTest, RelaxationAfterTheFlowLowersTheDistortion) {
  const TriMesh source = test::liverLike(24);
  const TriMesh target = test::twistedBlob(source, 0.024);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const Matrix3Xr targets = test::landmarkRows(s2.sphere, test::sixExtremes(target));
  FlashOptions noRelax;
  noRelax.relaxFlow = false;
  const FlashResult flowOnly = flashMap(source, s1.sphere, test::sixExtremes(source), targets, noRelax);
  const FlashResult r = flashMap(source, s1.sphere, test::sixExtremes(source), targets);
  ASSERT_GT(r.flowSteps, 0);
  std::string notes;
  for (const std::string& n : r.notes) notes += n + "; ";
  ASSERT_GT(r.relaxedAngleBefore, 0.0) << "relaxation did not run: " << notes;
  EXPECT_LT(r.relaxedAngleAfter, r.relaxedAngleBefore);
  const double before = evaluateMap(source, flowOnly.sphere).angleDistortionMean, after = evaluateMap(source, r.sphere).angleDistortionMean;
  EXPECT_LT(after, before);
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  EXPECT_TRUE(r.exactLandmarks);
  EXPECT_LT(r.after.max, 0.01 * meanEdgeLength(r.sphere, source.F));
  std::printf("relaxation after the flow: angle distortion %.3f -> %.3f deg\n", before, after);
}

TEST(FlashMapTest, RefusesBadLandmarks) {
  const TriMesh m = test::liverLike(8);
  const auto s = sphericalConformalMap(m);
  EXPECT_THROW(flashMap(m, s.sphere, {1, 2}, test::landmarkRows(s.sphere, {1, 2})), std::invalid_argument);
  EXPECT_THROW(flashMap(m, s.sphere, {1, 2, 3}, test::landmarkRows(s.sphere, {1, 2})), std::invalid_argument);
  EXPECT_THROW(flashMap(m, s.sphere, {1, 1, 3}, test::landmarkRows(s.sphere, {1, 2, 3})), std::invalid_argument);
  EXPECT_THROW(flashMap(m, s.sphere, {1, 2, 1 << 30}, test::landmarkRows(s.sphere, {1, 2, 3})), std::invalid_argument);
  try {
    flashMap(m, s.sphere, {4, 1, 2, 1}, test::landmarkRows(s.sphere, {4, 1, 2, 3}));
    ADD_FAILURE() << "two landmarks on one vertex were accepted";
  } catch (const std::invalid_argument& e) {
    // The user has to know which two of their landmarks collide.
    EXPECT_NE(std::string(e.what()).find("landmarks 2 and 4"), std::string::npos) << e.what();
  }
}

TEST(LandmarksTest, MatchByLabelAndSubset) {
  LabeledPoints a, b;
  a.labels = {"1", "2", "3", "4"};
  b.labels = {"4", "3", "2", "1"};
  a.points = b.points = Matrix3Xr::Identity(4, 3);
  b.points.row(0) << 9, 9, 9; // label "4"
  LandmarkPairs p = matchLandmarks(a, b);
  ASSERT_EQ(p.labels.size(), 4u);
  EXPECT_EQ(p.target.row(3), Eigen::RowVector3d(9, 9, 9));
  p = matchLandmarks(a, b, {"1", "2", "4"});
  EXPECT_EQ(p.labels, (std::vector<std::string>{"1", "2", "4"}));
  b.labels[0] = "X";
  EXPECT_THROW(matchLandmarks(a, b), std::invalid_argument);
  EXPECT_THROW(matchLandmarks(a, b, {"1", "2"}), std::invalid_argument);
}

TEST(LandmarksTest, SnapWarnsWhenFar) {
  const TriMesh m = test::icosphere(6);
  Matrix3Xr pts(2, 3);
  pts.row(0) = m.V.row(5) * 1.0001;
  pts.row(1) = m.V.row(7) * 2.0;
  const SnappedLandmarks s = snapToVertices(m, pts, {"near", "far"});
  EXPECT_EQ(s.vertices, (std::vector<int>{5, 7}));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("far"), std::string::npos);
}

TEST(SphereLocatorTest, LocatesRandomPointsExactly) {
  const TriMesh m = test::icosphere(10);
  SphereLocator locator(m.V, m.F, 1.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const SphereSample s = locator.locate(p);
    ASSERT_TRUE(s.exact);
    EXPECT_GE(s.bary.minCoeff(), 0.0);
    EXPECT_NEAR(s.bary.sum(), 1.0, 1e-12);
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) q += s.bary[k] * m.V.row(m.F(s.face, k)).transpose();
    EXPECT_LT((q.normalized() - p).norm(), 1e-9);
  }
}

TEST(SphericalRegistrationTest, RotatedScaledCopyGivesIdentity) {
  const TriMesh source = test::liverLike(20);
  TriMesh target = source;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  target.V = (1.35 * source.V * R.transpose()).rowwise() + Eigen::RowVector3d(10, -20, 5);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const std::vector<int> lm = test::sixExtremes(source);
  const FlashResult f = flashMap(source, s1.sphere, lm, test::landmarkRows(s2.sphere, lm));
  ASSERT_EQ(f.flippedTriangles, 0);
  const SphericalCorrespondence corr(target, s2.sphere);
  const RegistrationResult r = registerThroughSphere(source, f.sphere, corr);
  const double edge = meanEdgeLength(target.V, target.F);
  const double err = (r.registered - target.V).rowwise().norm().maxCoeff();
  EXPECT_LT(err, 0.01 * edge) << "vertex i must land on target vertex i";
  EXPECT_EQ(r.inexact, 0);
  EXPECT_LT(r.distanceToTarget.cwiseAbs().maxCoeff(), 1e-6 * edge * 100);

  // Data transfer through the same correspondence: values follow the vertices.
  auto values = vtkSmartPointer<vtkDoubleArray>::New();
  auto labels = vtkSmartPointer<vtkIntArray>::New();
  values->SetNumberOfTuples(target.vertexCount());
  labels->SetNumberOfTuples(target.vertexCount());
  for (int v = 0; v < target.vertexCount(); ++v) values->SetValue(v, target.V(v, 0)), labels->SetValue(v, v % 7);
  auto tv = transferPointData(values, corr, r), tl = transferPointData(labels, corr, r);
  for (int v = 0; v < source.vertexCount(); v += 37) {
    EXPECT_NEAR(tv->GetComponent(v, 0), target.V(v, 0), 0.01 * edge);
    EXPECT_EQ(tl->GetComponent(v, 0), v % 7);
  }
  const Matrix3Xr moved = transferPoints(test::landmarkRows(source.V, {3, 50, 400}), source, f.sphere, corr);
  EXPECT_LT((moved - test::landmarkRows(target.V, {3, 50, 400})).rowwise().norm().maxCoeff(), 0.01 * edge);
}

// The whole-sphere loop's solves by conjugate gradients preconditioned with
// an earlier factor give the map of a factorisation per solve: the same
// decisions (iterations, exact landmarks, pole fix) and vertices within
// rounding of the 1e-12 residual.
TEST(FlashMapTest, FactorReuseGivesTheSameMapAsFactorisingEverySolve) {
  const TriMesh source = test::liverLike(24);
  const TriMesh target = test::twistedBlob(source, 0.009);
  const auto s1 = sphericalConformalMap(source), s2 = sphericalConformalMap(target);
  const Matrix3Xr targets = test::landmarkRows(s2.sphere, test::sixExtremes(target));
  FlashOptions reuse;
  reuse.localRepair = false;
  FlashOptions direct = reuse;
  direct.factorReuse.enabled = false;
  const FlashResult a = flashMap(source, s1.sphere, test::sixExtremes(source), targets, direct);
  const FlashResult b = flashMap(source, s1.sphere, test::sixExtremes(source), targets, reuse);
  ASSERT_GT(b.solves.iterativeSolves, 0) << "the default must use factor reuse";
  EXPECT_LT(b.solves.factorizations, a.solves.factorizations);
  EXPECT_EQ(a.solves.iterativeSolves, 0);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.exactLandmarks, b.exactLandmarks);
  EXPECT_EQ(a.poleFixApplied, b.poleFixApplied);
  EXPECT_EQ(b.flippedTriangles, 0);
  const double edge = meanEdgeLength(a.sphere, source.F);
  EXPECT_LT((a.sphere - b.sphere).rowwise().norm().maxCoeff(), 1e-6 * edge);
  EXPECT_NEAR(evaluateMap(source, a.sphere).angleDistortionMean, evaluateMap(source, b.sphere).angleDistortionMean, 1e-6);
  std::printf("factorisations %d -> %d (+%d CG solves, %d iterations), max vertex difference %.3g of an edge\n",
              a.solves.factorizations, b.solves.factorizations, b.solves.iterativeSolves, b.solves.iterations,
              (a.sphere - b.sphere).rowwise().norm().maxCoeff() / edge);
}

namespace {
// The points of S drawn towards `d` by the conformal dilation of the sphere
// that fixes d and -d (z -> s z in the plane projected from -d, d at 0).
Matrix3Xr dilatedTowards(const Matrix3Xr& S, const Eigen::Vector3d& d, double s) {
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(d, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::VectorXcd z = projectFromNorth(S * R.transpose()) * s;
  Matrix3Xr out = sphereFromNorthPlane(z) * R;
  normalizeRows(out);
  return out;
}

std::vector<int> nearestVertices(const Matrix3Xr& S, const std::vector<Eigen::Vector3d>& directions) {
  std::vector<int> out;
  for (const Eigen::Vector3d& d : directions) {
    Eigen::Index best = 0;
    (S * d.normalized()).maxCoeff(&best);
    out.push_back(int(best));
  }
  return out;
}
} // namespace

// Landmarks spread over the sphere, their targets the same points drawn
// into a cap by a conformal dilation (local scale 0.1 to 10): the Möbius
// alignment is refused for its scale range, and the similarity crowds the
// sphere until the cap held around the pole covers a landmark, whichever
// pole (session 8 refused such a pair). Aligned by a rotation only, FLASH
// reaches every landmark without folds.
TEST(FlashMapTest, AlignmentThatCrowdsTheSphereFallsBackToARotation) {
  const TriMesh source = test::icosphere(14);
  const std::vector<int> lm = nearestVertices(source.V, {{1, 1, 1}, {-1, 1, 1}, {1, -1, 1}, {-1, -1, 1}, {1, 1, -1},
                                                         {-1, 1, -1}, {1, -1, -1}, {-1.2, -1, -0.8}});
  const Matrix3Xr targets = dilatedTowards(test::landmarkRows(source.V, lm), Eigen::Vector3d(0.3, -0.2, 1).normalized(), 0.1);
  FlashResult r;
  ASSERT_NO_THROW(r = flashMap(source, source.V, lm, targets));
  const auto rotationOnly = std::find_if(r.notes.begin(), r.notes.end(),
                                         [](const std::string& n) { return n.find("rotation only") != std::string::npos; });
  ASSERT_NE(rotationOnly, r.notes.end()) << "the case no longer reaches the fallback";
  EXPECT_NE(rotationOnly->find("landmark at vertex "), std::string::npos) << *rotationOnly;
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(source, r.sphere).flippedTriangles, 0);
  const double edge = meanEdgeLength(r.sphere, source.F);
  EXPECT_TRUE(r.unmetLandmarks.empty());
  for (size_t i = 0; i < lm.size(); ++i)
    EXPECT_LT((r.sphere.row(lm[i]) - targets.row(Eigen::Index(i))).norm(), 0.01 * edge) << "landmark " << i + 1;
  std::printf("crowded alignment: mismatch %.3g -> %.3g (rotation) -> %.3g, angle distortion %.2f deg\n", r.before.mean,
              r.afterSimilarity.mean, r.after.mean, evaluateMap(source, r.sphere).angleDistortionMean);
}
