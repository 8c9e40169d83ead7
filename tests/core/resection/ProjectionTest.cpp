// Hausdorff statistics of curves and the projection of a curve between a
// liver-like surface and its rotated, moved copy (it must land on itself).
#include <cmath>

#include <gtest/gtest.h>

#include "core/mapping/MappingTestMeshes.h"
#include "resection/SurfaceGeodesic.h"
#include "resection/projection/CurveProjection.h"

using namespace hepatica;

TEST(CurveDistance, ParallelSegmentsAndItself) {
  const std::vector<Vec3> a{{0, 0, 0}, {10, 0, 0}, {20, 0, 0}}, b{{0, 3, 0}, {20, 3, 0}};
  const CurveDistance d = curveDistance(a, b);
  EXPECT_NEAR(d.max, 3, 1e-12);
  EXPECT_NEAR(d.min, 3, 1e-12);
  EXPECT_NEAR(d.mean, 3, 1e-12);
  EXPECT_NEAR(d.rms, 3, 1e-12);
  const CurveDistance self = curveDistance(a, a);
  EXPECT_EQ(self.max, 0);
  // Point-to-segment, not point-to-point: a sparse curve along a dense one.
  const std::vector<Vec3> c{{5, 4, 0}, {15, 4, 0}};
  const CurveDistance e = curveDistance(a, c);
  EXPECT_NEAR(e.min, 4, 1e-12);
  EXPECT_NEAR(e.max, std::hypot(5, 4), 1e-12); // the ends of a, 5 mm beyond c's ends
  const CurveDistance avg = averageDistance({d, e});
  EXPECT_NEAR(avg.min, 3.5, 1e-12);
  EXPECT_THROW(curveDistance({}, a), std::invalid_argument);
}

TEST(CurveProjection, ACurveOnARotatedCopyLandsOnItself) {
  const TriMesh source = test::ellipsoid(12, 80, 60, 45); // 1442 vertices
  const double angle = 0.5;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(40, -25, 10);
  TriMesh target = source;
  for (Eigen::Index i = 0; i < target.V.rows(); ++i) target.V.row(i) = (R * source.V.row(i).transpose()).transpose() + shift;
  // Landmarks: the extreme vertices along the ellipsoid's axes (the same ids on both).
  std::vector<int> lm;
  for (int a = 0; a < 3; ++a) {
    Eigen::Index lo, hi;
    source.V.col(a).minCoeff(&lo);
    source.V.col(a).maxCoeff(&hi);
    lm.push_back(int(lo));
    lm.push_back(int(hi));
  }
  const LiverCorrespondence c = correspondLivers(source, lm, target, lm);
  const SurfaceGraph g(target);
  const std::vector<Vec3> onTarget = g.shortestPath({target.V(lm[0], 0), target.V(lm[0], 1), target.V(lm[0], 2)},
                                                    {target.V(lm[4], 0), target.V(lm[4], 1), target.V(lm[4], 2)});
  std::vector<Vec3> expected;
  for (const Vec3& p : onTarget) {
    const Eigen::Vector3d q = R.transpose() * (Eigen::Vector3d(p[0], p[1], p[2]) - shift.transpose());
    expected.push_back({q[0], q[1], q[2]});
  }
  const std::vector<Vec3> projected = projectTargetCurve(c, onTarget);
  ASSERT_EQ(projected.size(), onTarget.size());
  const CurveDistance d = curveDistance(projected, expected);
  std::printf("rotated copy: %zu points, distance max %.3f mean %.3f rms %.3f mm\n", projected.size(), d.max, d.mean,
              d.rms);
  EXPECT_LT(d.mean, 0.5);
  EXPECT_LT(d.max, 2.0);
}

TEST(CurveProjection, AcrossDifferentTessellationsOfOneShape) {
  // Same ellipsoid, different meshes (1442 vs 1962 vertices): the projection
  // is only as exact as the two maps agree, so a tolerance of a few mm.
  const TriMesh source = test::ellipsoid(12, 80, 60, 45), target = test::ellipsoid(14, 80, 60, 45);
  auto extremes = [](const TriMesh& m) {
    std::vector<int> lm;
    for (int a = 0; a < 3; ++a) {
      Eigen::Index lo, hi;
      m.V.col(a).minCoeff(&lo);
      m.V.col(a).maxCoeff(&hi);
      lm.push_back(int(lo));
      lm.push_back(int(hi));
    }
    return lm;
  };
  const LiverCorrespondence c = correspondLivers(source, extremes(source), target, extremes(target));
  const SurfaceGraph g(target);
  const std::vector<Vec3> curve = g.shortestPath({80, 0, 0}, {0, 0, 45});
  const CurveDistance d = curveDistance(projectTargetCurve(c, curve), curve); // the shapes coincide
  std::printf("two tessellations: distance max %.2f mean %.2f rms %.2f mm\n", d.max, d.mean, d.rms);
  EXPECT_LT(d.mean, 3.0);
}
