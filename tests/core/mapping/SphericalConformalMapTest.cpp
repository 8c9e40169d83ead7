// Spherical conformal map on shapes with known answers, and refusal of
// meshes that are not closed genus-0 surfaces.
#include <gtest/gtest.h>

#include "MappingTestMeshes.h"
#include "mapping/MapQuality.h"
#include "mapping/MappingGeometry.h"
#include "mapping/SphericalConformalMap.h"
#include "mesh/MeshTopology.h"

#include <vtkPolyData.h>

using namespace hepatica;

TEST(TriMeshTest, TopologyMatchesAnalyzeTopology) {
  for (const TriMesh& m : {test::icosphere(8), test::torus(20, 12), test::openSphere(6)}) {
    const MeshTopology a = topologyOf(m), b = analyzeTopology(toPolyData(m));
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.edges, b.edges);
    EXPECT_EQ(a.boundaryEdges, b.boundaryEdges);
    EXPECT_EQ(a.components, b.components);
    EXPECT_EQ(a.genus(), b.genus());
  }
  EXPECT_EQ(topologyOf(test::icosphere(8)).genus(), 0);
  EXPECT_EQ(topologyOf(test::icosphere(8)).vertices, 10u * 64 + 2);
}

TEST(TriMeshTest, PolyDataRoundTripKeepsOrder) {
  const TriMesh m = test::liverLike(6);
  TriMeshConversion conv;
  const TriMesh back = fromPolyData(toPolyData(m), &conv);
  EXPECT_FALSE(conv.repaired());
  EXPECT_EQ(back.V, m.V);
  EXPECT_EQ(back.F, m.F);
}

TEST(SphericalConformalMapTest, SphereMapsToItselfUpToMobius) {
  // The discrete map converges to a Möbius transform as the mesh is refined
  // (0.17 degrees at 1.4k vertices, 0.08 at 5.8k).
  const TriMesh m = test::icosphere(24);
  const SphericalConformalResult r = sphericalConformalMap(m);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_NEAR((r.sphere.rowwise().norm().array() - 1.0).abs().maxCoeff(), 0.0, 1e-9);
  const MapQuality q = evaluateMap(m, r.sphere);
  EXPECT_LT(q.angleDistortionMean, 0.15) << "a sphere's conformal self-map is a Möbius transform";
  EXPECT_EQ(q.flippedTriangles, 0);
}

TEST(SphericalConformalMapTest, EllipsoidSmallDistortionNoFlips) {
  const TriMesh m = test::ellipsoid(20, 2.0, 1.0, 0.6);
  const SphericalConformalResult r = sphericalConformalMap(m);
  const MapQuality q = evaluateMap(m, r.sphere);
  EXPECT_EQ(q.flippedTriangles, 0);
  EXPECT_LT(q.angleDistortionMean, 1.0);
  RecordProperty("angle_distortion_mean_deg", std::to_string(q.angleDistortionMean));
}

TEST(SphericalConformalMapTest, InwardOrientedMeshKeepsItsOrientation) {
  TriMesh m = test::liverLike(10);
  m.F.col(1).swap(m.F.col(2));
  const SphericalConformalResult r = sphericalConformalMap(m);
  EXPECT_EQ(r.orientation, -1.0);
  EXPECT_EQ(evaluateMap(m, r.sphere).flippedTriangles, 0);
}

TEST(SphericalConformalMapTest, CreaseThatFoldsTheCotangentMapIsMappedWithPositiveWeights) {
  const TriMesh m = test::sphereWithPleat();
  SphericalConformalOptions o;
  o.requireBijective = false;
  o.positiveWeightRetry = false;
  const SphericalConformalResult plain = sphericalConformalMap(m, o);
  ASSERT_GT(plain.flippedTriangles, 0) << "the pleat must fold the cotangent map for this test to mean anything";
  EXPECT_EQ(plain.raisedEdgeWeights, 0);
  o.positiveWeightRetry = true;
  const SphericalConformalResult fixed = sphericalConformalMap(m, o);
  EXPECT_EQ(fixed.harmonicFlips, plain.harmonicFlips);
  EXPECT_GT(fixed.raisedEdgeWeights, 0);
  EXPECT_EQ(fixed.flippedTriangles, 0);
  EXPECT_EQ(evaluateMap(m, fixed.sphere).flippedTriangles, 0);
  EXPECT_NO_THROW(sphericalConformalMap(m)) << "the default map is bijective";
}

