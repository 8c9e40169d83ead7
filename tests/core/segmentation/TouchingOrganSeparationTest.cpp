// Tests of the 3D separation of touching organs (TouchingOrganSeparation):
// exact distance map, and necks found in 3D on small generated volumes.
#include <cmath>

#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/TouchingOrganSeparation.h"

using namespace hepatica;
using namespace segtest;

namespace {
double sq(double v) { return v * v; }

// Two balls (radii ra, rb voxels) on the x axis, centres 2*ra + 2*rb apart,
// joined by a cylinder of radius `neck` along x.
Mask dumbbell(int ra, int rb, int neck, std::array<double, 3> sp = {1, 1, 1}) {
  const int nx = 2 * ra + 2 * rb + ra + rb + 10, ny = 2 * std::max(ra, rb) + 6, nz = ny;
  const int ax = ra + 3, bx = ax + 2 * ra + rb, c = ny / 2;
  return maskOf(nx, ny, nz, [=](int x, int y, int z) {
    const double r2 = sq(y - c) + sq(z - c);
    return sq(x - ax) + r2 <= sq(ra) || sq(x - bx) + r2 <= sq(rb) || (x >= ax && x <= bx && r2 <= sq(neck));
  }, sp);
}
} // namespace

TEST(OrganSeparation, DistanceMapEqualsBruteForceWithAnisotropicSpacing) {
  const std::array<double, 3> sp{0.75, 0.75, 2.0};
  Mask m = maskOf(23, 19, 9, [](int x, int y, int z) {
    return sq(x - 11) + sq(y - 9) + sq(1.5 * (z - 4)) <= 64 || (x > 14 && y > 3 && y < 7);
  }, sp);
  const Volume<float> d = distanceInside(m, 2);
  for (int z = 0; z < m.nz; ++z)
    for (int y = 0; y < m.ny; ++y)
      for (int x = 0; x < m.nx; ++x) {
        double best = 1e30;
        // The outside of the grid counts as background: one layer of it.
        for (int k = -1; k <= m.nz; ++k)
          for (int j = -1; j <= m.ny; ++j)
            for (int i = -1; i <= m.nx; ++i)
              if (!m.contains(i, j, k) || !m.at(i, j, k))
                best = std::min(best, sq((i - x) * sp[0]) + sq((j - y) * sp[1]) + sq((k - z) * sp[2]));
        const double expect = m.at(x, y, z) ? std::sqrt(best) : 0.0;
        ASSERT_NEAR(d.at(x, y, z), expect, 1e-4) << x << "," << y << "," << z;
      }
}

TEST(OrganSeparation, TwoBlobsJoinedByANeckAreSeparatedAtTheNeck) {
  Mask m = dumbbell(12, 10, 3);
  const Mask before = m;
  const int c = m.ny / 2;
  OrganSeparationParameters p;
  p.enabled = true;
  p.coreRadiusMM = 5;
  OrganSeparationInfo info;
  separateTouchingOrgans(m, {{15, c, c}}, p, 2, &info);
  ASSERT_EQ(info.regions.size(), 2u);
  // The seeded ball (x <= 27) is kept whole, the other one (x >= 39) is gone.
  size_t keptA = 0, totalA = 0, keptB = 0;
  for (int z = 0; z < m.nz; ++z)
    for (int y = 0; y < m.ny; ++y)
      for (int x = 0; x < m.nx; ++x) {
        if (!before.at(x, y, z)) continue;
        if (x <= 27) ++totalA, keptA += m.at(x, y, z);
        if (x >= 39) keptB += m.at(x, y, z);
      }
  EXPECT_EQ(keptA, totalA);
  EXPECT_EQ(keptB, 0u);
  EXPECT_GT(info.removedVoxels, 3000u);
}

TEST(OrganSeparation, SeedsInBothBlobsKeepBoth) {
  Mask m = dumbbell(12, 10, 3);
  const Mask before = m;
  const int c = m.ny / 2;
  OrganSeparationParameters p;
  p.coreRadiusMM = 5;
  separateTouchingOrgans(m, {{15, c, c}, {49, c, c}}, p, 2);
  EXPECT_EQ(countNonZero(m), countNonZero(before));
}

TEST(OrganSeparation, AThickConnectionIsNoNeck) {
  // Neck radius 9 for balls of 12 and 10: saddle/peak = 0.9 > 0.6, one organ.
  Mask m = dumbbell(12, 10, 9);
  const Mask before = m;
  const int c = m.ny / 2;
  OrganSeparationParameters p;
  p.coreRadiusMM = 5;
  OrganSeparationInfo info;
  separateTouchingOrgans(m, {{15, c, c}}, p, 2, &info);
  EXPECT_EQ(countNonZero(m), countNonZero(before));
  EXPECT_EQ(info.removedVoxels, 0u);
}

TEST(OrganSeparation, PhysicalSpacingDecidesTheNeck) {
  // The same neck in voxels is relative to the ball sizes in mm: halving
  // the spacing in every axis halves every distance and changes nothing.
  Mask a = dumbbell(12, 10, 3), b = dumbbell(12, 10, 3, {0.5, 0.5, 0.5});
  const int c = a.ny / 2;
  OrganSeparationParameters p;
  p.coreRadiusMM = 5;
  separateTouchingOrgans(a, {{15, c, c}}, p, 2);
  p.coreRadiusMM = 2.5;
  separateTouchingOrgans(b, {{15, c, c}}, p, 2);
  EXPECT_EQ(a.data, b.data);
}

TEST(OrganSeparation, SameResultForAnyThreadCount) {
  Mask a = dumbbell(12, 10, 4, {0.75, 0.75, 1.5});
  Mask b = a;
  const int c = a.ny / 2;
  OrganSeparationParameters p;
  separateTouchingOrgans(a, {{15, c, c}}, p, 1);
  separateTouchingOrgans(b, {{15, c, c}}, p, 2);
  EXPECT_EQ(a.data, b.data);
}
