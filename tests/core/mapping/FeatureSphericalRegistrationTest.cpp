// Shape-feature refinement of a spherical correspondence on generated shapes
// with known answers: hull depth of convex and dented shapes, a deliberately
// rotated map of a liver-like blob onto itself pulled back towards the
// identity, landmarks held, fold-free results, and bad input refused.
#include <cstdio>

#include <gtest/gtest.h>

#include "MappingTestMeshes.h"
#include "mapping/FeatureSphericalRegistration.h"
#include "mapping/MappingGeometry.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/SphericalRegistration.h"

using namespace hepatica;

namespace {

Matrix3Xr rotated(const Matrix3Xr& S, double degrees, Eigen::Vector3d axis) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  return (S * R.transpose()).eval();
}

/// Mean distance between where each vertex's image lands on the (same)
/// surface and the vertex itself: 0 for the identity correspondence.
double selfMapError(const TriMesh& m, const Matrix3Xr& sourceSphere, const Matrix3Xr& targetSphere) {
  const SphericalCorrespondence target(m, targetSphere);
  const RegistrationResult r = registerThroughSphere(m, sourceSphere, target);
  return (r.registered - m.V).rowwise().norm().mean();
}

struct Blob {
  TriMesh mesh;
  Matrix3Xr sphere;
  ShapeFeatures features;
};

const Blob& blob() {
  static const Blob b = [] {
    Blob x;
    x.mesh = test::liverLike(18);
    x.sphere = sphericalConformalMap(x.mesh).sphere;
    x.features = shapeFeatures(x.mesh);
    return x;
  }();
  return b;
}

} // namespace

TEST(ConvexHullDepth, ZeroOnAConvexShapeAndTheDentDepthInADent) {
  const TriMesh e = test::ellipsoid(12, 60, 40, 30);
  EXPECT_LT(convexHullDepth(e.V).maxCoeff(), 0.5); // every vertex is on the hull

  // A sphere of 50 mm with a smooth dent 10 mm deep at the +z pole (radius
  // profile 50 (1 - 0.1 (1 + cos(2 pi a))) for polar angle a < 0.5 rad).
  TriMesh dented = test::icosphere(24);
  auto radius = [](double a) { return a < 0.5 ? 50.0 * (1.0 - 0.1 * (1.0 + std::cos(2.0 * M_PI * a))) : 50.0; };
  Eigen::Index centre = 0;
  dented.V.col(2).maxCoeff(&centre);
  for (Eigen::Index i = 0; i < dented.V.rows(); ++i)
    dented.V.row(i) *= radius(std::acos(std::clamp(dented.V(i, 2), -1.0, 1.0)));
  // Above the pole the hull is as high as the highest ring of the dent's shoulder.
  double top = 0;
  for (double a = 0; a < 0.5; a += 1e-4) top = std::max(top, radius(a) * std::cos(a));
  const Eigen::VectorXd d = convexHullDepth(dented.V);
  EXPECT_NEAR(d[centre], top - 40.0, 0.5);
  EXPECT_GT(top - 40.0, 4.0);
  Eigen::Index south = 0;
  dented.V.col(2).minCoeff(&south);
  EXPECT_LT(d[south], 0.3) << "far from the dent the surface is on its hull";
}

TEST(ShapeFeatures, StandardisedChannelsNamedInOrder) {
  const ShapeFeatures& f = blob().features;
  ASSERT_EQ(f.names, (std::vector<std::string>{"depth~64", "concavity@0.1~64", "concavity@0.05~64", "concavity@0.025~64",
                                                "depth~16", "concavity@0.1~16", "concavity@0.05~16", "concavity@0.025~16",
                                                "depth", "concavity@0.1", "concavity@0.05", "concavity@0.025"}));
  ASSERT_EQ(f.values.rows(), blob().mesh.vertexCount());
  for (Eigen::Index c = 0; c < f.values.cols(); ++c) {
    EXPECT_NEAR(f.values.col(c).mean(), 0.0, 1e-9);
    EXPECT_NEAR(f.values.col(c).norm() / std::sqrt(double(f.values.rows())), 1.0, 1e-9);
  }
  ShapeFeatureOptions none;
  none.hullDepth = false;
  none.concavityRadii.clear();
  EXPECT_THROW(shapeFeatures(blob().mesh, none), std::invalid_argument);
}

