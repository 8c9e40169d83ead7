// TwoWayCholesky (two halves on two threads, dense separator) must solve
// like one factorisation, decline graphs it cannot split, report a matrix
// that is not positive definite, and leave the conformal map unchanged.
#include <thread>

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "MappingTestMeshes.h"
#include "mapping/ConstrainedSystem.h"
#include "mapping/MappingGeometry.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/TwoWayCholesky.h"

using namespace hepatica;
using SpMat = TwoWayCholesky::SpMat;

namespace {

// Lower triangle of the cotangent Laplacian of `mesh` with one face's
// corners removed (SPD), vertices `offset` onwards in a matrix of size n.
void addLaplacian(const TriMesh& mesh, int offset, std::vector<Eigen::Triplet<double>>& t, std::vector<int>& index) {
  const ElementMatrices e = cotangentElements(mesh.V, mesh.F);
  const int row[6] = {0, 1, 2, 1, 2, 2}, col[6] = {0, 1, 2, 0, 1, 0};
  const int first = int(index.size());
  for (int v = 0; v < mesh.vertexCount(); ++v)
    index.push_back(v == mesh.F(0, 0) || v == mesh.F(0, 1) || v == mesh.F(0, 2) ? -1 : offset++);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 6; ++k) {
      int a = index[size_t(first + mesh.F(f, row[k]))], b = index[size_t(first + mesh.F(f, col[k]))];
      if (a < 0 || b < 0) continue;
      if (a < b) std::swap(a, b);
      t.emplace_back(a, b, e(f, k));
    }
}

SpMat laplacian(const std::vector<TriMesh>& meshes) {
  std::vector<Eigen::Triplet<double>> t;
  std::vector<int> index;
  int n = 0;
  for (const TriMesh& m : meshes) {
    addLaplacian(m, n, t, index);
    n += m.vertexCount() - 3;
  }
  SpMat a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

Eigen::MatrixXd rightHandSide(Eigen::Index n) {
  Eigen::MatrixXd b(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) b.row(i) << std::sin(0.37 * double(i)), std::cos(0.11 * double(i)) + 0.5;
  return b;
}

} // namespace

TEST(TwoWayCholeskyTest, SolvesLikeOneFactorisation) {
  const SpMat a = laplacian({test::liverLike(20)}); // 4,002 vertices
  TwoWayCholesky split;
  ASSERT_TRUE(split.analyze(a));
  const int n = int(a.rows());
  EXPECT_GE(std::min(split.halfSize(0), split.halfSize(1)), n / 5);
  EXPECT_EQ(split.halfSize(0) + split.halfSize(1) + split.separatorSize(), n);
  EXPECT_LT(split.separatorSize(), n / 20); // a ring of ~sqrt(n) vertices
  ASSERT_TRUE(split.factorize(a));
  const Eigen::MatrixXd b = rightHandSide(n);
  const Eigen::MatrixXd x = split.solve(b);
  const Eigen::MatrixXd residual = a.selfadjointView<Eigen::Lower>() * x - b;
  EXPECT_LT(residual.norm() / b.norm(), 1e-10);
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> direct(a);
  const Eigen::MatrixXd expected = direct.solve(b);
  EXPECT_LT((x - expected).norm() / expected.norm(), 1e-9);
  // Analysing again (same pattern) starts over cleanly.
  ASSERT_TRUE(split.analyze(a));
  ASSERT_TRUE(split.factorize(a));
  EXPECT_LT((split.solve(b) - expected).norm() / expected.norm(), 1e-9);
  // New values on the same pattern: refactorise and solve again.
  SpMat scaled = 2.5 * a;
  ASSERT_TRUE(split.factorize(scaled));
  EXPECT_LT((split.solve(b) - expected / 2.5).norm() / expected.norm(), 1e-9);
}

// Halves above 15k unknowns are factorised supernodal (LL^T): the other
// way of reading the separator's block out of the factor.
TEST(TwoWayCholeskyTest, SupernodalHalvesSolveLikeOneFactorisation) {
  const SpMat a = laplacian({test::liverLike(56)}); // 31,362 vertices
  TwoWayCholesky split;
  ASSERT_TRUE(split.analyze(a));
  ASSERT_GT(std::min(split.halfSize(0), split.halfSize(1)), 15000);
  ASSERT_TRUE(split.factorize(a));
  const Eigen::MatrixXd b = rightHandSide(a.rows());
  const Eigen::MatrixXd x = split.solve(b);
  EXPECT_LT((a.selfadjointView<Eigen::Lower>() * x - b).norm() / b.norm(), 1e-10);
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> direct(a);
  const Eigen::MatrixXd expected = direct.solve(b);
  EXPECT_LT((x - expected).norm() / expected.norm(), 1e-9);
}

