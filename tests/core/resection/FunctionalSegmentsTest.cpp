// Vessel skeletons, branch naming, Couinaud segments (planar and
// territory) and resection paths on a synthetic liver with known answers.
#include <cmath>

#include <gtest/gtest.h>
#include <vtkCellLocator.h>
#include <vtkNew.h>

#include "SyntheticLiver.h"
#include "resection/HepatectomyPlan.h"

using namespace hepatica;
using hepatica::test::SyntheticLiver;

namespace {

const SyntheticLiver& liver() {
  static const SyntheticLiver s = test::makeSyntheticLiver();
  return s;
}

HepatectomyPlan plan(SegmentMethod method) {
  HepatectomyInputs in;
  in.liver = liver().liver;
  in.portal = liver().portal;
  in.hepatic = liver().hepatic;
  HepatectomyOptions o;
  o.segments.method = method;
  return planHepatectomy(in, o);
}

const HepatectomyPlan& planar() {
  static const HepatectomyPlan p = plan(SegmentMethod::Planar);
  return p;
}
const HepatectomyPlan& territory() {
  static const HepatectomyPlan p = plan(SegmentMethod::Territory);
  return p;
}

/// The analytic planar segment: sector by the vein angles, superior/inferior by z.
int analyticSegment(const Vec3& p, const SyntheticLiver& s) {
  const double a = angleAroundAxis(p, s.ivcAxis);
  const bool sup = p[2] >= s.portalZ;
  if (a < s.veinAngle[RHV]) return sup ? 7 : 6;
  if (a < s.veinAngle[MHV]) return sup ? 8 : 5;
  if (a < s.veinAngle[LHV]) return 4;
  return sup ? 2 : 3;
}

/// Distance (mm) from p to the nearest analytic boundary (vein half-planes, transverse plane).
double boundaryDistance(const Vec3& p, const SyntheticLiver& s) {
  double d = std::abs(p[2] - s.portalZ);
  const double r = std::hypot(p[0] - s.ivcAxis[0], p[1] - s.ivcAxis[1]);
  const double a = angleAroundAxis(p, s.ivcAxis);
  // The MHV plane's far half (behind the IVC) is the posterior ray, angle 0.
  for (double phi : {s.veinAngle[0], s.veinAngle[1], s.veinAngle[2], 0.0}) {
    const double diff = std::abs(std::remainder(a - phi, 2 * M_PI));
    d = std::min(d, diff < M_PI / 2 ? r * std::sin(diff) : r);
  }
  return d;
}

} // namespace

TEST(VesselSkeleton, FollowsAStraightTubeWithItsRadius) {
  PlacedMask grid = gridCovering({-10, 10, -10, 10, -40, 40}, 1.0, 3.0);
  test::rasterise({{{0, 0, -30}, {0, 0, 30}, 4.0}}, grid, grid.mask);
  const SkeletonResult r = skeletonizeVessels(grid, "tube");
  ASSERT_GE(r.skeleton.size(), 50);
  EXPECT_EQ(r.skeleton.leaves().size(), 1u); // a tube has two ends: the root and one leaf
  for (int v = 0; v < r.skeleton.size(); ++v) {
    if (std::abs(r.skeleton.points[v][2]) > 25) continue; // TEASAR's ends run to a corner of the cut face
    EXPECT_LE(std::hypot(r.skeleton.points[v][0], r.skeleton.points[v][1]), 1.01);
    EXPECT_NEAR(r.skeleton.radius[v], 4.5, 1.0);
  }
}

TEST(VesselSkeleton, EmptyMaskIsRefused) {
  PlacedMask grid = gridCovering({0, 10, 0, 10, 0, 10}, 1.0, 0);
  EXPECT_THROW(skeletonizeVessels(grid, "empty"), std::invalid_argument);
}

