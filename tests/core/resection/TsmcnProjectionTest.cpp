// Curves carried onto another surface (CurveSnapping), and the tsmcn
// validation pipeline (bench/tsmcn_projection_bench.cpp) on two real
// 3D-IRCADb livers of ../shared/data: labelled curves through repair and
// remeshing, projection onto the same and onto another liver.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <vtkPolyData.h>

#include "TestData.h"
#include "core/mapping/MappingTestMeshes.h"
#include "landmarks/LandmarkProposal.h"
#include "mesh/SurfaceLocator.h"
#include "resection/CurveSnapping.h"
#include "resection/LabelledLiverPreparation.h"
#include "mapping/MappingGeometry.h"
#include "resection/projection/CurveProjection.h"
#include "resection/projection/MeanShapeAtlas.h"

using namespace hepatica;

namespace {

double norm(const Vec3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }

double farthestFromSurface(const std::vector<Vec3>& pts, vtkPolyData* surface) {
  const SurfaceLocator locator(surface);
  double worst = 0;
  for (const Vec3& p : pts) worst = std::max(worst, locator.closest(p).distance);
  return worst;
}

struct TsmcnLiver {
  std::string obj, edges, eseg;
};

TsmcnLiver files(const std::filesystem::path& dir, const std::string& name) {
  return {(dir / "3dircadb_obj" / (name + ".obj")).string(), (dir / "3dircadb_edges" / (name + ".edges")).string(),
          (dir / "3dircadb_eseg" / (name + ".eseg")).string()};
}

LabelledLiver prepare(const TsmcnLiver& f) {
  return prepareLabelledLiver(f.obj, f.edges, f.eseg, {{2, "ligament"}, {3, "ridge"}});
}

std::vector<int> proposedLandmarks(const LabelledLiver& l) {
  std::vector<int> out;
  for (const LandmarkProposal& p : proposeLandmarks(l.surface, *builtInLandmarkTemplate("shape-model-11")))
    out.push_back(p.vertex);
  return out;
}

} // namespace

TEST(CurveSnapping, ACurveOffASphereLandsOnItWithItsDisplacement) {
  TriMesh sphere = test::icosphere(20); // 4002 vertices, radius 1
  sphere.V *= 50.0;
  const auto surface = toPolyData(sphere);
  SurfaceCurve arc{"arc", {}, false};
  for (int i = 0; i <= 10; ++i) { // a quarter circle 5 mm outside the sphere
    const double t = M_PI / 2 * i / 10.0;
    arc.points.push_back({55 * std::cos(t), 55 * std::sin(t), 0});
  }
  const SnappedCurve s = snapCurveToSurface(arc, surface, 2.0);
  EXPECT_EQ(s.curve.name, "arc");
  // Resampled every 2 mm along the 86 mm chord polyline: 44 samples, ends kept.
  EXPECT_NEAR(double(s.curve.points.size()), std::ceil(arc.length() / 2.0) + 1, 1.0);
  for (const Vec3& p : s.curve.points) EXPECT_NEAR(norm(p), 50.0, 0.1); // the flat facets are within 0.1 mm
  EXPECT_LT(farthestFromSurface(s.curve.points, surface), 1e-9);
  EXPECT_NEAR(s.maxDisplacement, 5.0, 0.1);
  EXPECT_GT(s.meanDisplacement, 4.5);
  EXPECT_LE(s.meanDisplacement, s.maxDisplacement);
  EXPECT_THROW(snapCurveToSurface(SurfaceCurve{"empty", {}, false}, surface), std::invalid_argument);
  EXPECT_THROW(snapCurveToSurface(arc, surface, 0.0), std::invalid_argument);
}

