#include <algorithm>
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

namespace {
// Eq. 2-3 voxel by voxel, neighbours clamped to the volume, weights summed in table order.
Volume<float> referenceRelaxation(Volume<float> p, int iterations) {
  const auto w = mrlWeights(p.spacing);
  for (int it = 0; it < iterations; ++it) {
    Volume<float> next = p;
    for (int z = 0; z < p.nz; ++z)
      for (int y = 0; y < p.ny; ++y)
        for (int x = 0; x < p.nx; ++x) {
          float mean = 0.f;
          for (int k = 0; k < 27; ++k) {
            const int qx = std::clamp(x + k % 3 - 1, 0, p.nx - 1), qy = std::clamp(y + (k / 3) % 3 - 1, 0, p.ny - 1),
                      qz = std::clamp(z + k / 9 - 1, 0, p.nz - 1);
            mean += w[size_t(k)] * p.at(qx, qy, qz);
          }
          const float s = 2.f * mean - 1.f, c = p.at(x, y, z);
          const float a = c * (1.f + s), b = (1.f - c) * (1.f - s);
          next.at(x, y, z) = a + b > 0.f ? a / (a + b) : c;
        }
    p = std::move(next);
  }
  return p;
}
} // namespace

TEST(MRL, EqualsTheVoxelByVoxelUpdateWithReplicatedBorders) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (const auto& dims : {std::array<int, 3>{7, 5, 4}, {1, 3, 2}, {2, 1, 1}, {5, 4, 1}}) {
    Volume<float> p(dims[0], dims[1], dims[2], {0.7, 0.8, 2.5});
    for (auto& x : p.data) x = u(rng);
    const auto r = relaxationLabeling(p, {3}, 2);
    const auto e = referenceRelaxation(p, 3);
    for (size_t i = 0; i < p.size(); ++i)
      ASSERT_NEAR(r.data[i], e.data[i], 1e-6f) << "voxel " << i << " of " << dims[0] << "x" << dims[1] << "x" << dims[2];
  }
}
