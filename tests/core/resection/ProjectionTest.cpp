// Hausdorff statistics of curves; the projection of curves between a
// liver-like surface and its rotated, moved copy, directly and through a
// reference liver (they must land on themselves); segments carried across.
#include <cmath>

#include <gtest/gtest.h>

#include "core/mapping/MappingTestMeshes.h"
#include "resection/SurfaceGeodesic.h"
#include "resection/projection/CurveProjection.h"
#include "resection/projection/SegmentProjection.h"
#include "scene/SegmentationNode.h"

using namespace hepatica;

using test::axisExtremes;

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
  const std::vector<int> lm = axisExtremes(source); // the same ids on both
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
  const LiverCorrespondence c = correspondLivers(source, axisExtremes(source), target, axisExtremes(target));
  const SurfaceGraph g(target);
  const std::vector<Vec3> curve = g.shortestPath({80, 0, 0}, {0, 0, 45});
  const CurveDistance d = curveDistance(projectTargetCurve(c, curve), curve); // the shapes coincide
  std::printf("two tessellations: distance max %.2f mean %.2f rms %.2f mm\n", d.max, d.mean, d.rms);
  EXPECT_LT(d.mean, 3.0);
}

namespace {

struct Rigid {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  TriMesh apply(const TriMesh& m) const {
    TriMesh out = m;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) out.V.row(i) = (R * m.V.row(i).transpose() + t).transpose();
    return out;
  }
  Vec3 inverse(const Vec3& p) const {
    const Eigen::Vector3d q = R.transpose() * (Eigen::Vector3d(p[0], p[1], p[2]) - t);
    return {q[0], q[1], q[2]};
  }
};

double maxPointwise(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::hypot(a[i][0] - b[i][0], a[i][1] - b[i][1], a[i][2] - b[i][2]));
  return worst;
}

} // namespace

TEST(CurveProjection, ThroughAReferenceCopyACurveLandsOnItselfAndEqualsTheDirectMap) {
  const TriMesh source = test::ellipsoid(12, 80, 60, 45);
  const Rigid toTarget{Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix(), {40, -25, 10}};
  const Rigid toReference{Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, -0.4, 0.5).normalized()).toRotationMatrix(), {-15, 60, 5}};
  const TriMesh target = toTarget.apply(source), reference = toReference.apply(source);
  const std::vector<int> lm = axisExtremes(source);
  const MappedLiver s = mapLiver(source), r = mapLiver(reference), t = mapLiver(target);
  const ProjectionRoute viaReference = referenceRoute(s, lm, r, lm, t, lm);
  const ProjectionRoute direct = directRoute(s, lm, t, lm);
  ASSERT_TRUE(viaReference.throughReference());
  ASSERT_FALSE(direct.throughReference());
  // The first leg carries target curves onto the reference, the second onto the source.
  EXPECT_EQ(viaReference.legs[0].target.V, target.V);
  EXPECT_EQ(viaReference.legs[0].source.V, reference.V);
  EXPECT_EQ(viaReference.legs[1].target.V, reference.V);
  EXPECT_EQ(viaReference.legs[1].source.V, source.V);

  const SurfaceGraph g(target);
  auto at = [&](int v) { return Vec3{target.V(v, 0), target.V(v, 1), target.V(v, 2)}; };
  const std::vector<std::vector<Vec3>> curves{g.shortestPath(at(lm[0]), at(lm[4])), g.shortestPath(at(lm[1]), at(lm[3]))};
  const auto throughRef = projectTargetCurves(viaReference, curves);
  const auto straight = projectTargetCurves(direct, curves);
  ASSERT_EQ(throughRef.size(), 2u);
  for (size_t k = 0; k < curves.size(); ++k) {
    std::vector<Vec3> expected;
    for (const Vec3& p : curves[k]) expected.push_back(toTarget.inverse(p));
    ASSERT_EQ(throughRef[k].size(), curves[k].size());
    const CurveDistance d = curveDistance(throughRef[k], expected);
    const double gap = maxPointwise(throughRef[k], straight[k]);
    std::printf("via reference, curve %zu: max %.2e mean %.2e mm from itself; max %.2e mm from the direct map\n", k, d.max,
                d.mean, gap);
    EXPECT_LT(d.mean, 0.5);
    EXPECT_LT(d.max, 2.0);
    EXPECT_LT(gap, 0.01); // exact copies: g_RS o g_TR = g_TS
  }
  // The batch equals curve-by-curve projection of each leg in turn.
  const std::vector<Vec3> onReference = projectTargetCurve(viaReference.legs[0], curves[0]);
  EXPECT_LT(maxPointwise(projectTargetCurve(viaReference.legs[1], onReference), throughRef[0]), 1e-9);
  EXPECT_LT(viaReference.landmarkMismatchAfter(), 1e-6);
}