TEST(VesselAnatomy, NamesPortalAndHepaticBranches) {
  const HepatectomyPlan& p = planar();
  const Vec3 b = p.portal.bifurcationPoint();
  // TEASAR joins a later branch where the penalised path meets the tree: the junction lies within a few mm.
  EXPECT_NEAR(b[0], 0, 8);
  EXPECT_NEAR(b[1], -10, 8);
  EXPECT_NEAR(b[2], -10, 8);
  EXPECT_TRUE(p.hepatic.ivcInTree);
  EXPECT_NEAR(p.hepatic.confluence()[0], 0, 2);
  EXPECT_NEAR(p.hepatic.confluence()[1], 20, 2);
  // Every vein's nodes lie along its own tube.
  for (int v = 0; v < p.hepatic.skeleton.size(); ++v) {
    const int k = p.hepatic.vein[v];
    if (k < 0) continue;
    EXPECT_LT(test::segmentDistance(p.hepatic.skeleton.points[v], liver().hepaticTubes[1 + k]), 3.0) << "vein " << k;
  }
  // Left portal nodes lie to the patient's left (+x) of the right ones.
  double leftX = 0, rightX = 0;
  int nl = 0, nr = 0;
  for (int v = 0; v < p.portal.skeleton.size(); ++v) {
    if (p.portal.part[v] == PortalPart::Left) leftX += p.portal.skeleton.points[v][0], ++nl;
    if (p.portal.part[v] == PortalPart::Right) rightX += p.portal.skeleton.points[v][0], ++nr;
  }
  ASSERT_GT(nl, 0);
  ASSERT_GT(nr, 0);
  EXPECT_GT(leftX / nl, 10);
  EXPECT_LT(rightX / nr, -10);
}

TEST(VesselAnatomy, TooFewHepaticVeinsAreAMissingBranch) {
  const SyntheticLiver& s = liver();
  Mask twoVeins;
  test::rasterise({s.hepaticTubes[0], s.hepaticTubes[1], s.hepaticTubes[2]}, s.liver, twoVeins);
  HepatectomyInputs in{s.liver, s.portal, twoVeins, nullptr};
  try {
    planHepatectomy(in);
    FAIL() << "two hepatic veins were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("missing branches"), std::string::npos) << e.what();
  }
}

TEST(FunctionalSegments, PartitionTheLiverAndVolumesSumToTheTotal) {
  for (const HepatectomyPlan* p : {&planar(), &territory()}) {
    const Mask& labels = p->segments.labels.mask;
    ASSERT_TRUE(labels.sameGrid(liver().liver.mask));
    size_t mismatched = 0;
    for (size_t v = 0; v < labels.size(); ++v) mismatched += (labels.data[v] != 0) != (liver().liver.mask.data[v] != 0);
    EXPECT_EQ(mismatched, 0u);
    double sum = 0;
    for (int s = 1; s <= 8; ++s) {
      EXPECT_GT(p->segments.volumeML[s], 0) << segmentName(s) << " " << toString(p->segments.method);
      sum += p->segments.volumeML[s];
    }
    const double total = double(countNonZero(liver().liver.mask)) * liver().liver.voxelML();
    EXPECT_NEAR(sum, total, 1e-6);
    EXPECT_NEAR(p->segments.liverVolumeML, total, 1e-6);
    EXPECT_NEAR(total, 4.0 / 3.0 * M_PI * 100 * 70 * 60 / 1000, 0.02 * total); // the ellipsoid
  }
}

TEST(FunctionalSegments, PlanarSegmentsMatchTheAnalyticPlaneSplit) {
  const HepatectomyPlan& p = planar();
  const SyntheticLiver& s = liver();
  const Mask& labels = p.segments.labels.mask;
  size_t checked = 0, wrong = 0;
  for (int k = 0; k < labels.nz; ++k)
    for (int j = 0; j < labels.ny; ++j)
      for (int i = 0; i < labels.nx; ++i) {
        if (!labels.at(i, j, k)) continue;
        const Vec3 q = s.liver.position(i, j, k);
        if (p.segments.frame.inCaudateRegion(q)) {
          EXPECT_EQ(labels.at(i, j, k), 1);
          continue;
        }
        if (boundaryDistance(q, s) < 3.0) continue; // the fitted planes follow voxel-centred skeletons
        ++checked;
        wrong += labels.at(i, j, k) != analyticSegment(q, s);
        if (labels.at(i, j, k) != analyticSegment(q, s) && std::getenv("DBG")) std::printf("got %d want %d at %.0f %.0f %.0f\n", labels.at(i, j, k), analyticSegment(q, s), q[0], q[1], q[2]);
      }
  if (std::getenv("DBG")) {
    const Plane& pp = p.segments.frame.portalPlane;
    std::printf("portal plane %.2f %.2f %.2f n %.3f %.3f %.3f\n", pp.point[0], pp.point[1], pp.point[2], pp.normal[0], pp.normal[1], pp.normal[2]);
  }
  EXPECT_GT(checked, 50000u);
  // Skeleton points sit on a 2 mm voxel grid: the fitted planes tilt by a few hundredths.
  EXPECT_LT(double(wrong) / double(checked), 0.005) << wrong << " of " << checked;
}

