// The notch-anchored ligament (NotchAnchoredCurve.h) on a generated shape with
// a known answer: an ellipsoid whose anterior rim has two notches of known
// place and depth, and a curve that must end in the one near its end.
#include <cmath>
#include <memory>
#include <string>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/resection/GroovedEllipsoid.h"
#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "mesh/SurfaceLocator.h"
#include "resection/projection/CurveFeatureRefinement.h"
#include "resection/projection/CurveLikelihood.h"
#include "resection/projection/CurveProjection.h"
#include "resection/projection/NotchAnchoredCurve.h"
#include "scene/VectorMath.h"

namespace hepatica {
namespace {

using test::ellipsoid;
using test::kA;
using test::kB;
using test::kC;
using test::normalAt;

struct Notched {
  TriMesh mesh;
  std::vector<Vec3> rim; // the anterior half of the equator z = 0, deformed with the surface
};

/// How far a point of the ellipsoid is pushed in: notches of 8 mm at x = 0 and 12 mm at x = -60 on the anterior rim.
Eigen::RowVector3d notched(const Eigen::RowVector3d& p) {
  const double d1 = (p - Eigen::RowVector3d(0, -kB, 0)).norm();
  const double d2 = (p - Eigen::RowVector3d(-60, -kB * std::sqrt(1 - 0.36), 0)).norm();
  const double depth = 8 * std::exp(-0.5 * std::pow(d1 / 6, 2)) + 12 * std::exp(-0.5 * std::pow(d2 / 6, 2));
  return p - depth * normalAt(p);
}

const Notched& notchedEllipsoid() {
  static const Notched n = [] {
    Notched n{ellipsoid(40, kA, kB, kC), {}};
    for (Eigen::Index i = 0; i < n.mesh.V.rows(); ++i) n.mesh.V.row(i) = notched(n.mesh.V.row(i));
    for (double t = M_PI + 0.2; t <= 2 * M_PI - 0.2; t += 0.01) {
      const Eigen::RowVector3d q = notched(Eigen::RowVector3d(kA * std::cos(t), kB * std::sin(t), 0));
      n.rim.push_back({q[0], q[1], q[2]});
    }
    return n;
  }();
  return n;
}

/// A "ligament" over the anterior face from above down to the rim, 15 mm to the side of the notch at x = 0.
std::vector<Vec3> sideLigament() {
  std::vector<Vec3> ligament;
  for (double t = 0.9; t >= 0.0; t -= 0.01) {
    const Eigen::RowVector3d q = notched(Eigen::RowVector3d(15, -kB * std::sqrt(1 - 0.0225) * std::cos(t),
                                                            kC * std::sqrt(1 - 0.0225) * std::sin(t)));
    ligament.push_back({q[0], q[1], q[2]});
  }
  return ligament;
}

TEST(NotchAnchor, TheNotchNearTheCurvesEndIsFoundOnTheRidgeNotTheDeeperOneFarAway) {
  const Notched& n = notchedEllipsoid();
  const Vec3 bottom{0, -kB + 8, 0}; // the notch's bottom
  const NotchAnchor near = notchOnRidge(n.mesh, n.rim, {12, -kB, 0}); // a projected end 12 mm off along the rim
  EXPECT_LT(distance(near.position, bottom), 3.0);
  EXPECT_GT(near.indentation, 3.0);
  EXPECT_GT(near.candidates, 5);
  NotchAnchorOptions wide;
  wide.searchRadius = 200;
  const NotchAnchor deeper = notchOnRidge(n.mesh, n.rim, {12, -kB, 0}, wide); // the deeper notch wins when in reach
  const Eigen::RowVector3d far = notched(Eigen::RowVector3d(-60, -kB * std::sqrt(1 - 0.36), 0));
  EXPECT_LT(distance(deeper.position, {far[0], far[1], far[2]}), 3.0);
  EXPECT_GT(deeper.indentation, near.indentation);
  EXPECT_THROW(notchOnRidge(n.mesh, n.rim, {0, kB, 0}), std::invalid_argument); // no rim point within 30 mm
  EXPECT_THROW(notchOnRidge(n.mesh, {n.rim.front()}, bottom), std::invalid_argument);
  wide.window = 0;
  EXPECT_THROW(notchOnRidge(n.mesh, n.rim, bottom, wide), std::invalid_argument);
}

TEST(NotchAnchor, AnAnchoredCurveEndsOnTheAnchorAndTheRefinementKeepsIt) {
  const Notched& n = notchedEllipsoid();
  // A "ligament" over the anterior face from above down to the rim, projected 15 mm to the side of the notch.
  const std::vector<Vec3> ligament = sideLigament();
  const NotchAnchor notch = notchOnRidge(n.mesh, n.rim, ligament.back());
  const std::vector<Vec3> moved = anchoredCurve(n.mesh, ligament, 1, notch.position);
  ASSERT_EQ(moved.size(), ligament.size());
  EXPECT_EQ(distance(moved.back(), notch.position), 0.0);
  const SurfaceLocator surface(toPolyData(n.mesh));
  for (const Vec3& q : moved) EXPECT_LT(surface.closest(q).distance, 1e-6);
  EXPECT_LT(std::abs(moved.front()[0] - 0.0), 6.0) << "the whole curve moved with its end, about 15 mm";
  // Faded: the end goes onto the anchor, the other end stays where the projection put it.
  const std::vector<Vec3> faded = anchoredCurve(n.mesh, ligament, 1, notch.position, true);
  EXPECT_EQ(distance(faded.back(), notch.position), 0.0);
  EXPECT_LT(distance(faded.front(), ligament.front()), 1.0);
  EXPECT_GT(distance(faded[faded.size() / 2], ligament[ligament.size() / 2]), 3.0) << "the middle moved about half";
  for (const Vec3& q : faded) EXPECT_LT(surface.closest(q).distance, 1e-6);
  // A likelihood that prefers the far side: the free end may go there, the anchored one stays on the notch.
  Eigen::VectorXd p(n.mesh.vertexCount());
  for (int v = 0; v < n.mesh.vertexCount(); ++v) p[v] = n.mesh.V(v, 0) > 10 ? 0.9 : 0.1;
  CurveRefinementOptions o;
  o.anchoredEnd = 1;
  const CurveRefinement r = refineCurve(n.mesh, p, moved, o);
  EXPECT_LT(distance(r.curve.back(), notch.position), 1e-9);
  EXPECT_GT(r.endShift[0], 1.0) << "the free end moved to the likelier side";
  o.anchoredEnd = -1;
  EXPECT_GT(distance(refineCurve(n.mesh, p, moved, o).curve.back(), notch.position), 1.0) << "unanchored, it moves";
  o.anchoredEnd = 3;
  EXPECT_THROW(refineCurve(n.mesh, p, moved, o), std::invalid_argument);
  EXPECT_THROW(anchoredCurve(n.mesh, {}, 1, notch.position), std::invalid_argument);
  EXPECT_THROW(anchoredCurve(n.mesh, ligament, 2, notch.position), std::invalid_argument);
}

TEST(NotchAnchor, ACurveAnchoredAtBothEndsRunsBetweenTheAnchorsAndTheRefinementKeepsBoth) {
  const Notched& n = notchedEllipsoid();
  // The same ligament 15 mm to the side of the notch; its upper end to be anchored 10 mm to the other side.
  const std::vector<Vec3> ligament = sideLigament();
  const NotchAnchor notch = notchOnRidge(n.mesh, n.rim, ligament.back());
  const SurfaceLocator surface(toPolyData(n.mesh));
  const Vec3 aside = add(ligament.front(), {-25, 0, 0});
  Eigen::Index v = 0; // a vertex, as the anchors are (the path runs along edges)
  (n.mesh.V.rowwise() - Eigen::RowVector3d(aside[0], aside[1], aside[2])).rowwise().squaredNorm().minCoeff(&v);
  const Vec3 top = vertexPosition(n.mesh, int(v));
  const std::vector<Vec3> moved = bothEndsAnchoredCurve(n.mesh, ligament, top, notch.position);
  ASSERT_EQ(moved.size(), ligament.size());
  EXPECT_EQ(distance(moved.front(), top), 0.0);
  EXPECT_EQ(distance(moved.back(), notch.position), 0.0);
  for (const Vec3& q : moved) EXPECT_LT(surface.closest(q).distance, 1e-6);
  // Halfway the displacement is the mean of the two ends' (-25 and about -15 along x).
  EXPECT_NEAR(moved[moved.size() / 2][0] - ligament[ligament.size() / 2][0], -20.0, 4.0);
  // A likelihood that pulls to one side: with both ends anchored neither end moves; with one, the other does.
  Eigen::VectorXd p(n.mesh.vertexCount());
  for (int v = 0; v < n.mesh.vertexCount(); ++v) p[v] = n.mesh.V(v, 0) > 0 ? 0.9 : 0.1;
  CurveRefinementOptions o;
  o.anchoredEnd = 2;
  const CurveRefinement both = refineCurve(n.mesh, p, moved, o);
  EXPECT_LT(distance(both.curve.front(), top), 1e-9);
  EXPECT_LT(distance(both.curve.back(), notch.position), 1e-9);
  o.anchoredEnd = 1;
  EXPECT_GT(refineCurve(n.mesh, p, moved, o).endShift[0], 1.0) << "with the lower end only, the upper end moves";
  EXPECT_THROW(bothEndsAnchoredCurve(n.mesh, {ligament.front()}, top, notch.position), std::invalid_argument);
}

TEST(NotchAnchor, TheProposedLigamentEndsAreTheTemplatesOwnProposals) {
  // The CLI and the module propose the two ends alone; the tsmcn bench measured the full templates' proposals.
  const Notched& n = notchedEllipsoid();
  const LigamentEnds ends = proposedLigamentEnds(n.mesh);
  const auto shape = proposeLandmarks(toPolyData(n.mesh), *builtInLandmarkTemplate("shape-model-11"));
  const auto hepatectomy = proposeLandmarks(toPolyData(n.mesh), *builtInLandmarkTemplate("hepatectomy-11"));
  ASSERT_TRUE(shape.at(2).valid() && hepatectomy.at(0).valid());
  EXPECT_EQ(distance(ends.notch, vertexPosition(n.mesh, shape.at(2).vertex)), 0.0);
  EXPECT_EQ(distance(ends.superior, vertexPosition(n.mesh, hepatectomy.at(0).vertex)), 0.0);
}

/// A curve with no shape of its own (a meridian x = g of a smooth ellipsoid's anterior face), ending at `anchor`.
std::vector<Vec3> meridian(double g, Vec3& anchor) {
  std::vector<Vec3> c;
  const double s = std::sqrt(1 - (g / kA) * (g / kA));
  for (double t = 0.9; t >= 0.0; t -= 0.01) c.push_back({g, -kB * s * std::cos(t), kC * s * std::sin(t)});
  anchor = c.back();
  return c;
}

TEST(CurveLikelihood, ChannelsRelativeToAnAnchorFindACurveThatOnlyTheAnchorPlaces) {
  const TriMesh mesh = ellipsoid(25, kA, kB, kC);
  const ShapeFeatures plain = curveFeatures(mesh);
  std::vector<std::vector<Vec3>> curves;
  std::vector<std::shared_ptr<const ShapeFeatures>> plainF, anchoredF;
  std::vector<AnnotatedCurve> withoutAnchor, withAnchor;
  for (double g : {-40.0, -15.0, 20.0, 45.0, 0.0}) { // the last one is the test liver
    Vec3 anchor;
    curves.push_back(meridian(g, anchor));
    plainF.push_back(std::make_shared<const ShapeFeatures>(plain));
    anchoredF.push_back(std::make_shared<const ShapeFeatures>(withAnchorChannels(plain, mesh, anchor)));
  }
  for (size_t k = 0; k + 1 < curves.size(); ++k) {
    withoutAnchor.push_back({"m" + std::to_string(k), &mesh, plainF[k], curves[k]});
    withAnchor.push_back({"m" + std::to_string(k), &mesh, anchoredF[k], curves[k]});
  }
  const std::vector<int> labels = curveLabels(mesh, curves.back(), CurveTrainingOptions{});
  const double plainAuc = rocAuc(trainCurveLikelihood("m", withoutAnchor).probability(*plainF.back()), labels);
  const double anchoredAuc = rocAuc(trainCurveLikelihood("m", withAnchor).probability(*anchoredF.back()), labels);
  EXPECT_GT(anchoredAuc, 0.9);
  EXPECT_GT(anchoredAuc, plainAuc + 0.1) << "the same surface everywhere: only the anchor says where the curve is";
  const ShapeFeatures& f = *anchoredF.back();
  ASSERT_EQ(f.names.size(), plain.names.size() + 7);
  EXPECT_EQ(f.names.back(), "anchor:distance");
  Eigen::Index nearest = 0;
  (mesh.V.rowwise() - Eigen::RowVector3d(curves.back().back()[0], curves.back().back()[1], curves.back().back()[2]))
      .rowwise().squaredNorm().minCoeff(&nearest);
  const Eigen::Index last = f.values.cols() - 1; // anchor:distance is least at the vertex nearest the anchor
  EXPECT_EQ(f.values(nearest, last), f.values.col(last).minCoeff());
  TriMesh other = ellipsoid(10, kA, kB, kC);
  EXPECT_THROW(withAnchorChannels(plain, other, {0, 0, 0}), std::invalid_argument);
}

} // namespace
} // namespace hepatica
