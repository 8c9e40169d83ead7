// Beltrami relaxation (FLASH after the landmark flow): a bijective but
// distorted planar map with its boundary held becomes less distorted,
// stays bijective and keeps the held vertices.
#include <gtest/gtest.h>

#include "mapping/BeltramiRelaxation.h"

using namespace hepatica;

namespace {

struct Grid {
  Eigen::VectorXcd z;
  Faces F;
  std::vector<int> boundary;
};

Grid grid(int n) {
  Grid g;
  g.z.resize((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      g.z[j * (n + 1) + i] = Complex(double(i) / n, double(j) / n);
      if (i == 0 || j == 0 || i == n || j == n) g.boundary.push_back(j * (n + 1) + i);
    }
  g.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      g.F.row(f++) << a, b, d;
      g.F.row(f++) << a, d, c;
    }
  return g;
}

std::vector<int> folded(const Eigen::VectorXcd& domain, const Faces& F, const Eigen::VectorXcd& z) {
  std::vector<int> out;
  const Eigen::VectorXcd mu = beltramiCoefficient(domain, F, z);
  for (Eigen::Index f = 0; f < mu.size(); ++f)
    if (!(std::abs(mu[f]) < 1.0)) out.push_back(int(f));
  return out;
}

} // namespace

TEST(BeltramiRelaxationTest, LowersTheDistortionWithTheHeldVerticesKept) {
  const Grid g = grid(24);
  Eigen::VectorXcd map(g.z.size());
  for (Eigen::Index v = 0; v < g.z.size(); ++v) { // a shear in the interior, the boundary fixed
    const double x = g.z[v].real(), y = g.z[v].imag();
    map[v] = Complex(x + 0.6 * x * (1 - x) * y * (1 - y) * std::sin(6 * y), y + 0.4 * x * (1 - x) * y * (1 - y));
  }
  ASSERT_TRUE(folded(g.z, g.F, map).empty());
  const auto check = [&](const Eigen::VectorXcd& z) { return folded(g.z, g.F, z); };
  const BeltramiRelaxationResult r = relaxBeltrami(g.z, g.F, g.boundary, map, check);
  EXPECT_GT(r.kept, 0);
  EXPECT_LT(r.meanMuAfter, 0.7 * r.meanMuBefore) << r.meanMuBefore << " -> " << r.meanMuAfter;
  EXPECT_NEAR(beltramiCoefficient(g.z, g.F, r.map).cwiseAbs().mean(), r.meanMuAfter, 1e-12);
  EXPECT_TRUE(folded(g.z, g.F, r.map).empty());
  for (int v : g.boundary) EXPECT_LT(std::abs(r.map[v] - map[v]), 1e-9) << "held vertex " << v;
}

// A map that cannot be improved without folding (every candidate refused)
// is returned as it was.
TEST(BeltramiRelaxationTest, KeepsTheMapWhenEverySolveIsRefused) {
  const Grid g = grid(8);
  Eigen::VectorXcd map = g.z;
  for (Eigen::Index v = 0; v < map.size(); ++v) map[v] += Complex(0.05 * std::sin(7 * g.z[v].imag()) * g.z[v].real() * (1 - g.z[v].real()), 0);
  const BeltramiRelaxationResult r =
      relaxBeltrami(g.z, g.F, g.boundary, map, [](const Eigen::VectorXcd&) { return std::vector<int>{0}; });
  EXPECT_EQ(r.kept, 0);
  EXPECT_GT(r.solves, 0);
  EXPECT_EQ((r.map - map).cwiseAbs().maxCoeff(), 0.0);
}
