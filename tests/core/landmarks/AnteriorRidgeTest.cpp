// The ridge and notch rules on generated shapes with a known answer
// (docs/landmarks.md "Session 8: ridge and notch rules"): a lens (two
// intersecting balls) has a sharp circular rim; cut a notch into its rim and
// the notch rule must find it.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>

#include "landmarks/AnteriorRidge.h"
#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "landmarks/RidgeNotch.h"

namespace hepatica {
namespace {

// The lens's rim lies in the plane through the L axis and the
// anterior-inferior direction (0, -1, -1): the plane's normal m = (0, 1, -1)/sqrt2.
const Eigen::Vector3d kRimNormal = Eigen::Vector3d(0, 1, -1).normalized();
constexpr double kBallRadius = 120, kBallOffset = 90; // rim radius sqrt(120^2 - 90^2) = 79 mm

/// A star-shaped surface: the unit sphere's vertices moved to radius(d) along their direction d.
vtkSmartPointer<vtkPolyData> radialSurface(const std::function<double(const Eigen::Vector3d&)>& radius) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(240);
  sphere->SetPhiResolution(120);
  sphere->Update();
  vtkSmartPointer<vtkPolyData> s = sphere->GetOutput();
  for (vtkIdType i = 0; i < s->GetNumberOfPoints(); ++i) {
    double p[3];
    s->GetPoint(i, p);
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]).normalized();
    const Eigen::Vector3d q = radius(d) * d;
    s->GetPoints()->SetPoint(i, q[0] * 1.3, q[1], q[2]); // longer from right to left, like a liver
  }
  s->Modified();
  return s;
}

double lensRadius(const Eigen::Vector3d& d) {
  double r = 1e300;
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector3d c = side * kBallOffset * kRimNormal;
    const double b = d.dot(c);
    r = std::min(r, b + std::sqrt(b * b - c.squaredNorm() + kBallRadius * kBallRadius));
  }
  return r;
}

Eigen::Vector3d pointOf(vtkPolyData* s, int i) {
  double p[3];
  s->GetPoint(i, p);
  return {p[0], p[1], p[2]};
}

// Where the notch is cut: the rim direction 25 degrees from the
// anterior-inferior point towards the patient's left.
Eigen::Vector3d notchDirection() {
  const Eigen::Vector3d front = Eigen::Vector3d(0, -1, -1).normalized(), left(1, 0, 0);
  const double a = 25.0 * M_PI / 180.0;
  return (std::cos(a) * front + std::sin(a) * left).normalized();
}

double notchedRadius(const Eigen::Vector3d& d) {
  const double angle = std::acos(std::clamp(d.dot(notchDirection()), -1.0, 1.0));
  return lensRadius(d) - 18.0 * std::exp(-angle * angle / (2 * 0.12 * 0.12));
}

SurfaceFrame patientFrame(vtkPolyData* s) { return surfaceFrame(s, ProposalFrame::Patient); }

TEST(AnteriorRidge, SharpnessIsHighOnACreaseAndLowOnTheSmoothFaces) {
  auto lens = radialSurface(lensRadius);
  const Eigen::VectorXd sharp = surfaceSharpness(lens, outwardVertexNormals(lens), 6.0);
  double rim = 0, face = 0;
  int nRim = 0, nFace = 0;
  for (int i = 0; i < int(lens->GetNumberOfPoints()); ++i) {
    const Eigen::Vector3d p = pointOf(lens, i).cwiseQuotient(Eigen::Vector3d(1.3, 1, 1));
    const double offPlane = std::abs(p.dot(kRimNormal));
    if (offPlane < 1.0) rim += sharp[i], ++nRim;
    if (offPlane > 20.0) face += sharp[i], ++nFace;
  }
  ASSERT_GT(nRim, 50);
  ASSERT_GT(nFace, 1000);
  rim /= nRim, face /= nFace;
  // The lens's faces are spheres of radius 120 mm (sharpness ~ r/(4R) = 0.01);
  // the rim is a crease with faces 2 x 41 degrees off the tangent plane.
  EXPECT_LT(face, 0.05);
  EXPECT_GT(rim, 0.2);
  EXPECT_GT(rim, 5 * face);
}

