// The landmark flow on the sphere (FLASH's last resort): landmarks moved far,
// one past another, with every triangle kept the right way up.
#include <gtest/gtest.h>

#include "MappingTestMeshes.h"
#include "mapping/LandmarkFlow.h"
#include "mapping/MappingGeometry.h"

using namespace hepatica;

namespace {

Eigen::Vector3d rotatedAbout(const Eigen::Vector3d& p, const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()) * p;
}

int nearestVertex(const Matrix3Xr& S, const Eigen::Vector3d& d) {
  Eigen::Index best;
  (S * d.normalized()).maxCoeff(&best);
  return int(best);
}

} // namespace

// Four landmarks of an icosphere: one swings 100 degrees round the sphere
// past the two that stay, another 60 degrees the other way.
TEST(LandmarkFlowTest, CarriesLandmarksFarWithoutTurningATriangleOver) {
  TriMesh m = test::icosphere(16);
  Matrix3Xr S = m.V;
  normalizeRows(S);
  const double orientation = surfaceOrientationSign(m.V, m.F);
  ASSERT_EQ(countFlipped(S, m.F, orientation), 0);
  const std::vector<int> lm = {nearestVertex(S, {1, 0, 0}), nearestVertex(S, {0, 1, 0.1}), nearestVertex(S, {0, 0, 1}),
                               nearestVertex(S, {-1, -0.2, 0})};
  Matrix3Xr targets(4, 3);
  targets.row(0) = rotatedAbout(S.row(lm[0]).transpose(), {0, 0.2, 1}, 100 * M_PI / 180).transpose();
  targets.row(1) = S.row(lm[1]);
  targets.row(2) = S.row(lm[2]);
  targets.row(3) = rotatedAbout(S.row(lm[3]).transpose(), {0, 1, 0}, -60 * M_PI / 180).transpose();
  const LandmarkFlowResult r = flowLandmarks(m.F, orientation, S, lm, targets);
  EXPECT_TRUE(r.reached) << "stopped " << r.remaining << " rad short after " << r.steps << " steps";
  EXPECT_GT(r.steps, 1);
  EXPECT_EQ(countFlipped(r.sphere, m.F, orientation), 0);
  for (int i = 0; i < 4; ++i) EXPECT_LT((r.sphere.row(lm[size_t(i)]) - targets.row(i)).norm(), 1e-12) << "landmark " << i;
  for (Eigen::Index v = 0; v < r.sphere.rows(); ++v) ASSERT_NEAR(r.sphere.row(v).norm(), 1.0, 1e-12);
}

// Where no step can be found (a landmark asked to land on another, which
// stays), the flow stops short and says how far; what it returns is still
// fold-free.
TEST(LandmarkFlowTest, StopsShortWhenTwoLandmarksWouldMeet) {
  TriMesh m = test::icosphere(8);
  Matrix3Xr S = m.V;
  normalizeRows(S);
  const double orientation = surfaceOrientationSign(m.V, m.F);
  const std::vector<int> lm = {nearestVertex(S, {1, 0, 0}), nearestVertex(S, {0, 1, 0}), nearestVertex(S, {0, 0, 1})};
  Matrix3Xr targets(3, 3);
  targets.row(0) = S.row(lm[1]);
  targets.row(1) = S.row(lm[1]);
  targets.row(2) = S.row(lm[2]);
  LandmarkFlowOptions o;
  o.maxSteps = 300;
  const LandmarkFlowResult r = flowLandmarks(m.F, orientation, S, lm, targets, o);
  EXPECT_FALSE(r.reached);
  EXPECT_GT(r.remaining, 0.0);
  EXPECT_EQ(countFlipped(r.sphere, m.F, orientation), 0);
}

// The same blocked flow with releaseBlocked: the landmark it is blocked at is
// released, the others arrive; still fold-free.
TEST(LandmarkFlowTest, ReleasesTheBlockedLandmarkAndCarriesTheOthers) {
  TriMesh m = test::icosphere(8);
  Matrix3Xr S = m.V;
  normalizeRows(S);
  const double orientation = surfaceOrientationSign(m.V, m.F);
  const std::vector<int> lm = {nearestVertex(S, {1, 0, 0}), nearestVertex(S, {0, 1, 0}), nearestVertex(S, {0, 0, 1}),
                               nearestVertex(S, {-1, 0, 0})};
  Matrix3Xr targets(4, 3);
  targets.row(0) = S.row(lm[1]);
  targets.row(1) = S.row(lm[1]);
  targets.row(2) = S.row(lm[2]);
  targets.row(3) = rotatedAbout(S.row(lm[3]).transpose(), {0, 0, 1}, 40 * M_PI / 180).transpose();
  LandmarkFlowOptions o;
  o.maxSteps = 300;
  o.releaseBlocked = true;
  const LandmarkFlowResult r = flowLandmarks(m.F, orientation, S, lm, targets, o);
  EXPECT_FALSE(r.reached);
  ASSERT_EQ(r.released.size(), 1u);
  EXPECT_TRUE(r.released[0] == 0 || r.released[0] == 1) << r.released[0];
  EXPECT_EQ(countFlipped(r.sphere, m.F, orientation), 0);
  ASSERT_EQ(r.remainingPerLandmark.size(), 4u);
  for (int i = 0; i < 4; ++i)
    if (i != r.released[0]) EXPECT_LT(r.remainingPerLandmark[size_t(i)], 1e-9) << "landmark " << i;
}
