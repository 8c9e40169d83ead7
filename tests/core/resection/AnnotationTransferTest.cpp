// Landmarks learned from annotated livers (resection/projection/AnnotationTransfer.h):
// points annotated on rigid copies of a liver-like surface land where they
// belong on the new liver, a wrong annotation is outvoted, and the leave-out
// choice of the annotated livers is honoured.
#include <cmath>

#include <gtest/gtest.h>

#include "core/mapping/MappingTestMeshes.h"
#include "resection/projection/AnnotationTransfer.h"
#include "scene/VectorMath.h"

using namespace hepatica;

using test::axisExtremes;

namespace {

struct Moved {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Vec3 operator()(const Vec3& p) const {
    const Eigen::Vector3d q = R * Eigen::Vector3d(p[0], p[1], p[2]) + t;
    return {q[0], q[1], q[2]};
  }
  TriMesh operator()(const TriMesh& m) const {
    TriMesh out = m;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) out.V.row(i) = (R * m.V.row(i).transpose() + t).transpose();
    return out;
  }
};

Vec3 vertex(const TriMesh& m, int i) { return {m.V(i, 0), m.V(i, 1), m.V(i, 2)}; }

/// A new liver and three annotated rigid copies of it whose annotations are
/// the copies' images of known vertices of the new liver.
struct Atlas {
  TriMesh shape = test::ellipsoid(12, 80, 60, 45);
  MappedLiver liver;
  std::vector<MappedLiver> copies;
  std::vector<Moved> motions{{Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix(), {40, -25, 10}},
                             {Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, -0.4, 0.5).normalized()).toRotationMatrix(), {-15, 60, 5}},
                             {Eigen::AngleAxisd(2.0, Eigen::Vector3d(0, 0.2, 1).normalized()).toRotationMatrix(), {0, 0, -30}}};
  std::vector<int> known{17, 300, 777, 1200};
  std::vector<AnnotatedLiver> entries;
  Atlas() {
    liver = mapLiver(shape);
    for (const Moved& m : motions) copies.push_back(mapLiver(m(shape)));
    for (size_t i = 0; i < copies.size(); ++i) {
      std::vector<Vec3> pts;
      for (int v : known) pts.push_back(motions[i](vertex(shape, v)));
      entries.push_back({&copies[i], axisExtremes(shape), pts, "copy " + std::to_string(i)});
    }
  }
};

} // namespace

TEST(AnnotationTransfer, GeometricMedianIsRobustToAnOutlier) {
  const Vec3 m = geometricMedian({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}});
  EXPECT_LT(distance(m, {0, 0, 0}), 1e-6);
  // Three votes at one place and one 30 mm away: the median stays with the three (the mean would move 7.5 mm).
  const Vec3 r = geometricMedian({{5, 5, 5}, {5, 5, 5}, {5, 5, 5}, {35, 5, 5}});
  EXPECT_LT(distance(r, {5, 5, 5}), 1e-3);
  EXPECT_THROW(geometricMedian({}), std::invalid_argument);
}

TEST(AnnotationTransfer, AnnotationsOfRigidCopiesLandOnTheKnownVertices) {
  const Atlas a;
  const AnnotationTransfer t = transferAnnotations(a.liver, axisExtremes(a.shape), a.entries);
  ASSERT_EQ(t.perAtlas.size(), 3u);
  EXPECT_TRUE(t.failures.empty());
  const std::vector<FusedPoint> fused = fuseTransfers(a.shape, t);
  ASSERT_EQ(fused.size(), a.known.size());
  for (size_t k = 0; k < fused.size(); ++k) {
    const double d = distance(fused[k].position, vertex(a.shape, a.known[k]));
    std::printf("annotation %zu: %.4f mm from its vertex, spread %.4f mm\n", k, d, fused[k].spread);
    EXPECT_LT(d, 0.5);
    EXPECT_EQ(fused[k].vertex, a.known[k]);
    EXPECT_EQ(fused[k].votes, 3);
    EXPECT_LT(fused[k].spread, 0.5);
  }
}

TEST(AnnotationTransfer, AWrongAnnotationIsOutvotedAndTheLeaveOutIsHonoured) {
  Atlas a;
  // A fourth copy annotated at the wrong place: each point moved to another vertex, ~40+ mm away.
  const Moved m{Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(), {5, 5, 5}};
  MappedLiver wrong = mapLiver(m(a.shape));
  std::vector<Vec3> pts;
  for (int v : a.known) pts.push_back(m(vertex(a.shape, (v + 600) % int(a.shape.V.rows()))));
  std::vector<AnnotatedLiver> entries = a.entries;
  entries.push_back({&wrong, axisExtremes(a.shape), pts, "wrong"});
  const AnnotationTransfer t = transferAnnotations(a.liver, axisExtremes(a.shape), entries);
  const std::vector<FusedPoint> all = fuseTransfers(a.shape, t);
  const std::vector<FusedPoint> onlyWrong = fuseTransfers(a.shape, t, {3});
  for (size_t k = 0; k < all.size(); ++k) {
    const Vec3 truth = vertex(a.shape, a.known[k]);
    ASSERT_GT(distance(onlyWrong[k].position, truth), 20.0) << "the wrong annotation must be far for the test to mean anything";
    EXPECT_LT(distance(all[k].position, truth), 1.0);
    EXPECT_EQ(all[k].votes, 4);
    EXPECT_EQ(onlyWrong[k].votes, 1);
  }
  EXPECT_THROW(fuseTransfers(a.shape, t, {7}), std::invalid_argument);
}

TEST(AnnotationTransfer, RefusesMismatchedAtlasEntries) {
  const Atlas a;
  std::vector<AnnotatedLiver> fewer = a.entries;
  fewer[1].alignmentLandmarks.pop_back();
  EXPECT_THROW(transferAnnotations(a.liver, axisExtremes(a.shape), fewer), std::invalid_argument);
  std::vector<AnnotatedLiver> points = a.entries;
  points[2].points.pop_back();
  EXPECT_THROW(transferAnnotations(a.liver, axisExtremes(a.shape), points), std::invalid_argument);
  std::vector<AnnotatedLiver> none = a.entries;
  none[0].liver = nullptr;
  EXPECT_THROW(transferAnnotations(a.liver, axisExtremes(a.shape), none), std::invalid_argument);
  AnnotationTransfer failed;
  failed.perAtlas.resize(2); // both alignments failed
  EXPECT_THROW(fuseTransfers(a.shape, failed), std::invalid_argument);
}