TEST(CurveProjection, ReferenceRouteRefusesDifferentLandmarkCounts) {
  const TriMesh m = test::ellipsoid(10, 80, 60, 45);
  const MappedLiver s = mapLiver(m);
  std::vector<int> lm = axisExtremes(m), fewer(lm.begin(), lm.begin() + 5);
  try {
    referenceRoute(s, lm, s, fewer, s, lm);
    FAIL() << "different landmark counts accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("5 (reference)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(directRoute(s, lm, s, fewer), std::invalid_argument);
  EXPECT_THROW(projectTargetCurves(ProjectionRoute{}, {{{0, 0, 0}}}), std::invalid_argument);
}

TEST(CurveProjection, ThroughADifferentlyTessellatedReference) {
  // The reference is the same shape meshed differently, so the second leg is
  // only as exact as two maps of one shape agree (cf. AcrossDifferentTessellationsOfOneShape).
  const TriMesh source = test::ellipsoid(12, 80, 60, 45);
  const Rigid toTarget{Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 0.2, 1).normalized()).toRotationMatrix(), {5, 5, -20}};
  const TriMesh target = toTarget.apply(source), reference = test::ellipsoid(14, 80, 60, 45);
  const std::vector<int> lm = axisExtremes(source);
  const ProjectionRoute route =
      referenceRoute(mapLiver(source), lm, mapLiver(reference), axisExtremes(reference), mapLiver(target), lm);
  const SurfaceGraph g(target);
  auto at = [&](int v) { return Vec3{target.V(v, 0), target.V(v, 1), target.V(v, 2)}; };
  const std::vector<Vec3> curve = g.shortestPath(at(lm[0]), at(lm[5]));
  std::vector<Vec3> expected;
  for (const Vec3& p : curve) expected.push_back(toTarget.inverse(p));
  const CurveDistance d = curveDistance(projectTargetCurves(route, {curve}).front(), expected);
  std::printf("via a re-tessellated reference: max %.2f mean %.2f mm\n", d.max, d.mean);
  EXPECT_LT(d.mean, 1.0);
  EXPECT_LT(d.max, 3.0);
}

namespace {

/// Four unequal segments by planes in the body frame of the shape (q = R^T (x - t)).
uint8_t quadrant(const Eigen::Vector3d& q) { return uint8_t(1 + (q[0] > 15.3) + 2 * (q[2] > -5.5)); } // off the voxel centres

PlacedMask voxelised(const TriMesh& m, double spacing) {
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  PlacedMask g = gridCovering({lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]}, spacing, 4.0);
  voxeliseSurface(toPolyData(m), g);
  return g;
}

/// The target's segments: each voxel of the voxelised target by quadrant() of its body-frame position.
vtkSmartPointer<SegmentationNode> quadrantSegments(const TriMesh& target, const Rigid& toTarget) {
  PlacedMask g = voxelised(target, 1.5);
  Mask labels = g.mask;
  for (int z = 0; z < labels.nz; ++z)
    for (int y = 0; y < labels.ny; ++y)
      for (int x = 0; x < labels.nx; ++x)
        if (labels.at(x, y, z)) {
          const Vec3 q = toTarget.inverse(g.position(x, y, z));
          labels.at(x, y, z) = quadrant({q[0], q[1], q[2]});
        }
  std::vector<Segment> segs;
  for (int k = 1; k <= 4; ++k) {
    Segment s;
    s.id = "S" + std::to_string(k);
    s.name = "Q" + std::to_string(k);
    s.labelValue = k;
    segs.push_back(s);
  }
  auto node = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
  node->setName("quadrants");
  node->setContent({imageFromMask(labels)}, segs, g.geometry);
  return node;
}

struct SegmentCheck {
  double agreement = 0;                   // source voxels with the analytic label
  std::vector<double> expectedML;         // analytic labels on the source mask
};

SegmentCheck checkSegments(const SegmentProjectionResult& r, const PlacedMask& liver) {
  auto labels = r.segments->layer(0);
  const auto* got = static_cast<const uint8_t*>(labels->GetScalarPointer());
  SegmentCheck c;
  c.expectedML.assign(4, 0.0);
  size_t same = 0, total = 0;
  for (int z = 0; z < liver.mask.nz; ++z)
    for (int y = 0; y < liver.mask.ny; ++y)
      for (int x = 0; x < liver.mask.nx; ++x) {
        if (!liver.mask.at(x, y, z)) continue;
        const Vec3 p = liver.position(x, y, z);
        const uint8_t want = quadrant({p[0], p[1], p[2]});
        c.expectedML[want - 1] += liver.voxelML();
        same += got[liver.mask.index(x, y, z)] == want;
        ++total;
      }
  c.agreement = double(same) / double(total);
  return c;
}

} // namespace

