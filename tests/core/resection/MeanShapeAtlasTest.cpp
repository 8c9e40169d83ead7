// Mean-shape atlas (resection/projection/MeanShapeAtlas.h) on generated
// shapes with known answers: the atlas of rotated and scaled copies of one
// shape is that shape up to similarity; of two ellipsoids with corresponding
// landmarks (rigid Procrustes) the ellipsoid of their mean semi-axes; its
// livers' annotations land on the atlas, curves go A -> atlas -> B; bad
// inputs are refused with their reason; the build can be cancelled.
#include <cmath>

#include <gtest/gtest.h>

#include "core/mapping/MappingTestMeshes.h"
#include "resection/projection/MeanShapeAtlas.h"

using namespace hepatica;

using test::axisExtremes;

namespace {

struct Similar {
  Eigen::Matrix3d R;
  double s;
  Eigen::Vector3d t;
  TriMesh operator()(const TriMesh& m) const {
    TriMesh out = m;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) out.V.row(i) = (s * R * m.V.row(i).transpose() + t).transpose();
    return out;
  }
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return s * R * p + t; }
};

/// Residual of `a` against `b` (same vertex order) after the best similarity: mean and max, mm.
std::pair<double, double> similarityResidual(const Matrix3Xr& a, const Matrix3Xr& b) {
  const Eigen::Matrix4d T = Eigen::umeyama(Eigen::Matrix3Xd(a.transpose()), Eigen::Matrix3Xd(b.transpose()), true);
  const Eigen::Matrix3Xd moved = (T.topLeftCorner<3, 3>() * a.transpose()).colwise() + T.topRightCorner<3, 1>();
  const Eigen::VectorXd d = (moved - b.transpose()).colwise().norm();
  return {d.mean(), d.maxCoeff()};
}

double centroidSize(const Matrix3Xr& X) {
  return std::sqrt((X.rowwise() - X.colwise().mean()).rowwise().squaredNorm().mean());
}

/// The liver-like shape and three similar copies of it (the first unmoved), mapped.
struct Copies {
  TriMesh shape = test::liverLike(12);
  std::vector<Similar> motions{
      {Eigen::Matrix3d::Identity(), 1.0, {0, 0, 0}},
      {Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix(), 1.3, {40, -20, 15}},
      {Eigen::AngleAxisd(-0.9, Eigen::Vector3d(1, 0.4, -0.2).normalized()).toRotationMatrix(), 0.8, {-30, 50, 0}},
      {Eigen::AngleAxisd(1.7, Eigen::Vector3d(0, 0.3, 1).normalized()).toRotationMatrix(), 1.1, {5, 5, -60}}};
  std::vector<MappedLiver> mapped;
  std::vector<AtlasInput> inputs;
  Copies() {
    for (const Similar& m : motions) mapped.push_back(mapLiver(m(shape)));
    // Copies keep the vertex order, so the same ids are the same anatomical points.
    for (size_t i = 0; i < mapped.size(); ++i) inputs.push_back({&mapped[i], axisExtremes(shape), "copy " + std::to_string(i)});
  }
};

} // namespace

TEST(MeanShapeAtlas, SimilarCopiesGiveTheShapeUpToSimilarity) {
  const Copies c;
  const MeanShapeAtlas atlas = buildMeanShapeAtlas(c.inputs, 0);
  ASSERT_EQ(atlas.usedCount(), 4);
  EXPECT_EQ(atlas.iterations, 2);
  EXPECT_EQ(atlas.atlas.mesh.vertexCount(), c.shape.vertexCount());
  EXPECT_EQ(atlas.landmarks, axisExtremes(c.shape));
  const auto [mean, max] = similarityResidual(atlas.atlas.mesh.V, c.shape.V);
  std::printf("atlas of 4 similar copies vs the shape after similarity: mean %.2e, max %.2e mm\n", mean, max);
  EXPECT_LT(max, 1e-3);
  // Its size is the copies' mean size (the template's is 1.0 of it).
  const double sizes = (1.0 + 1.3 + 0.8 + 1.1) / 4.0;
  EXPECT_NEAR(centroidSize(atlas.atlas.mesh.V) / centroidSize(c.shape.V), sizes, 1e-6);
  for (size_t i = 0; i < atlas.members.size(); ++i) {
    const AtlasMember& m = atlas.members[i];
    EXPECT_TRUE(m.used) << m.name << ": " << m.reason;
    EXPECT_LT(m.meanDistance, 1e-3) << m.name;
    EXPECT_NEAR(m.scale, sizes / c.motions[i].s, 1e-6) << m.name;
  }
  for (double change : atlas.meanChange) EXPECT_GE(change, 0.0);
}

