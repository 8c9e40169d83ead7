// FLASH's coarse-to-fine repair (docs/mapping.md "Session 8") and the coarse
// triangulation it solves on, on generated shapes with known answers.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "MappingTestMeshes.h"
#include "mapping/CoarseSphereMesh.h"
#include "mapping/FlashMap.h"
#include "mapping/MapQuality.h"
#include "mapping/MappingGeometry.h"
#include "mapping/MeshAdjacency.h"
#include "mapping/SphericalConformalMap.h"

using namespace hepatica;

namespace {

Matrix3Xr unitVertices(const TriMesh& m) {
  Matrix3Xr S = m.V;
  normalizeRows(S);
  return S;
}

bool hasNoteStartingWith(const FlashResult& r, const std::string& prefix) {
  return std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
}

// A 10k blob onto its twisted copy, the landmarks its extreme vertices: the
// harmonic map folds near them (the bench's flash case at 10k).
struct TwistCase {
  TriMesh source = test::liverLike(32);
  Matrix3Xr sphere, targets;
  std::vector<int> landmarks;
  TwistCase() {
    const TriMesh target = test::twistedBlob(source, 0.009);
    sphere = sphericalConformalMap(source).sphere;
    landmarks = test::sixExtremes(source);
    targets = test::landmarkRows(sphericalConformalMap(target).sphere, test::sixExtremes(target));
  }
};

const TwistCase& twistCase() {
  static const TwistCase c;
  return c;
}

} // namespace

TEST(CoarseSphereMeshTest, DelaunayOfPointsOnTheSphereIsClosedAndOriented) {
  const Matrix3Xr S = unitVertices(test::icosphere(8)); // 642 points
  for (double orientation : {1.0, -1.0}) {
    const Faces F = sphericalDelaunay(S, orientation);
    EXPECT_EQ(F.rows(), 2 * S.rows() - 4) << "a closed genus-0 triangulation of every point";
    const Eigen::VectorXd side = sphereOrientation(S, F);
    EXPECT_EQ((side.array() * orientation > 0).count(), F.rows()) << "every face oriented as asked";
    std::set<std::pair<int, int>> directed;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(directed.insert({F(f, k), F(f, (k + 1) % 3)}).second);
    for (const auto& [a, b] : directed) EXPECT_TRUE(directed.count({b, a})) << "edge " << a << "-" << b << " has one face";
  }
}

TEST(CoarseSphereMeshTest, RepeatedPointIsRefused) {
  Matrix3Xr S = unitVertices(test::icosphere(2));
  S.row(5) = S.row(3);
  EXPECT_THROW(sphericalDelaunay(S, 1.0), std::runtime_error);
}

TEST(CoarseSphereMeshTest, SpreadKeepsTheRequiredFirstAndNoOthersWithinItsRings) {
  const TriMesh m = test::icosphere(20); // 4,002 vertices
  const CompressedRows nb = vertexNeighbours(m.F, m.vertexCount());
  const std::vector<int> required{7, nb.at(nb.begin(7))}; // two neighbours
  int rings = 0;
  const std::vector<int> kept = spreadVertices(m.F, m.vertexCount(), required, 500, &rings);
  ASSERT_GE(kept.size(), 2u);
  EXPECT_EQ(kept[0], required[0]);
  EXPECT_EQ(kept[1], required[1]);
  EXPECT_LE(kept.size(), 500u);
  EXPECT_GT(kept.size(), 100u);
  EXPECT_GE(rings, 1);
  std::vector<int> keptAt(size_t(m.vertexCount()), -1);
  for (size_t i = 0; i < kept.size(); ++i) keptAt[size_t(kept[i])] = int(i);
  // Each kept vertex after the first two: no earlier kept vertex within `rings` edges.
  for (size_t i = 2; i < kept.size(); ++i) {
    const Rings r = ringsFrom(nb, {kept[i]}, rings);
    for (int v : r.order) {
      if (v == kept[i]) continue;
      EXPECT_FALSE(keptAt[size_t(v)] >= 0 && keptAt[size_t(v)] < int(i)) << kept[i] << " within " << rings << " rings of " << v;
    }
  }
  // Every vertex is within `rings` of a kept one (the spread covers the mesh).
  const Rings all = ringsFrom(nb, kept, rings);
  EXPECT_EQ(std::count(all.level.begin(), all.level.end(), -1), 0);
}

// The new path on its own (coarseFirst): the map meets its landmarks exactly
// (they are vertices of the coarse mesh) with no triangle folded.
TEST(FlashMapTest, CoarseToFineMeetsTheLandmarksExactlyWithoutFlips) {
  const TwistCase& c = twistCase();
  FlashOptions o;
  o.coarseFirst = true;
  o.coarseVertices = 2500;
  const FlashResult r = flashMap(c.source, c.sphere, c.landmarks, c.targets, o);
  ASSERT_TRUE(hasNoteStartingWith(r, "coarse-to-fine repair on")) << "the coarse-to-fine path was not taken";
  EXPECT_GT(r.initialOverlaps, 0) << "the test needs a harmonic map that folds";
  EXPECT_GT(r.coarseVertices, 0);
  EXPECT_LE(r.coarseVertices, 2500);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(c.source, r.sphere).flippedTriangles, 0);
  EXPECT_TRUE(r.exactLandmarks);
  EXPECT_FALSE(r.closestFoldFree);
  const double edge = meanEdgeLength(r.sphere, c.source.F);
  EXPECT_LT(r.after.max, 1e-9 * edge) << "landmark mismatch after, per mean edge";
}

