#include <cmath>

#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/SeedProbabilityModel.h"

using namespace hepatica;
using namespace segtest;

TEST(SeedProbability, IntegralStatisticsEqualBruteForce) {
  // A large offset (3000 HU) with small variations is where naive sum-of-squares loses sigma.
  Volume<float> v(23, 17, 2);
  addNoise(v, 5.0);
  for (auto& x : v.data) x += 3000.f;
  const int N = 9, r = N / 2;
  LocalStatistics s = localStatistics(v, N, 2);
  for (int z = 0; z < v.nz; ++z)
    for (int y = 0; y < v.ny; ++y)
      for (int x = 0; x < v.nx; ++x) {
        double sum = 0, n = 0;
        for (int yy = std::max(0, y - r); yy <= std::min(v.ny - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(v.nx - 1, x + r); ++xx, ++n) sum += v.at(xx, yy, z);
        const double m = sum / n;
        double ss = 0;
        for (int yy = std::max(0, y - r); yy <= std::min(v.ny - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(v.nx - 1, x + r); ++xx)
            ss += (v.at(xx, yy, z) - m) * (v.at(xx, yy, z) - m);
        ASSERT_NEAR(s.mean.at(x, y, z), m, 1e-3);
        ASSERT_NEAR(s.stddev.at(x, y, z), std::sqrt(ss / n), 1e-3) << x << "," << y;
      }
}

TEST(SeedProbability, FlatPatchIsRegularisedNotSingular) {
  auto v = twoRegion(40, 40, 3, 100.f, 200.f, [](int x, int, int) { return x < 20; });
  SeedModelParameters p;
  auto prob = seedProbability(v, {{8, 20, 1}}, p, 2);
  EXPECT_NEAR(prob.at(5, 5, 0), 1.0, 1e-6);   // same statistics as the seed
  EXPECT_LT(prob.at(35, 30, 2), 1e-6);        // 100 HU away
  for (float x : prob.data) {
    EXPECT_GE(x, 0.f);
    EXPECT_LE(x, 1.f);
  }
}

TEST(SeedProbability, NoisyRegionsAreSeparated) {
  auto v = twoRegion(64, 64, 4, 100.f, 160.f, [](int x, int, int) { return x < 32; });
  addNoise(v, 10.0);
  auto prob = seedProbability(v, {{12, 32, 1}, {14, 20, 2}}, SeedModelParameters{}, 2);
  double a = 0, b = 0;
  int na = 0, nb = 0;
  for (int z = 0; z < 4; ++z)
    for (int y = 5; y < 59; ++y)
      for (int x = 5; x < 59; ++x) {
        if (x < 27) a += prob.at(x, y, z), ++na;
        if (x > 37) b += prob.at(x, y, z), ++nb;
      }
  EXPECT_GT(a / na, 0.2);
  EXPECT_LT(b / nb, 1e-3);
}

TEST(SeedProbability, MaxOverSeedsCoversBothTissues) {
  auto v = twoRegion(40, 40, 2, 90.f, 130.f, [](int x, int, int) { return x < 20; });
  auto prob = seedProbability(v, {{8, 20, 0}, {32, 20, 1}}, SeedModelParameters{}, 1);
  EXPECT_NEAR(prob.at(5, 5, 0), 1.0, 1e-6);
  EXPECT_NEAR(prob.at(35, 35, 1), 1.0, 1e-6);
}

TEST(SeedProbability, BadSeeds) {
  Volume<float> v(20, 20, 2);
  EXPECT_THROW(seedProbability(v, {}, SeedModelParameters{}), std::invalid_argument);
  EXPECT_THROW(seedProbability(v, {{25, 2, 0}}, SeedModelParameters{}), std::invalid_argument);
}

TEST(SeedProbability, DeterministicAcrossThreadCounts) {
  Volume<float> v(30, 30, 7);
  addNoise(v, 10.0);
  auto a = seedProbability(v, {{15, 15, 3}}, SeedModelParameters{}, 1);
  auto b = seedProbability(v, {{15, 15, 3}}, SeedModelParameters{}, 3);
  EXPECT_EQ(a.data, b.data);
}

TEST(SeedProbabilityModel, WidenMeanVarianceKeepsTheCorrelation) {
  SeedGaussian g;
  g.mean = {100, 10};
  g.covariance = {4, 3, 3, 9};  // correlation 0.5
  g.determinant = 4 * 9 - 3 * 3;
  g.inverse = {9 / 27.0, -3 / 27.0, -3 / 27.0, 4 / 27.0};
  SeedGaussian same = g;
  widenMeanVariance(same, 4.0);  // not wider: unchanged
  EXPECT_EQ(same.covariance, g.covariance);
  widenMeanVariance(g, 16.0);
  // mu's deviation doubled: covariance {16, 6, 6, 9}, correlation still 0.5, det 108.
  EXPECT_DOUBLE_EQ(g.covariance[0], 16.0);
  EXPECT_DOUBLE_EQ(g.covariance[1], 6.0);
  EXPECT_DOUBLE_EQ(g.covariance[2], 6.0);
  EXPECT_DOUBLE_EQ(g.covariance[3], 9.0);
  EXPECT_DOUBLE_EQ(g.determinant, 108.0);
  // One new mu deviation (4 HU) off at sigma's mean: d^2 = 1 / (1 - rho^2) = 4/3.
  EXPECT_NEAR(g.normalisedDensity(104, 10), std::exp(-0.5 * 4.0 / 3.0), 1e-12);
}