TEST(AnteriorRidge, TracedRidgeFollowsTheAnteriorRimOfAWedge) {
  auto lens = radialSurface(lensRadius);
  const AnteriorRidge ridge = traceAnteriorRidge(lens, patientFrame(lens));
  ASSERT_GT(ridge.path.size(), 20u);
  double maxOff = 0;
  for (int v : ridge.path) {
    const Eigen::Vector3d p = pointOf(lens, v).cwiseQuotient(Eigen::Vector3d(1.3, 1, 1));
    maxOff = std::max(maxOff, std::abs(p.dot(kRimNormal)));
    EXPECT_GT(p.dot(Eigen::Vector3d(0, -1, -1)), -5.0) << "the path keeps to the anterior-inferior half of the rim";
  }
  EXPECT_LT(maxOff, 4.0) << "every path vertex on the rim (the crease), within a triangle's width";
  // From the patient's right to the left along the front of a rim of 79 mm
  // radius (x 1.3 along L; half of it is ~290 mm; measured 241 mm).
  EXPECT_LT(pointOf(lens, ridge.path.front())[0], -60.0);
  EXPECT_GT(pointOf(lens, ridge.path.back())[0], 60.0);
  EXPECT_GT(ridge.arc.back(), 200.0);
  EXPECT_EQ(ridge.arc.size(), ridge.path.size());
}

TEST(AnteriorRidge, NotchRuleFindsANotchCutIntoTheRim) {
  auto lens = radialSurface(notchedRadius);
  const Eigen::Vector3d d = notchDirection();
  const Eigen::Vector3d deepest = notchedRadius(d) * d.cwiseProduct(Eigen::Vector3d(1.3, 1, 1));
  LandmarkTemplate t;
  t.id = "notch-test", t.name = "notch";
  LandmarkDefinition notch;
  notch.label = "1", notch.name = "notch";
  notch.proposal = {{"objective", "notch"}};
  LandmarkDefinition lowest;
  lowest.label = "2", lowest.name = "lowest ridge point";
  lowest.proposal = {{"objective", "extreme"}, {"direction", {0, 0, -1}}, {"on", "ridge"}};
  t.landmarks = {notch, lowest};
  const auto proposals = proposeLandmarks(lens, t);
  ASSERT_TRUE(proposals[0].valid()) << proposals[0].note;
  EXPECT_TRUE(proposals[0].note.empty()) << proposals[0].note;
  const Eigen::Vector3d found(proposals[0].point.position[0], proposals[0].point.position[1], proposals[0].point.position[2]);
  // The notch is ~25 mm wide (2 sigma) on a ~240 mm ridge; measured 10.6 mm from its deepest point.
  EXPECT_LT((found - deepest).norm(), 12.0) << "the notch's deepest rim point";
  // The lowest ridge point is on the rim, not the lowest point of the surface.
  const Eigen::Vector3d low(proposals[1].point.position[0], proposals[1].point.position[1], proposals[1].point.position[2]);
  EXPECT_LT(std::abs(low.cwiseQuotient(Eigen::Vector3d(1.3, 1, 1)).dot(kRimNormal)), 4.0);
}

TEST(AnteriorRidge, IndentationIsPositiveInANotchAndNegativeOnABulge) {
  auto lens = radialSurface(notchedRadius);
  const AnteriorRidge ridge = traceAnteriorRidge(lens, patientFrame(lens));
  ASSERT_FALSE(ridge.path.empty());
  const std::vector<double> depth = ridgeIndentation(lens, outwardVertexNormals(lens), ridge.path, ridge.arc, 20.0);
  const Eigen::Vector3d d = notchDirection();
  const Eigen::Vector3d deepest = notchedRadius(d) * d.cwiseProduct(Eigen::Vector3d(1.3, 1, 1));
  size_t nearest = 0;
  for (size_t k = 0; k < ridge.path.size(); ++k)
    if ((pointOf(lens, ridge.path[k]) - deepest).norm() < (pointOf(lens, ridge.path[nearest]) - deepest).norm()) nearest = k;
  EXPECT_GT(depth[nearest], 5.0) << "mm behind the chord in the notch";
  // Away from the notch the rim is a convex ellipse: the ridge bulges outward.
  const size_t far = nearest > ridge.path.size() / 2 ? ridge.path.size() / 5 : 4 * ridge.path.size() / 5;
  EXPECT_LT(depth[far], 0.0);
}

TEST(AnteriorRidge, TemplatesRefuseAnUnknownOnValue) {
  const nlohmann::json bad = {{"format", "hepatica-landmark-template/1"},
                              {"id", "x"},
                              {"name", "x"},
                              {"landmarks", {{{"label", "1"}, {"name", "a"}, {"proposal", {{"objective", "notch"}, {"on", "rim"}}}}}}};
  try {
    landmarkTemplateFromJson(bad);
    FAIL() << "accepted on: rim";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ridge"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace hepatica