// Where both run (10k, the local repair succeeds), the coarse-to-fine map is
// the direct one within a few edges and a fraction of a degree of angle
// distortion.
TEST(FlashMapTest, CoarseToFineIsCloseToTheDirectMap) {
  const TwistCase& c = twistCase();
  FlashOptions coarse;
  coarse.coarseFirst = true;
  coarse.coarseVertices = 2500;
  const FlashResult direct = flashMap(c.source, c.sphere, c.landmarks, c.targets);
  const FlashResult viaCoarse = flashMap(c.source, c.sphere, c.landmarks, c.targets, coarse);
  ASSERT_FALSE(hasNoteStartingWith(direct, "coarse-to-fine")) << "the direct path must not use it";
  ASSERT_TRUE(hasNoteStartingWith(viaCoarse, "coarse-to-fine repair on"));
  const double edge = meanEdgeLength(direct.sphere, c.source.F);
  const Eigen::VectorXd apart = (direct.sphere - viaCoarse.sphere).rowwise().norm();
  const double angleDirect = evaluateMap(c.source, direct.sphere).angleDistortionMean;
  const double angleCoarse = evaluateMap(c.source, viaCoarse.sphere).angleDistortionMean;
  std::printf("coarse-to-fine (%d coarse vertices) vs direct at %d: vertices apart mean %.3f / max %.3f mean edges, "
              "angle distortion %.3f vs %.3f deg\n",
              viaCoarse.coarseVertices, c.source.vertexCount(), apart.mean() / edge, apart.maxCoeff() / edge, angleCoarse,
              angleDirect);
  EXPECT_LT(apart.mean(), 0.5 * edge); // measured 0.11
  EXPECT_LT(apart.maxCoeff(), 3.0 * edge); // 0.60
  EXPECT_LT(std::abs(angleCoarse - angleDirect), 0.3); // 3.07 vs 3.00 deg
}

// Maps the local repair makes are untouched by the new option, even on a
// mesh large enough for it.
TEST(FlashMapTest, CoarseToFineLeavesLocalRepairMapsIdentical) {
  const TwistCase& c = twistCase();
  FlashOptions on, off;
  on.coarseVertices = 2500;
  off.coarseVertices = 2500;
  off.coarseToFine = false;
  const FlashResult a = flashMap(c.source, c.sphere, c.landmarks, c.targets, on);
  const FlashResult b = flashMap(c.source, c.sphere, c.landmarks, c.targets, off);
  EXPECT_GT(a.patches, 0);
  EXPECT_EQ(a.coarseVertices, 0) << "the local repair succeeded, so the coarse-to-fine repair must not run";
  EXPECT_EQ((a.sphere - b.sphere).cwiseAbs().maxCoeff(), 0.0);
}

// A patch of the local repair over FlashOptions::coarsePatchLimit hands the
// repair to coarse-to-fine (session 9: such patches cost as much as the
// coarse problem); the map is still fold-free with exact landmarks.
TEST(FlashMapTest, PatchOverTheLimitGoesToCoarseToFine) {
  const TwistCase& c = twistCase();
  FlashOptions o;
  o.coarseVertices = 2500;
  o.coarsePatchLimit = 200;
  const FlashResult r = flashMap(c.source, c.sphere, c.landmarks, c.targets, o);
  ASSERT_TRUE(hasNoteStartingWith(r, "local repair would need a patch over 200 vertices; coarse-to-fine repair on"))
      << "the limit did not hand the repair over";
  EXPECT_GT(r.coarseVertices, 0);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(c.source, r.sphere).flippedTriangles, 0);
  EXPECT_TRUE(r.exactLandmarks);
  EXPECT_LT(r.after.max, 1e-9 * meanEdgeLength(r.sphere, c.source.F));
}

// Giving up on a patch whose folds stall (opt-in) cuts short attempts that
// fail: on this case, where the patches succeed, the map is the one without
// the rule (on the generated 10k bench case it is not: docs/mapping.md).
TEST(FlashMapTest, PatchStallRuleLeavesSucceedingPatchesAlone) {
  const TwistCase& c = twistCase();
  FlashOptions stall, never;
  stall.patchStallIterations = 15;
  never.patchStallIterations = 0;
  const FlashResult a = flashMap(c.source, c.sphere, c.landmarks, c.targets, stall);
  const FlashResult b = flashMap(c.source, c.sphere, c.landmarks, c.targets, never);
  EXPECT_GT(a.patches, 0);
  EXPECT_EQ(a.patches, b.patches);
  EXPECT_EQ((a.sphere - b.sphere).cwiseAbs().maxCoeff(), 0.0);
}
