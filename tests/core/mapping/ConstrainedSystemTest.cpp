// ConstrainedSystem with factor reuse: conjugate gradients preconditioned by
// the factor of earlier values must reach the direct solution, fall back to
// a fresh factorisation when they do not converge, and report a singular
// matrix as NaN instead of a wrong answer.
#include <algorithm>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "MappingTestMeshes.h"
#include "mapping/ConstrainedSystem.h"
#include "mapping/MappingGeometry.h"

using namespace hepatica;

namespace {

// A planar domain (the icosphere projected from its north pole, the north
// triangle removed) with the Beltrami system of a random coefficient.
struct Domain {
  Eigen::VectorXcd z;
  Faces faces;
  std::vector<int> fixed;
};

Domain planarDomain(int frequency) {
  const TriMesh sphere = test::icosphere(frequency);
  Eigen::Index north;
  sphere.V.col(2).maxCoeff(&north);
  // A face at the north vertex; its corners and the vertex itself are held.
  Eigen::Index face = 0;
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
    if ((sphere.F.row(f).array() == int(north)).any()) face = f;
  Domain d;
  d.z = projectFromNorth(sphere.V);
  d.faces.resize(sphere.F.rows() - 1, 3);
  for (Eigen::Index f = 0, k = 0; f < sphere.F.rows(); ++f)
    if (f != face) d.faces.row(k++) = sphere.F.row(f);
  // Every vertex around the north pole: the planar images of its faces are huge.
  for (Eigen::Index v = 0; v < sphere.V.rows(); ++v)
    if (sphere.V(v, 2) > 0.9) d.fixed.push_back(int(v));
  d.z[north] = 0.0; // never used (fixed), keeps the values finite
  return d;
}

Eigen::VectorXcd randomMu(Eigen::Index faces, double magnitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXcd mu(faces);
  for (Eigen::Index f = 0; f < faces; ++f) mu[f] = magnitude * std::polar(std::abs(u(rng)), 3.1416 * u(rng));
  return mu;
}

Eigen::MatrixXd fixedValues(const Domain& d, const std::vector<int>& sortedFixed) {
  Eigen::MatrixXd values(Eigen::Index(sortedFixed.size()), 2);
  for (size_t i = 0; i < sortedFixed.size(); ++i) values.row(Eigen::Index(i)) << d.z[sortedFixed[i]].real(), d.z[sortedFixed[i]].imag() * 1.3;
  return values;
}

// Relative residual of the free rows of A x = 0 (x fixed rows given), from
// the element matrices directly.
double relativeResidual(const Domain& d, const ElementMatrices& e, const Eigen::MatrixXd& x, const ConstrainedSystem& s) {
  std::vector<char> isFixed(size_t(d.z.size()), 0);
  for (int v : s.constrained()) isFixed[size_t(v)] = 1;
  Eigen::MatrixXd ax = Eigen::MatrixXd::Zero(x.rows(), x.cols()), coupling = ax;
  const int row[6] = {0, 1, 2, 1, 2, 2}, col[6] = {0, 1, 2, 0, 1, 0};
  for (Eigen::Index f = 0; f < d.faces.rows(); ++f)
    for (int k = 0; k < 6; ++k) {
      const int a = d.faces(f, row[k]), b = d.faces(f, col[k]);
      ax.row(a) += e(f, k) * x.row(b);
      if (a != b) ax.row(b) += e(f, k) * x.row(a);
      if (isFixed[size_t(b)]) coupling.row(a) += e(f, k) * x.row(b);
      if (a != b && isFixed[size_t(a)]) coupling.row(b) += e(f, k) * x.row(a);
    }
  double r = 0.0, b = 0.0;
  for (Eigen::Index v = 0; v < x.rows(); ++v)
    if (!isFixed[size_t(v)]) r += ax.row(v).squaredNorm(), b += coupling.row(v).squaredNorm();
  return std::sqrt(r / b);
}

} // namespace

// Per backend: the supernodal one preconditions with a simplicial copy of its factor.
class ConstrainedSystemReuseTest : public ::testing::TestWithParam<SparseBackend> {};