TEST(SegmentProjection, SegmentsOfARotatedCopyLandOnThemselves) {
  const TriMesh source = test::ellipsoid(14, 80, 60, 45);
  const Rigid toTarget{Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix(), {40, -25, 10}};
  const TriMesh target = toTarget.apply(source);
  const std::vector<int> lm = axisExtremes(source);
  const MappedLiver s = mapLiver(source), t = mapLiver(target);
  const PlacedMask liver = voxelised(source, 2.0);
  const auto segments = quadrantSegments(target, toTarget);
  for (bool viaReference : {false, true}) {
    const Rigid toReference{Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, -0.4, 0.5).normalized()).toRotationMatrix(), {-15, 60, 5}};
    const MappedLiver r = mapLiver(toReference.apply(source));
    const ProjectionRoute route = viaReference ? referenceRoute(s, lm, r, lm, t, lm) : directRoute(s, lm, t, lm);
    const SegmentProjectionResult out = projectSegments(route, *segments, liver);
    const SegmentCheck c = checkSegments(out, liver);
    ASSERT_EQ(out.volumes.size(), 4u);
    std::printf("%s: agreement %.4f, %d unknowns, %d iterations, %zu flooded, %.2f s\n",
                viaReference ? "via reference" : "direct", c.agreement, out.harmonicUnknowns, out.solverIterations,
                out.outsideTargetVoxels, out.seconds);
    EXPECT_GT(c.agreement, 0.99);
    EXPECT_GT(out.harmonicUnknowns, 1000);
    for (size_t k = 0; k < 4; ++k) {
      std::printf("  %s: projected %.1f ml, expected %.1f ml, target %.1f ml\n", out.volumes[k].name.c_str(),
                  out.volumes[k].sourceML, c.expectedML[k], out.volumes[k].targetML);
      EXPECT_EQ(out.volumes[k].name, "Q" + std::to_string(k + 1));
      // Tolerances: the two livers are voxelised on different grids (2 and 1.5 mm).
      EXPECT_NEAR(out.volumes[k].sourceML, c.expectedML[k], 0.03 * c.expectedML[k]);
      EXPECT_NEAR(out.volumes[k].sourceML, out.volumes[k].targetML, 0.02 * out.volumes[k].targetML);
    }
    EXPECT_NEAR(out.sourceLiverML, countNonZero(liver.mask) * liver.voxelML(), 1e-9); // a partition of the liver
  }
}

TEST(SegmentProjection, RefusesALabelInAnotherFrameAndEmptySegments) {
  const TriMesh source = test::ellipsoid(10, 80, 60, 45);
  const std::vector<int> lm = axisExtremes(source);
  const MappedLiver s = mapLiver(source);
  const ProjectionRoute route = directRoute(s, lm, s, lm);
  const Rigid none{Eigen::Matrix3d::Identity(), {0, 0, 0}};
  const auto segments = quadrantSegments(source, none);
  const Rigid far{Eigen::Matrix3d::Identity(), {200, 0, 0}};
  try {
    projectSegments(route, *segments, voxelised(far.apply(source), 2.0));
    FAIL() << "a label 200 mm away from its surface was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("same frame"), std::string::npos) << e.what();
  }
  auto empty = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
  EXPECT_THROW(projectSegments(route, *empty, voxelised(source, 2.0)), std::invalid_argument);
}

TEST(CurveProjection, ShapeFeaturesAreComputedOncePerLiverAndServedOnlyForTheSameMesh) {
  // Two different shapes, so that the refinement has something to do.
  const TriMesh source = test::ellipsoid(10, 80, 60, 45), target = test::ellipsoid(10, 70, 66, 50);
  AlignmentOptions o;
  o.refineByShape = true;
  o.refinement.iterationsPerStage = 3;
  const MappedLiver s = mapLiver(source), t = mapLiver(target);
  const std::vector<int> ls = axisExtremes(source), lt = axisExtremes(target);
  const LiverCorrespondence first = alignLivers(s, ls, t, lt, o);
  const LiverCorrespondence second = alignLivers(s, ls, t, lt, o);
  EXPECT_EQ(s.features->computed(), 1);
  EXPECT_EQ(t.features->computed(), 1);
  EXPECT_EQ((first.sourceSphere - second.sourceSphere).cwiseAbs().maxCoeff(), 0.0);
  // Without the cache (fresh copies): the same map.
  MappedLiver s2 = s, t2 = t;
  s2.features = std::make_shared<ShapeFeatureCache>();
  t2.features = std::make_shared<ShapeFeatureCache>();
  const LiverCorrespondence fresh = alignLivers(s2, ls, t2, lt, o);
  EXPECT_EQ((first.sourceSphere - fresh.sourceSphere).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(first.refinementMeanDisplacement, 0.0);
  // Another feature option set, and a copy whose mesh changed, are computed anew, not served stale.
  AlignmentOptions other = o;
  other.refinement.features.concavityRadii = {0.05};
  alignLivers(s, ls, t, lt, other);
  EXPECT_EQ(s.features->computed(), 2);
  MappedLiver scaled = s; // shares s's cache
  scaled.mesh.V *= 1.2;
  alignLivers(scaled, ls, t, lt, o);
  EXPECT_EQ(s.features->computed(), 3);
  EXPECT_EQ(t.features->computed(), 2);
}
