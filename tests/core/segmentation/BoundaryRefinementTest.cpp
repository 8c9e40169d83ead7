// The boundary refinement's session-4 rules (docs/segmentation.md, "Fifth
// round B"), each on a small generated volume with a known answer.
#include <functional>
#include <iostream>

#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/BoundaryRefinement.h"

using namespace hepatica;
using namespace segtest;

namespace {
double sq(double v) { return v * v; }

// CT with partial volume: each voxel is the mean of 4x4x4 sub-samples of
// `hu`, plus noise.
Volume<float> partialVolumeCT(int nx, int ny, int nz, const std::function<double(double, double, double)>& hu,
                              double noise) {
  Volume<float> ct(nx, ny, nz, {1, 1, 1});
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        double sum = 0;
        for (int k = 0; k < 64; ++k)
          sum += hu(x - 0.375 + 0.25 * (k % 4), y - 0.375 + 0.25 * (k / 4 % 4), z - 0.375 + 0.25 * (k / 16));
        ct.at(x, y, z) = float(sum / 64);
      }
  addNoise(ct, noise);
  return ct;
}

} // namespace

// A muscle rim (50 HU, 3 voxels) between a liver ball and fat, included by
// the mask for 2 voxels. One foreign class mixes the muscle with the fat
// behind it into a level far below the muscle, the liver's level is nearer
// and the rim stays; with splitForeign the muscle is its own class and the
// rim goes.
TEST(BoundaryRefinement, SplitForeignRemovesAMuscleRimInFrontOfFat) {
  auto r2 = [](double x, double y, double z) { return sq(x - 30) + sq(y - 30) + sq(z - 12); };
  const auto ct = partialVolumeCT(60, 60, 24, [&](double x, double y, double z) {
    return r2(x, y, z) <= 14 * 14 ? 100.0 : r2(x, y, z) <= 17 * 17 ? 50.0 : -100.0;
  }, 6.0);
  const Mask truth = maskOf(60, 60, 24, [&](int x, int y, int z) { return r2(x, y, z) <= 14 * 14; });
  const Mask start = maskOf(60, 60, 24, [&](int x, int y, int z) { return r2(x, y, z) <= 16 * 16; });
  RefinementParameters p;
  p.enabled = true;
  p.twoSided = true;
  p.localRadiusMM = 2.5;
  Mask one = start, split = start;
  refineBoundary(ct, one, p, 2);
  p.splitForeign = true;
  refineBoundary(ct, split, p, 2);
  std::cout << "VOE before " << voe(start, truth) << " %, one foreign class " << voe(one, truth)
            << " %, split " << voe(split, truth) << " %\n";
  EXPECT_GT(voe(start, truth), 25.0);
  EXPECT_GT(voe(one, truth), 15.0);
  EXPECT_LT(voe(split, truth), 8.0);
}