TEST(TsmcnProjection, RealLiversKeepTheirCurvesAndProjectSanely) {
  HEPATICA_REQUIRE_SHARED(dir, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj");
  const std::filesystem::path data = dir.parent_path().parent_path();
  const LabelledLiver a = prepare(files(data, "3Dircadb-18")), b = prepare(files(data, "3Dircadb-20"));
  for (const LabelledLiver* l : {&a, &b}) {
    ASSERT_EQ(l->curves.size(), 2u);
    // Carried onto the prepared surface, within a few mm of where the raw mesh had them.
    for (const SnappedCurve& c : l->curves) {
      EXPECT_LT(farthestFromSurface(c.curve.points, l->surface), 1e-6) << c.curve.name;
      EXPECT_LT(c.maxDisplacement, 6.0) << c.curve.name;
    }
    EXPECT_GT(l->rawLengths[0], 30.0); // ligament
    EXPECT_LT(l->rawLengths[0], 150.0);
    EXPECT_GT(l->rawLengths[1], 100.0); // ridge
    EXPECT_NEAR(l->curves[1].curve.length(), l->rawLengths[1], 0.15 * l->rawLengths[1]);
  }
  const std::vector<int> la = proposedLandmarks(a), lb = proposedLandmarks(b);
  ASSERT_EQ(la.size(), 11u);

  // Onto itself: the ligament lands on itself.
  const ProjectionRoute self = directRoute(a.mapped, la, a.mapped, la, 1.0);
  const std::vector<Vec3> same = projectTargetCurves(self, {a.curves[0].curve.points}).front();
  EXPECT_LT(curveDistance(same, a.curves[0].curve.points).max, 0.05);

  // Onto another patient's liver: on B's surface, a finite distance from B's own ligament.
  const ProjectionRoute other = directRoute(b.mapped, lb, a.mapped, la, 1.0);
  const std::vector<Vec3> moved = projectTargetCurves(other, {a.curves[0].curve.points}).front();
  ASSERT_EQ(moved.size(), a.curves[0].curve.points.size());
  EXPECT_LT(farthestFromSurface(moved, b.surface), 1e-6);
  const CurveDistance d = curveDistance(moved, b.curves[0].curve.points);
  EXPECT_TRUE(std::isfinite(d.mean));
  EXPECT_GT(d.mean, 0.1); // two patients: not the same curve
  EXPECT_LT(d.mean, 60.0); // generous: the livers are ~200 mm wide
}

TEST(TsmcnProjection, ShapeRefinementKeepsTheSelfMapAndStaysFoldFreeBetweenPatients) {
  HEPATICA_REQUIRE_SHARED(dir, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj");
  const std::filesystem::path data = dir.parent_path().parent_path();
  const LabelledLiver a = prepare(files(data, "3Dircadb-18")), b = prepare(files(data, "3Dircadb-20"));
  const std::vector<int> la = proposedLandmarks(a), lb = proposedLandmarks(b);
  AlignmentOptions refined;
  refined.gamma = 1.0;
  refined.refineByShape = true;

  // The same liver: equal features everywhere, nothing to move.
  const ProjectionRoute self = directRoute(a.mapped, la, a.mapped, la, refined);
  EXPECT_LT(self.legs.front().refinementMeanDisplacement, 1e-3);
  const std::vector<Vec3> same = projectTargetCurves(self, {a.curves[0].curve.points}).front();
  EXPECT_LT(curveDistance(same, a.curves[0].curve.points).max, 0.5);

  // Two patients: the sphere moves, stays fold-free, the curve stays on B's surface.
  const ProjectionRoute other = directRoute(b.mapped, lb, a.mapped, la, refined);
  const LiverCorrespondence& leg = other.legs.front();
  ASSERT_FALSE(leg.refinementStages.empty());
  EXPECT_GT(leg.refinementMeanDisplacement, 1e-3);
  EXPECT_EQ(countFlipped(leg.sourceSphere, leg.source.F, surfaceOrientationSign(leg.source.V, leg.source.F)), 0);
  for (const FeatureStage& st : leg.refinementStages) EXPECT_LE(st.residualAfter, st.residualBefore) << st.channel;
  const std::vector<Vec3> moved = projectTargetCurves(other, {a.curves[0].curve.points}).front();
  EXPECT_LT(farthestFromSurface(moved, b.surface), 1e-6);
  const CurveDistance d = curveDistance(moved, b.curves[0].curve.points);
  EXPECT_GT(d.mean, 0.1);
  EXPECT_LT(d.mean, 60.0);
  std::printf("3Dircadb-18 ligament onto 3Dircadb-20, refined: mean %.2f mm (sphere moved %.2f deg on average)\n", d.mean,
              leg.refinementMeanDisplacement * 180 / M_PI);
}

TEST(TsmcnProjection, ALiverWithAHandleIsRefusedWithTheReason) {
  HEPATICA_REQUIRE_SHARED(dir, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-19.obj");
  const std::filesystem::path data = dir.parent_path().parent_path();
  try {
    prepare(files(data, "3Dircadb-19"));
    FAIL() << "3Dircadb-19 repairs to genus 1 and must be refused";
  } catch (const LiverPreparationRefused& e) {
    EXPECT_EQ(e.stage, LiverPreparationRefused::Stage::Repair);
    EXPECT_NE(std::string(e.what()).find("3Dircadb-19.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("genus 1"), std::string::npos) << e.what();
  }
}

TEST(TsmcnProjection, MissingLabelIsRefusedNamingTheFile) {
  HEPATICA_REQUIRE_SHARED(dir, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj");
  const TsmcnLiver f = files(dir.parent_path().parent_path(), "3Dircadb-18");
  try {
    prepareLabelledLiver(f.obj, f.edges, f.eseg, {{7, "nothing"}});
    FAIL() << "label 7 has no edges";
  } catch (const LiverPreparationRefused& e) {
    EXPECT_EQ(e.stage, LiverPreparationRefused::Stage::Curves);
    EXPECT_NE(std::string(e.what()).find("3Dircadb-18.obj"), std::string::npos) << e.what();
  }
}

TEST(TsmcnProjection, TheAtlasOfTwoRealLiversLiesBetweenThemInCorrespondence) {
  HEPATICA_REQUIRE_SHARED(dir, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj");
  const std::filesystem::path data = dir.parent_path().parent_path();
  const LabelledLiver a = prepare(files(data, "3Dircadb-18")), b = prepare(files(data, "3Dircadb-20"));
  const std::vector<AtlasInput> in{{&a.mapped, proposedLandmarks(a), "18"}, {&b.mapped, proposedLandmarks(b), "20"}};
  AtlasOptions none;
  none.iterations = 0; // the template itself: the distance of 18's corresponded vertices to 20's
  const double apart = buildMeanShapeAtlas(in, 1, none).members[0].meanDistance;
  const MeanShapeAtlas atlas = buildMeanShapeAtlas(in, 1);
  ASSERT_EQ(atlas.usedCount(), 2) << atlas.members[0].reason;
  EXPECT_EQ(atlas.atlas.mesh.vertexCount(), b.mapped.mesh.vertexCount()); // the template's connectivity
  Eigen::MatrixXd d;
  shapeMedoid({&a.mapped.mesh, &b.mapped.mesh, &atlas.atlas.mesh}, &d);
  std::printf("corresponded distance 18-20 %.2f mm, 18-atlas %.2f, 20-atlas %.2f mm; centred surface distance 18-20 "
              "%.2f, 18-atlas %.2f, 20-atlas %.2f mm\n",
              apart, atlas.members[0].meanDistance, atlas.members[1].meanDistance, d(0, 1), d(0, 2), d(1, 2));
  // The mean lies between the two in correspondence (about halfway; measured 27.4 against 11.6 / 12.9 mm). Not
  // in surface distance: the correspondence slides tangentially by more than the surfaces lie apart, and the
  // average of mismatched points is a shape unlike either (docs/resection.md "Through a mean-shape atlas").
  EXPECT_LT(atlas.members[0].meanDistance, 0.6 * apart);
  EXPECT_LT(atlas.members[1].meanDistance, 0.6 * apart);
  // Each liver's ligament through the atlas lands on the other liver's surface.
  const ProjectionRoute toA = alignToAtlas(atlas, a.mapped, proposedLandmarks(a));
  const ProjectionRoute toB = alignToAtlas(atlas, b.mapped, proposedLandmarks(b));
  const std::vector<Vec3>& lig = a.curves[0].curve.points;
  Matrix3Xr pts(Eigen::Index(lig.size()), 3);
  for (size_t i = 0; i < lig.size(); ++i) pts.row(Eigen::Index(i)) << lig[i][0], lig[i][1], lig[i][2];
  const Matrix3Xr onB = throughAtlas(toA, toB, pts);
  std::vector<Vec3> moved;
  for (Eigen::Index i = 0; i < onB.rows(); ++i) moved.push_back({onB(i, 0), onB(i, 1), onB(i, 2)});
  EXPECT_LT(farthestFromSurface(moved, b.surface), 1e-6);
  EXPECT_LT(curveDistance(moved, b.curves[0].curve.points).mean, 60.0);
}