TEST(FunctionalSegments, TerritoriesFollowTheNearestPortalBranch) {
  const HepatectomyPlan& t = territory();
  const SyntheticLiver& s = liver();
  const Mask& labels = t.segments.labels.mask;
  size_t checked = 0, wrong = 0, differFromPlanar = 0;
  for (int k = 0; k < labels.nz; ++k)
    for (int j = 0; j < labels.ny; ++j)
      for (int i = 0; i < labels.nx; ++i) {
        const int l = labels.at(i, j, k);
        if (l != 6 && l != 7) continue;
        const Vec3 q = s.liver.position(i, j, k);
        const double d6 = test::segmentDistance(q, s.vi), d7 = test::segmentDistance(q, s.vii);
        if (std::abs(d6 - d7) < 0.15 * std::min(d6, d7) + 3.0) continue; // near-ties: voxel paths are not straight
        ++checked;
        wrong += l != (d6 < d7 ? 6 : 7);
        differFromPlanar += l != planar().segments.labels.mask.at(i, j, k);
      }
  EXPECT_GT(checked, 5000u);
  EXPECT_LT(double(wrong) / double(checked), 0.01) << wrong << " of " << checked;
  EXPECT_GT(differFromPlanar, 100u) << "the asymmetric VI/VII branches should move the boundary off the plane";
  EXPECT_LT(t.segments.unreachedVoxels, countNonZero(s.liver.mask) / 50);
}

TEST(ResectionPaths, LieOnTheSurfaceAlongTheirBoundary) {
  const HepatectomyPlan& p = planar();
  ASSERT_EQ(p.paths.size(), 5u);
  vtkSmartPointer<vtkPolyData> surface = toPolyData(p.surface);
  vtkNew<vtkCellLocator> locator;
  locator->SetDataSet(surface);
  locator->BuildLocator();
  for (const SurfaceCurve& c : p.paths) {
    EXPECT_GT(c.length(), 40) << c.name;
    for (const Vec3& q : c.points) {
      double closest[3], d2;
      vtkIdType cell;
      int sub;
      locator->FindClosestPoint(q.data(), closest, cell, sub, d2);
      EXPECT_LT(std::sqrt(d2), 1e-6) << c.name;
    }
  }
  // The RHV path runs along the vertical half-plane of the right hepatic vein.
  const SurfaceCurve* rhv = nullptr;
  for (const SurfaceCurve& c : p.paths)
    if (c.name == "RHV") rhv = &c;
  ASSERT_NE(rhv, nullptr);
  for (const Vec3& q : rhv->points) {
    const double r = std::hypot(q[0] - liver().ivcAxis[0], q[1] - liver().ivcAxis[1]);
    const double off = r * std::sin(std::abs(angleAroundAxis(q, liver().ivcAxis) - liver().veinAngle[RHV]));
    EXPECT_LT(off, 4.0);
  }
}

TEST(HepatectomyPlan, VesselsOutsideTheLiverAreRefused) {
  const SyntheticLiver& s = liver();
  Mask shifted(s.portal.nx, s.portal.ny, s.portal.nz, s.portal.spacing, 0);
  PlacedMask grid = s.liver;
  test::rasterise({{{-95, -60, -80}, {95, -60, -80}, 3.0}}, grid, shifted); // below and in front of the liver
  HepatectomyInputs in{s.liver, shifted, s.hepatic, nullptr};
  try {
    planHepatectomy(in);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the liver"), std::string::npos) << e.what();
  }
  Mask empty(s.portal.nx, s.portal.ny, s.portal.nz, s.portal.spacing, 0);
  HepatectomyInputs none{s.liver, empty, s.hepatic, nullptr};
  EXPECT_THROW(planHepatectomy(none), std::invalid_argument);
}