TEST(MeanShapeAtlas, TwoEllipsoidsAverageToTheirMeanEllipsoid) {
  const TriMesh e1 = test::ellipsoid(12, 80, 60, 45), e2 = test::ellipsoid(12, 100, 50, 45);
  // Different vertex order on the second: the atlas must find the correspondence through the sphere.
  TriMesh e2r = e2;
  const Eigen::Index n = e2.V.rows();
  for (Eigen::Index i = 0; i < n; ++i) e2r.V.row(i) = e2.V.row(n - 1 - i);
  for (Eigen::Index f = 0; f < e2.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) e2r.F(f, k) = int(n - 1) - e2.F(f, k);
  const MappedLiver m1 = mapLiver(e1), m2 = mapLiver(e2r);
  AtlasOptions o;
  o.scaling = false; // rigid: the mean keeps the mean size, so the semi-axes average
  const MeanShapeAtlas atlas = buildMeanShapeAtlas({{&m1, axisExtremes(e1), "e1"}, {&m2, axisExtremes(e2r), "e2"}}, 0, o);
  ASSERT_EQ(atlas.usedCount(), 2);
  const Matrix3Xr& V = atlas.atlas.mesh.V;
  const Eigen::RowVector3d c = V.colwise().mean();
  const Eigen::RowVector3d half = 0.5 * (V.colwise().maxCoeff() - V.colwise().minCoeff());
  const Eigen::RowVector3d expected(90, 55, 45);
  double radial = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    radial += std::abs(((V.row(i) - c).array() / expected.array()).matrix().norm() - 1.0);
  radial /= double(V.rows());
  std::printf("mean of two ellipsoids: semi-axes %.2f %.2f %.2f mm (expected 90 55 45), mean |r - 1| %.4f\n", half[0],
              half[1], half[2], radial);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(half[a], expected[a], 1.0) << "axis " << a;
  EXPECT_LT(radial, 0.015); // the correspondence is conformal, not the linear stretch: 0.9 % measured; the first ellipsoid alone is off by more
  // Each ellipsoid is equally far from the mean (it lies halfway).
  EXPECT_NEAR(atlas.members[0].meanDistance, atlas.members[1].meanDistance, 1.0);
  EXPECT_GT(atlas.members[0].meanDistance, 2.0);
}

