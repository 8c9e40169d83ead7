#include <numeric>

#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/MultiSliceRelaxationLabeling.h"

using namespace hepatica;
using namespace segtest;

TEST(MRL, WeightsAreInverseDistanceAndSumToOne) {
  auto w = mrlWeights({0.7, 0.7, 2.0});
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-6);
  EXPECT_EQ(w[13], 0.f);
  // in-plane neighbour at 0.7 mm vs slice neighbour at 2 mm
  EXPECT_NEAR(w[13 + 1] / w[13 + 9], 2.0 / 0.7, 1e-4);
  EXPECT_NEAR(w[13 + 1] / w[13 + 3 + 1], std::sqrt(2.0), 1e-4);
}

TEST(MRL, IncreasesSeparation) {
  Volume<float> p(24, 24, 6);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 0.4f);
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) p.at(x, y, z) = x < 12 ? 0.6f + u(rng) : u(rng);
  auto mean = [](const Volume<float>& v, bool left) {
    double s = 0;
    int n = 0;
    for (int z = 0; z < v.nz; ++z)
      for (int y = 0; y < v.ny; ++y)
        for (int x = left ? 0 : 14; x < (left ? 10 : v.nx); ++x, ++n) s += v.at(x, y, z);
    return s / n;
  };
  auto r = relaxationLabeling(p, MRLParameters{}, 2);
  EXPECT_GT(mean(r, true), mean(p, true) + 0.1);
  EXPECT_LT(mean(r, false), mean(p, false) - 0.1);
  EXPECT_GT(mean(r, true) - mean(r, false), 0.9);
}

TEST(MRL, SmoothsAnIsolatedFlippedVoxel) {
  Volume<float> p(9, 9, 5, {0.7, 0.7, 1.5}, 0.9f);
  p.at(4, 4, 2) = 0.1f;
  auto r = relaxationLabeling(p, MRLParameters{}, 2);
  EXPECT_GT(r.at(4, 4, 2), 0.5f);
  EXPECT_GT(r.at(0, 0, 0), 0.9f);
}

TEST(MRL, DeterministicAcrossThreadCounts) {
  Volume<float> p(20, 18, 9);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (auto& x : p.data) x = u(rng);
  EXPECT_EQ(relaxationLabeling(p, {}, 1).data, relaxationLabeling(p, {}, 4).data);
}