TEST(FeatureSphericalRegistration, PullsARotatedSelfMapBackTowardsTheIdentityWithoutFolding) {
  const Blob& b = blob();
  const Matrix3Xr off = rotated(b.sphere, 8.0, {0.3, 1.0, 0.5});
  const double before = selfMapError(b.mesh, off, b.sphere);
  ASSERT_GT(before, 5.0) << "the rotation should misplace the correspondence by several mm";
  FeatureRegistrationOptions o;
  o.landmarkWeight = 0; // no landmarks here
  const FeatureRegistrationResult r = refineByFeatures(b.mesh, off, b.features, b.mesh, b.sphere, b.features, {}, Matrix3Xr(0, 3), o);
  const double after = selfMapError(b.mesh, r.sphere, b.sphere);
  EXPECT_LT(after, 0.1 * before) << "before " << before << " mm, after " << after << " mm";
  std::printf("rotated self-map: %.2f mm before, %.2f mm after (%.1f s)\n", before, after, r.seconds);
  EXPECT_EQ(countFlipped(r.sphere, b.mesh.F, surfaceOrientationSign(b.mesh.V, b.mesh.F)), 0);
  ASSERT_EQ(r.stages.size(), 12u);
  for (const FeatureStage& s : r.stages) EXPECT_LE(s.residualAfter, s.residualBefore) << s.channel;
  EXPECT_LT(r.stages.front().residualAfter, 0.8 * r.stages.front().residualBefore);
  EXPECT_GT(r.meanDisplacement, 0.0);
}

TEST(FeatureSphericalRegistration, TheIdentityStaysPutAndHeldLandmarksStayNearTheirPlace) {
  const Blob& b = blob();
  const std::vector<int> landmarks{0, 100, 1000, 2000};
  Matrix3Xr anchors(4, 3);
  for (int l = 0; l < 4; ++l) anchors.row(l) = b.sphere.row(landmarks[size_t(l)]);
  const FeatureRegistrationResult same =
      refineByFeatures(b.mesh, b.sphere, b.features, b.mesh, b.sphere, b.features, landmarks, anchors);
  EXPECT_LT(selfMapError(b.mesh, same.sphere, b.sphere), 0.5);
  EXPECT_LT(same.landmarkMismatchAfter, 0.01);

  const Matrix3Xr off = rotated(b.sphere, 8.0, {0.3, 1.0, 0.5});
  const FeatureRegistrationResult held =
      refineByFeatures(b.mesh, off, b.features, b.mesh, b.sphere, b.features, landmarks, anchors);
  for (int l : landmarks) EXPECT_LT((held.sphere.row(l) - off.row(l)).norm(), 0.05) << "landmark vertex " << l;
}

TEST(FeatureSphericalRegistration, RefusesMismatchedChannelsAndAFoldedInput) {
  const Blob& b = blob();
  ShapeFeatureOptions depthOnly;
  depthOnly.concavityRadii.clear();
  const ShapeFeatures other = shapeFeatures(b.mesh, depthOnly);
  EXPECT_THROW(refineByFeatures(b.mesh, b.sphere, b.features, b.mesh, b.sphere, other, {}, Matrix3Xr(0, 3)),
               std::invalid_argument);
  Matrix3Xr mirrored = b.sphere;
  mirrored.col(0) *= -1.0; // every triangle reversed
  try {
    refineByFeatures(b.mesh, mirrored, b.features, b.mesh, b.sphere, b.features, {}, Matrix3Xr(0, 3));
    FAIL() << "a folded input map was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("folds"), std::string::npos) << e.what();
  }
  EXPECT_THROW(refineByFeatures(b.mesh, b.sphere, b.features, b.mesh, b.sphere, b.features, {0, 1}, Matrix3Xr(1, 3)),
               std::invalid_argument);
}