TEST_P(ConstrainedSystemReuseTest, ConjugateGradientsWithThePreviousFactorReachTheDirectSolution) {
  const Domain d = planarDomain(20);
  const ElementMatrices first = beltramiElements(d.z, d.faces, randomMu(d.faces.rows(), 0.3, 1));
  const ElementMatrices second = beltramiElements(d.z, d.faces, randomMu(d.faces.rows(), 0.3, 2));
  ConstrainedSystem reused(int(d.z.size()), d.faces, d.fixed, GetParam()), direct(int(d.z.size()), d.faces, d.fixed, GetParam());
  FactorReuse reuse;
  reuse.enabled = true;
  reuse.tolerance = 1e-10;
  reused.setFactorReuse(reuse);
  ASSERT_TRUE(reused.factorize(first));
  ASSERT_TRUE(reused.factorize(second)); // assembles only
  ASSERT_TRUE(direct.factorize(second));
  const Eigen::MatrixXd values = fixedValues(d, reused.constrained());
  const Eigen::MatrixXd x = reused.solve(values), reference = direct.solve(values);
  EXPECT_EQ(reused.stats().factorizations, 1);
  EXPECT_EQ(reused.stats().iterativeSolves, 1);
  EXPECT_GT(reused.stats().iterations, 1);
  EXPECT_LE(reused.stats().maxRelativeResidual, 1e-10);
  EXPECT_LE(relativeResidual(d, second, x, reused), 1e-10);
  EXPECT_GT(relativeResidual(d, first, x, reused), 1e-6) << "the two matrices must differ for the test to mean anything";
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Backends, ConstrainedSystemReuseTest,
                         ::testing::Values(SparseBackend::CholmodSimplicial, SparseBackend::CholmodSupernodal,
                                           SparseBackend::EigenLDLT),
                         [](const auto& info) {
                           std::string name = toString(info.param); // gtest names: letters and digits only
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

TEST(ConstrainedSystemTest, FallsBackToAFreshFactorisationWhenConjugateGradientsDoNotConverge) {
  const Domain d = planarDomain(12);
  const ElementMatrices first = beltramiElements(d.z, d.faces, Eigen::VectorXcd::Zero(d.faces.rows()));
  const ElementMatrices second = beltramiElements(d.z, d.faces, randomMu(d.faces.rows(), 0.95, 3));
  ConstrainedSystem reused(int(d.z.size()), d.faces, d.fixed), direct(int(d.z.size()), d.faces, d.fixed);
  FactorReuse reuse;
  reuse.enabled = true;
  reuse.maxIterations = 2; // far too few for |mu| up to 0.95
  reused.setFactorReuse(reuse);
  ASSERT_TRUE(reused.factorize(first));
  ASSERT_TRUE(reused.factorize(second));
  ASSERT_TRUE(direct.factorize(second));
  const Eigen::MatrixXd values = fixedValues(d, reused.constrained());
  const Eigen::MatrixXd x = reused.solve(values), reference = direct.solve(values);
  EXPECT_EQ(reused.stats().factorizations, 2);
  EXPECT_EQ(reused.stats().iterativeSolves, 0);
  EXPECT_EQ(reused.stats().directSolves, 1);
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-12);
  // The new factor serves the next solve with the same values directly.
  const Eigen::MatrixXd again = reused.solve(values);
  EXPECT_EQ(reused.stats().factorizations, 2);
  EXPECT_EQ(reused.stats().directSolves, 2);
  EXPECT_EQ(again, x);
}

TEST(ConstrainedSystemTest, ReusedSystemThatIsSingularGivesNaN) {
  const Domain d = planarDomain(8);
  ConstrainedSystem s(int(d.z.size()), d.faces, d.fixed);
  FactorReuse reuse;
  reuse.enabled = true;
  s.setFactorReuse(reuse);
  ASSERT_TRUE(s.factorize(cotangentElements(d.z, d.faces)));
  const ElementMatrices singular = ElementMatrices::Zero(d.faces.rows(), 6);
  EXPECT_TRUE(s.factorize(singular)); // not known yet
  const Eigen::MatrixXd x = s.solve(fixedValues(d, s.constrained()));
  EXPECT_FALSE(x.allFinite());
  EXPECT_EQ(s.stats().factorizations, 2); // the failed fresh one included
}

TEST(ConstrainedSystemTest, WithoutReuseEveryFactorizeFactorises) {
  const Domain d = planarDomain(8);
  ConstrainedSystem s(int(d.z.size()), d.faces, d.fixed);
  ASSERT_TRUE(s.factorize(cotangentElements(d.z, d.faces)));
  ASSERT_TRUE(s.factorize(beltramiElements(d.z, d.faces, randomMu(d.faces.rows(), 0.5, 4))));
  s.solve(fixedValues(d, s.constrained()));
  EXPECT_EQ(s.stats().factorizations, 2);
  EXPECT_EQ(s.stats().iterativeSolves, 0);
  EXPECT_EQ(s.stats().directSolves, 1);
}

// KeepAllVertices keeps the constrained vertices as identity rows: the same
// solution as the system that eliminates them, for each of two constrained
// sets in turn on one object (the conformal map's harmonic solve, then its
// pole fix), without a second analysis.
TEST(ConstrainedSystemTest, KeepAllVerticesSolvesAsTheEliminatingSystemForEachConstrainedSet) {
  const Domain d = planarDomain(8);
  const ElementMatrices e = beltramiElements(d.z, d.faces, randomMu(d.faces.rows(), 0.5, 7));
  std::vector<int> south;
  for (int v = 0; v < int(d.z.size()); ++v)
    if (std::abs(d.z[v]) < 0.3) south.push_back(v);
  ASSERT_GT(south.size(), 20u);
  ConstrainedSystem shared(int(d.z.size()), d.faces, d.fixed, ConstrainedSystem::KeepAllVertices{});
  for (const std::vector<int>& fixed : {d.fixed, south}) {
    shared.setConstrained(fixed);
    ConstrainedSystem alone(int(d.z.size()), d.faces, fixed);
    ASSERT_EQ(shared.constrained(), alone.constrained());
    EXPECT_EQ(shared.freeCount(), alone.freeCount());
    ASSERT_TRUE(shared.factorize(e));
    ASSERT_TRUE(alone.factorize(e));
    const Eigen::MatrixXd values = fixedValues(d, alone.constrained());
    const Eigen::MatrixXd a = shared.solve(values), b = alone.solve(values);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * b.cwiseAbs().maxCoeff());
    EXPECT_LT(relativeResidual(d, e, a, shared), 1e-10);
  }
  EXPECT_EQ(shared.stats().factorizations, 2);
  ConstrainedSystem eliminating(int(d.z.size()), d.faces, d.fixed);
  EXPECT_THROW(eliminating.setConstrained(south), std::logic_error);
}