TEST(MeanShapeAtlas, AnnotationsLandOnTheAtlasAndCurvesGoThroughIt) {
  const Copies c;
  const MeanShapeAtlas atlas = buildMeanShapeAtlas(c.inputs, 0, AtlasOptions{1});
  const std::vector<int> known{17, 300, 777, 1200};
  std::vector<std::vector<Vec3>> annotations;
  for (const MappedLiver& m : c.mapped) {
    std::vector<Vec3> pts;
    for (int v : known) pts.push_back({m.mesh.V(v, 0), m.mesh.V(v, 1), m.mesh.V(v, 2)});
    annotations.push_back(pts);
  }
  annotations[2].clear(); // not annotated: no vote, a failure naming it
  const AnnotationTransfer t = annotationsOntoAtlas(atlas, annotations);
  ASSERT_EQ(t.failures.size(), 1u);
  EXPECT_NE(t.failures.front().find("copy 2"), std::string::npos);
  const std::vector<FusedPoint> fused = fuseTransfers(atlas.atlas.mesh, t);
  ASSERT_EQ(fused.size(), known.size());
  for (size_t k = 0; k < known.size(); ++k) {
    EXPECT_EQ(fused[k].vertex, known[k]);
    EXPECT_EQ(fused[k].votes, 3);
  }
  // A new copy (not in the atlas) and copy 3: points of one go through the atlas onto the other's same vertices.
  const Similar moved{Eigen::AngleAxisd(-2.2, Eigen::Vector3d(0.5, 0.5, 1).normalized()).toRotationMatrix(), 0.9, {9, 8, 7}};
  const MappedLiver fresh = mapLiver(moved(c.shape));
  const ProjectionRoute a = alignToAtlas(atlas, fresh, axisExtremes(c.shape));
  const ProjectionRoute b = alignToAtlas(atlas, c.mapped[3], axisExtremes(c.shape));
  Matrix3Xr pts(Eigen::Index(known.size()), 3);
  for (size_t k = 0; k < known.size(); ++k) pts.row(Eigen::Index(k)) = fresh.mesh.V.row(known[k]);
  const Matrix3Xr onB = throughAtlas(a, b, pts);
  for (size_t k = 0; k < known.size(); ++k)
    EXPECT_LT((onB.row(Eigen::Index(k)) - c.mapped[3].mesh.V.row(known[k])).norm(), 1e-3) << "point " << k;
}

TEST(MeanShapeAtlas, BadLiversAreRefusedWithTheirReason) {
  const Copies c;
  std::vector<AtlasInput> in = c.inputs;
  in[1].landmarks.pop_back();
  in[2].landmarks[0] = 1 << 20;
  in.push_back({nullptr, axisExtremes(c.shape), "missing"});
  const MeanShapeAtlas atlas = buildMeanShapeAtlas(in, 0, AtlasOptions{1});
  EXPECT_EQ(atlas.usedCount(), 2);
  EXPECT_NE(atlas.members[1].reason.find("5 landmarks, the template has 6"), std::string::npos) << atlas.members[1].reason;
  EXPECT_NE(atlas.members[2].reason.find("out of range"), std::string::npos) << atlas.members[2].reason;
  EXPECT_NE(atlas.members[4].reason.find("no mapped liver"), std::string::npos);
  EXPECT_TRUE(atlas.alignments[1].legs.empty());
  EXPECT_FALSE(atlas.alignments[3].legs.empty());
  EXPECT_THROW(buildMeanShapeAtlas(in, 9), std::invalid_argument);
  EXPECT_THROW(buildMeanShapeAtlas({in[0], in[1]}, 0), std::invalid_argument); // one usable liver only
  EXPECT_THROW(buildMeanShapeAtlas(in, 1), std::invalid_argument);            // a refused template
}

TEST(MeanShapeAtlas, CancellingStopsTheBuild) {
  const Copies c;
  Progress* self = nullptr;
  double reached = 0;
  Progress progress([&](double f, const std::string&) {
    reached = std::max(reached, f);
    if (f > 0.2 && self) self->cancel();
  });
  self = &progress;
  EXPECT_THROW(buildMeanShapeAtlas(c.inputs, 0, {}, progress), Cancelled);
  EXPECT_GT(reached, 0.2);
  EXPECT_LT(reached, 0.5); // stopped within the next alignment, long before the end
}

TEST(MeanShapeAtlas, TheMedoidIsTheMiddleShape) {
  const TriMesh a = test::ellipsoid(8, 60, 50, 40), b = test::ellipsoid(8, 70, 55, 42), d = test::ellipsoid(8, 80, 60, 44);
  std::vector<double> mean;
  Eigen::MatrixXd pairwise;
  EXPECT_EQ(shapeMedoid({&a, &d, &b}, &pairwise, &mean), 2u);
  EXPECT_NEAR(pairwise(0, 1), pairwise(1, 0), 1e-12);
  EXPECT_LT(mean[2], mean[0]);
  EXPECT_THROW(shapeMedoid({&a}), std::invalid_argument);
}
