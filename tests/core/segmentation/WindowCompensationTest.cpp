#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/SeedProbabilityModel.h"
#include "segmentation/WindowCompensation.h"

using namespace hepatica;
using namespace segtest;

namespace {
// Liver (100 HU) for x < 30, muscle (50 HU) beyond, 8 HU noise; the raw map
// reaches one voxel short of the border (x <= 28), as where the N x N window
// is mostly liver: a dilation by 4 then overshoots 3 voxels into the muscle.
struct Border {
  Volume<float> ct = twoRegion(60, 40, 3, 100.f, 50.f, [](int x, int, int) { return x < 30; });
  Volume<float> raw;
  std::vector<std::array<int, 3>> seeds{{12, 20, 1}};
  Border() {
    addNoise(ct, 8.0);
    raw = Volume<float>(ct.nx, ct.ny, ct.nz, ct.spacing, 0.f);
    for (int z = 0; z < ct.nz; ++z)
      for (int y = 0; y < ct.ny; ++y)
        for (int x = 0; x < ct.nx; ++x) raw.at(x, y, z) = x <= 28 && x >= 4 ? 1.f : 0.f;
  }
  // Label after thresholding at 0.5: the last liver column per row, averaged.
  static double lastColumn(const Volume<float>& p) {
    double s = 0, n = 0;
    for (int z = 0; z < p.nz; ++z)
      for (int y = 5; y < p.ny - 5; ++y) {
        int last = -1;
        for (int x = 0; x < p.nx; ++x)
          if (p.at(x, y, z) > 0.5f) last = x;
        s += last, n += 1;
      }
    return s / n;
  }
};
} // namespace

TEST(WindowCompensation, PlainDilationOvershootsTheGateStopsAtTheBorder) {
  Border b;
  Volume<float> plain = b.raw, gated = b.raw;
  compensateWindow(plain, b.ct, b.seeds, 4, 9, WindowCompensationParameters{}, 2);
  WindowCompensationParameters g;
  g.gateSigmas = 3;
  compensateWindow(gated, b.ct, b.seeds, 4, 9, g, 2);
  EXPECT_NEAR(Border::lastColumn(plain), 32.0, 1e-9);  // 3 voxels of muscle
  const double last = Border::lastColumn(gated);
  EXPECT_GE(last, 28.5);  // the liver column the raw map missed comes back (mostly)
  EXPECT_LE(last, 29.2);  // and not beyond the border (x = 29)
  // The liver side the raw map missed at the volume's edge (x < 4) is restored by both.
  EXPECT_GT(gated.at(1, 20, 1), 0.5f);
  EXPECT_GT(plain.at(1, 20, 1), 0.5f);
}

TEST(WindowCompensation, ZeroGateIsThePlainDilation) {
  Border b;
  Volume<float> a = b.raw, c = b.raw;
  compensateWindow(a, b.ct, b.seeds, 4, 9, WindowCompensationParameters{}, 2);
  dilateInPlane(c, 4, 1);
  EXPECT_EQ(a.data, c.data);
}

TEST(WindowCompensation, GateIsFittedFromTheSeedPatch) {
  Border b;
  const IntensityGate g = fitIntensityGate(b.ct, b.seeds[0], 9, 3);
  EXPECT_NEAR(g.mean, 100.0, 2.0);
  EXPECT_GT(g.sd, 1.0);   // 8 HU noise over 3x3 means: ~2.7 HU
  EXPECT_LT(g.sd, 5.0);
  EXPECT_NEAR(g.weight(g.mean, 3), 1.0, 1e-12);
  EXPECT_LT(g.weight(50, 3), 1e-3);
  WindowCompensationParameters bad;
  bad.gateSigmas = 3;
  bad.gateWindow = 4;
  Volume<float> p = b.raw;
  EXPECT_THROW(compensateWindow(p, b.ct, b.seeds, 4, 9, bad, 2), std::invalid_argument);
}