TEST(TwoWayCholeskyTest, IsDeterministic) {
  const SpMat a = laplacian({test::liverLike(18)});
  const Eigen::MatrixXd b = rightHandSide(a.rows());
  Eigen::MatrixXd first;
  for (int run = 0; run < 3; ++run) {
    TwoWayCholesky split;
    ASSERT_TRUE(split.analyze(a));
    ASSERT_TRUE(split.factorize(a));
    const Eigen::MatrixXd x = split.solve(b);
    if (run == 0) first = x;
    else EXPECT_EQ((x - first).cwiseAbs().maxCoeff(), 0.0);
  }
}

// A single-threaded OpenBLAS corrupts concurrent factorisations: there the
// halves run one after the other, elsewhere on two threads; both run either way.
TEST(TwoWayCholeskyTest, InParallelRunsBothHalvesConcurrentlyOnlyWhereTheBlasAllows) {
  using Parallel = int (*)();
  const auto parallel = reinterpret_cast<Parallel>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
  EXPECT_EQ(blasAllowsConcurrentCalls(), parallel == nullptr || parallel() != 0);
  std::thread::id first, second;
  inParallel([&] { first = std::this_thread::get_id(); }, [&] { second = std::this_thread::get_id(); });
  EXPECT_EQ(first, std::this_thread::get_id());
  EXPECT_EQ(second != first, blasAllowsConcurrentCalls());
}

TEST(TwoWayCholeskyTest, DeclinesWhatItCannotSplit) {
  TwoWayCholesky split;
  EXPECT_FALSE(split.analyze(laplacian({test::icosphere(5)}))) << "too small";
  // Two disconnected spheres: no level set separates them.
  EXPECT_FALSE(split.analyze(laplacian({test::liverLike(14), test::liverLike(14)})));
  EXPECT_THROW(split.factorize(laplacian({test::liverLike(14)})), std::logic_error);
}

TEST(TwoWayCholeskyTest, ReportsAMatrixThatIsNotPositiveDefinite) {
  const SpMat a = laplacian({test::liverLike(16)});
  TwoWayCholesky split;
  ASSERT_TRUE(split.analyze(a));
  SpMat negative = -1.0 * a;
  EXPECT_FALSE(split.factorize(negative));
  // Indefinite inside a half only: one negative pivot in each half's LDL^T.
  SpMat indefinite = a;
  for (int v : {5, int(a.rows()) - 5}) indefinite.coeffRef(v, v) = -1.0;
  EXPECT_FALSE(split.factorize(indefinite));
  EXPECT_TRUE(split.factorize(a)); // and recovers with good values
}

// At 20k+ unknowns both systems of the conformal map take the split; the
// map equals the one-factorisation map to rounding (amplified by the
// Laplacian's conditioning: 1.5e-9 with OpenBLAS, below 1e-9 with ATLAS,
// for edges of ~0.02 on the unit sphere).
TEST(TwoWayCholeskyTest, ConformalMapEqualsTheOneFactorisationMap) {
  const TriMesh mesh = test::liverLike(48); // 23,042 vertices: the pole fix has 20.7k unknowns
  SphericalConformalOptions split, single;
  split.backend = SparseBackend::CholmodTwoThreads;
  single.backend = SparseBackend::CholmodSupernodal;
  const SphericalConformalResult a = sphericalConformalMap(mesh, split), b = sphericalConformalMap(mesh, single);
  ASSERT_EQ(a.poleFixFixedVertices, b.poleFixFixedVertices);
  EXPECT_EQ(a.flippedTriangles, 0);
  EXPECT_LT((a.sphere - b.sphere).rowwise().norm().maxCoeff(), 1e-8);
}

TEST(TwoWayCholeskyTest, ConstrainedSystemUsesItFrom20kUnknowns) {
  const TriMesh mesh = test::liverLike(46);
  const std::vector<int> pinned{mesh.F(0, 0), mesh.F(0, 1), mesh.F(0, 2)};
  ConstrainedSystem split(mesh.vertexCount(), mesh.F, pinned, SparseBackend::CholmodTwoThreads);
  ConstrainedSystem single(mesh.vertexCount(), mesh.F, pinned, SparseBackend::CholmodSupernodal);
  const ElementMatrices e = cotangentElements(mesh.V, mesh.F);
  ASSERT_TRUE(split.factorize(e));
  ASSERT_TRUE(single.factorize(e));
  EXPECT_EQ(split.backend(), SparseBackend::CholmodTwoThreads);
  Eigen::MatrixXd values(3, 2);
  values << 0, 0, 1, 0, 0.5, 0.8;
  const Eigen::MatrixXd x = split.solve(values), y = single.solve(values);
  EXPECT_LT((x - y).norm() / y.norm(), 1e-9);
  // A small system falls back to one factorisation.
  const TriMesh small = test::liverLike(20);
  ConstrainedSystem fallback(small.vertexCount(), small.F, {small.F(0, 0), small.F(0, 1), small.F(0, 2)},
                             SparseBackend::CholmodTwoThreads);
  ASSERT_TRUE(fallback.factorize(cotangentElements(small.V, small.F)));
  EXPECT_EQ(fallback.backend(), SparseBackend::Auto);
}