namespace {

HepatectomyPlan umbilicalPlan(const test::UmbilicalLiver& s, SegmentMethod method, bool umbilical) {
  HepatectomyInputs in;
  in.liver = s.liver;
  in.portal = s.portal;
  in.hepatic = s.hepatic;
  HepatectomyOptions o;
  o.segments.method = method;
  o.segments.umbilicalFissure = umbilical;
  return planHepatectomy(in, o);
}

} // namespace

TEST(FunctionalSegments, UmbilicalFissureSeparatesIVFromIIAndIII) {
  const test::UmbilicalLiver s = test::makeUmbilicalLiver();
  // The analytic fissure: the vertical plane through the umbilical portion, normal to the patient's left.
  const Vec3 a = s.umbilicalStart, b = s.umbilicalEnd;
  const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
  const Vec3 n{-(b[1] - a[1]) / len, (b[0] - a[0]) / len, 0};
  const Plane fissure{a, n[0] > 0 ? n : Vec3{-n[0], -n[1], 0}};
  for (SegmentMethod method : {SegmentMethod::Territory, SegmentMethod::Planar}) {
    SCOPED_TRACE(toString(method));
    const HepatectomyPlan p = umbilicalPlan(s, method, true);
    const CouinaudFrame& f = p.segments.frame;
    ASSERT_TRUE(f.umbilicalBoundary);
    EXPECT_GT(f.umbilicalPlane.normal[0], 0.95) << "normal towards the lateral side";
    EXPECT_LT(std::abs(f.umbilicalPlane.signedDistance(a)), 4.0);
    EXPECT_LT(std::abs(f.umbilicalPlane.signedDistance(b)), 4.0);
    const double cosine = f.umbilicalPlane.normal[0] * fissure.normal[0] + f.umbilicalPlane.normal[1] * fissure.normal[1];
    EXPECT_LT(std::acos(std::min(1.0, cosine)) * 180 / M_PI, 6.0) << "tilt of the fitted fissure";
    size_t checked = 0, agree = 0;
    const PlacedMask& L = p.segments.labels;
    for (int k = 0; k < L.mask.nz; ++k)
      for (int j = 0; j < L.mask.ny; ++j)
        for (int i = 0; i < L.mask.nx; ++i) {
          const int label = L.mask.at(i, j, k);
          if (label < 2 || label > 4) continue;
          const double d = fissure.signedDistance(L.position(i, j, k));
          if (std::abs(d) < 8.0) continue; // the fitted plane may tilt a few degrees over the liver's 140 mm
          ++checked;
          agree += (d > 0) == (label != 4) ? 1 : 0;
        }
    ASSERT_GT(checked, 10000u);
    EXPECT_GT(double(agree) / double(checked), 0.99) << agree << " of " << checked;
    // The left hepatic vein runs to the lateral tip: by the LHV rule II + III is much smaller.
    const HepatectomyPlan byVein = umbilicalPlan(s, method, false);
    EXPECT_FALSE(byVein.segments.frame.umbilicalBoundary);
    const double lateral = p.segments.volumeML[2] + p.segments.volumeML[3];
    const double lateralByVein = byVein.segments.volumeML[2] + byVein.segments.volumeML[3];
    EXPECT_GT(lateral, lateralByVein + 50) << lateral << " vs " << lateralByVein << " ml";
    EXPECT_GT(p.segments.volumeML[2], 10);
    EXPECT_GT(p.segments.volumeML[3], 10);
  }
}

TEST(FunctionalSegments, WithoutAnUmbilicalPortionTheLeftHepaticVeinDecidesWithAWarning) {
  // The plain synthetic liver's LPV divides at once into IV, II and III: no stretch runs anteriorly.
  const HepatectomyPlan& p = planar();
  EXPECT_FALSE(p.segments.frame.umbilicalBoundary);
  bool warned = false;
  for (const std::string& w : p.warnings) warned |= w.find("umbilical portion") != std::string::npos;
  EXPECT_TRUE(warned);
}