TEST(SphericalConformalMapTest, MapsThatDoNotFoldAreUntouchedByThePositiveWeightRetry) {
  const TriMesh m = test::liverLike(12);
  SphericalConformalOptions o;
  o.positiveWeightRetry = false;
  const SphericalConformalResult plain = sphericalConformalMap(m, o);
  o.positiveWeightRetry = true;
  const SphericalConformalResult withRetry = sphericalConformalMap(m, o);
  EXPECT_EQ(withRetry.harmonicFlips, 0);
  EXPECT_EQ(withRetry.raisedEdgeWeights, 0);
  EXPECT_TRUE(withRetry.sphere == plain.sphere) << "bitwise the same map";
}

TEST(SphericalConformalMapTest, TorusRefusedWithGenus) {
  try {
    sphericalConformalMap(test::torus(30, 16));
    FAIL() << "a torus must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("genus 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--repair"), std::string::npos) << e.what();
  }
}

TEST(SphericalConformalMapTest, OpenMeshRefusedNamingBoundary) {
  try {
    sphericalConformalMap(test::openSphere(8));
    FAIL() << "an open mesh must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 boundary edges"), std::string::npos) << e.what();
  }
}

TEST(SphericalConformalMapTest, TwoComponentsRefused) {
  TriMesh a = test::icosphere(3), b = test::icosphere(3);
  TriMesh m;
  m.V.resize(a.V.rows() * 2, 3);
  m.V << a.V, (b.V.array() + 5.0).matrix();
  m.F.resize(a.F.rows() * 2, 3);
  m.F << a.F, (b.F.array() + int(a.V.rows())).matrix();
  EXPECT_THROW(
      {
        try {
          sphericalConformalMap(m);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("2 components"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
}

TEST(SphericalConformalMapTest, AreaNormalizationReducesAreaDistortion) {
  const TriMesh m = test::ellipsoid(16, 3.0, 1.0, 1.0);
  SphericalConformalOptions plain;
  SphericalConformalOptions balanced;
  balanced.areaNormalization = true;
  const MapQuality q0 = evaluateMap(m, sphericalConformalMap(m, plain).sphere);
  const MapQuality q1 = evaluateMap(m, sphericalConformalMap(m, balanced).sphere);
  EXPECT_LE(q1.areaDistortionMean, q0.areaDistortionMean + 1e-9);
  EXPECT_NEAR(q1.angleDistortionMean, q0.angleDistortionMean, 0.5) << "a Möbius transform keeps angles";
  EXPECT_EQ(q1.flippedTriangles, 0);
}

TEST(SphericalConformalMapTest, BackendsAgree) {
  const TriMesh m = test::liverLike(10);
  SphericalConformalOptions a, b;
  a.backend = SparseBackend::EigenLDLT;
  b.backend = SparseBackend::CholmodSupernodal;
  const Matrix3Xr sa = sphericalConformalMap(m, a).sphere, sb = sphericalConformalMap(m, b).sphere;
  EXPECT_LT((sa - sb).cwiseAbs().maxCoeff(), 1e-6);
}

// The map's pole fix runs on the harmonic map's system (KeepAllVertices):
// the same sphere as the linear Beltrami solver's own system gives.
TEST(SphericalConformalMapTest, PoleFixOnTheHarmonicSystemEqualsTheLinearBeltramiSolve) {
  const TriMesh mesh = test::liverLike(test::icosphereFrequency(3000));
  SphericalConformalOptions noFix;
  noFix.poleFix = false;
  const SphericalConformalResult harmonic = sphericalConformalMap(mesh, noFix);
  const std::vector<int> fixed = southernmostVertices(harmonic.sphere, mesh.vertexCount() / 10);
  ConstrainedSystem system(mesh.vertexCount(), mesh.F, {0, 1, 2}, ConstrainedSystem::KeepAllVertices{});
  const Matrix3Xr shared = fixNorthDistortion(mesh, harmonic.sphere, fixed, system);
  const Matrix3Xr own = fixNorthDistortion(mesh, harmonic.sphere, fixed, SparseBackend::Auto);
  ASSERT_EQ(shared.rows(), mesh.vertexCount());
  ASSERT_EQ(own.rows(), mesh.vertexCount());
  EXPECT_LT((shared - own).cwiseAbs().maxCoeff(), 1e-9);
  // And the whole map with the pole fix: no flips, the fix applied.
  const SphericalConformalResult r = sphericalConformalMap(mesh);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_EQ(r.poleFixFixedVertices, int(std::lround(mesh.vertexCount() * 0.1)));
}
