#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/AdaptiveSeedModel.h"

using namespace hepatica;
using namespace segtest;

namespace {
// A "liver" slab whose level rises smoothly from 70 HU (x = 10) to 100 HU
// (x = 110), as on a contrast CT, next to a 160 HU organ (y >= 40) and fat.
Volume<float> gradientLiver() {
  Volume<float> v(130, 60, 8, {1, 1, 1}, -100.f);
  for (int z = 0; z < v.nz; ++z)
    for (int y = 5; y < 55; ++y)
      for (int x = 5; x < 120; ++x) v.at(x, y, z) = y >= 40 ? 160.f : float(70.0 + 30.0 * std::clamp((x - 10) / 100.0, 0.0, 1.0));
  addNoise(v, 8.0, 3);
  return v;
}

// The seed model at x = 16 of the ramp and the global model grown from it.
struct RampGrowth {
  Volume<float> ct = gradientLiver();
  SeedModelParameters sp;
  AdaptiveModelParameters ap;
  std::vector<SeedGaussian> models;
  AdaptiveModelInfo info;
  SeedGaussian global;
  RampGrowth() {
    const std::array<int, 3> seed{16, 22, 4};
    sp.covarianceScale = 4;
    models = fitSeedModels(ct, {seed}, sp);
    const LocalStatistics coarse = localStatisticsStrided(ct, sp.window, 2, 2);
    ap.enabled = true;
    ap.spreadScale = 2.0;
    global = growGlobalModel(coarse, {{seed[0] / 2, seed[1] / 2, seed[2] / 2}}, models, ap, sp.covarianceFloor, &info);
  }
};
} // namespace

TEST(AdaptiveSeedModel, GrowsAlongTheLiverAndStopsAtAnotherTissue) {
  const RampGrowth ramp;
  const auto& [ct, sp, ap, models, info, g] = ramp;
  const LocalStatistics full = localStatistics(ct, sp.window, 2);
  auto at = [&](const SeedGaussian& m, int x, int y) { return m.normalisedDensity(full.mean.at(x, y, 4), full.stddev.at(x, y, 4)); };
  // The seed's own model misses the far (100 HU) end; the grown one covers it.
  EXPECT_LT(at(models[0], 100, 22), 0.05);
  EXPECT_GT(at(g, 100, 22), 0.5);
  EXPECT_GT(at(g, 16, 22), 0.5);
  // It does not reach the 160 HU organ (well below the region threshold 0.1) or the fat.
  EXPECT_LT(at(g, 60, 48), 0.02);
  EXPECT_LT(at(g, 60, 2), 1e-3);
  EXPECT_GE(info.refits, 2);
  EXPECT_LE(info.refits, ap.iterations);
  // The seeds' own model finds a fraction of the slab: the growth the pipeline's minGrowth tests.
  EXPECT_GT(double(info.regionSamples), 2.0 * double(info.seedRegionSamples));
}

TEST(AdaptiveSeedModel, OnAHomogeneousLiverItIsTheLiversOwnSpread) {
  Volume<float> ct = twoRegion(80, 60, 6, 100.f, -100.f, [](int x, int y, int) { return x > 5 && x < 75 && y > 5 && y < 55; });
  addNoise(ct, 10.0, 5);
  const std::array<int, 3> seed{40, 30, 3};
  SeedModelParameters sp;
  const auto models = fitSeedModels(ct, {seed}, sp);
  const LocalStatistics coarse = localStatisticsStrided(ct, sp.window, 2, 2);
  AdaptiveModelInfo info;
  const SeedGaussian g =
      growGlobalModel(coarse, {{20, 15, 1}}, models, AdaptiveModelParameters{}, sp.covarianceFloor, &info);
  // Nothing to add where the seed already covers the liver.
  EXPECT_LT(double(info.regionSamples), 1.1 * double(info.seedRegionSamples));
  EXPECT_NEAR(g.mean[0], 100.0, 2.0);
  EXPECT_NEAR(g.mean[1], 10.0, 1.5);
  EXPECT_LT(std::sqrt(g.covariance[0]), 6.0);  // 10 HU noise: the 9x9 means spread ~1.1 HU (x 2 x 1.48 MAD)
  EXPECT_THROW(growGlobalModel(coarse, {}, models, AdaptiveModelParameters{}, 1.0), std::invalid_argument);
}

// The region's spread of the window mean: on the 70 -> 100 HU ramp the grown
// region spans the ramp, and 1.4826 MAD of a uniform spread of width R is
// 1.4826 R / 4 = 11.1 HU for R = 30 (plus the flat ends and the window noise).
TEST(AdaptiveSeedModel, ReportsTheRegionsSpreadOfTheWindowMean) {
  const RampGrowth ramp;
  const auto& info = ramp.info;
  const auto& models = ramp.models;
  EXPECT_NEAR(info.regionMeanSpread, 1.4826 * 30.0 / 4.0, 1.5);
  // The seed's own patch sees a fraction of it (window noise and 0.3 HU / voxel of ramp).
  EXPECT_LT(std::sqrt(models[0].covariance[0]), 0.5 * info.regionMeanSpread);
}

#include "segmentation/LiverSegmentationPipeline.h"

namespace {
// A liver ellipsoid whose level rises from 70 HU (posterior, small y) to
// 70 + rise HU (anterior) inside a 30 HU body; both seeds in the 70 HU part.
struct GradientAbdomen {
  Volume<float> ct;
  Mask liver;
  ImageGeometry geometry;
  std::vector<Vec3> seeds;
  explicit GradientAbdomen(double rise = 35.0, double noise = 8.0) {
    const int nx = 96, ny = 96, nz = 30;
    geometry.spacing = {1.0, 1.0, 2.0};
    ct = Volume<float>(nx, ny, nz, {1.0, 1.0, 2.0}, -1000.f);
    liver = Mask(nx, ny, nz, ct.spacing, 0);
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const double bx = (x - 48) / 46.0, by = (y - 48) / 46.0;
          if (bx * bx + by * by > 1) continue;
          const double lx = (x - 46) / 34.0, ly = (y - 48) / 34.0, lz = (z - 15) / 13.0;
          const bool in = lx * lx + ly * ly + lz * lz <= 1;
          ct.at(x, y, z) = in ? float(70.0 + rise * std::clamp((y - 24) / 48.0, 0.0, 1.0)) : 30.f;
          liver.at(x, y, z) = in;
        }
    addNoise(ct, noise, 11);
    seeds = {geometry.indexToPhysical({36, 24, 15}), geometry.indexToPhysical({56, 24, 15})};
  }
};
} // namespace

TEST(AdaptiveSeedModel, PipelineRecoversTheLiverTheSeedPatchesMiss) {
  GradientAbdomen a;
  auto off = LiverSegmentationParameters::best();
  off.computeSurface = false;
  off.adaptiveModel.enabled = false;
  auto on = off;
  on.adaptiveModel = LiverSegmentationParameters::best().adaptiveModel;
  ASSERT_TRUE(on.adaptiveModel.enabled);
  const auto r0 = segmentLiver(a.ct, a.geometry, a.seeds, off);
  const auto r1 = segmentLiver(a.ct, a.geometry, a.seeds, on);
  EXPECT_EQ(r0.models.size(), 2u);
  EXPECT_EQ(r1.models.size(), 3u);
  EXPECT_GT(r1.modelGrowth, 1.2);
  const double v0 = voe(r0.mask, a.liver), v1 = voe(r1.mask, a.liver);
  EXPECT_GT(v0, 20.0);
  EXPECT_LT(v1, 10.0);
  // Where the seeds already cover the liver the global model is left out.
  const GradientAbdomen flat(0.0);
  const auto r2 = segmentLiver(flat.ct, flat.geometry, flat.seeds, on);
  EXPECT_LT(r2.modelGrowth, 1.2);
  EXPECT_EQ(r2.models.size(), 2u);
}

// seedModel.meanSpreadFromRegion: where the global model is left out (growth
// < minGrowth), the seeds' models still take mu's spread from its region. A
// 70 -> 74 HU liver at 3 HU noise: the seed patches (mu +- 2.9 HU) lose its
// far part, the region's spread (1.4 HU) is below them until k x 1.4 > 2.9.
TEST(AdaptiveSeedModel, MeanSpreadFromRegionWidensTheSeedModels) {
  GradientAbdomen a(4.0, 3.0);
  auto off = LiverSegmentationParameters::best();
  off.computeSurface = false;
  auto run = [&](double k) {
    auto on = off;
    on.seedModel.meanSpreadFromRegion = k;
    return segmentLiver(a.ct, a.geometry, a.seeds, on);
  };
  const auto r0 = run(0.0), r15 = run(1.5), r3 = run(3.0), r4 = run(4.0);
  ASSERT_EQ(r0.models.size(), 2u);  // growth < minGrowth: no global model
  EXPECT_LT(r0.modelGrowth, off.adaptiveModel.minGrowth);
  EXPECT_GT(voe(r0.mask, a.liver), 15.0);
  // 1.5 x the spread is narrower than the patches: nothing changes.
  EXPECT_EQ(r15.models[0].covariance, r0.models[0].covariance);
  EXPECT_EQ(r15.mask.data, r0.mask.data);
  // Wider: mu's variance is (k x spread)^2 for both seeds, and the liver is kept.
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_GT(r3.models[i].covariance[0], r0.models[i].covariance[0]);
    EXPECT_NEAR(r4.models[i].covariance[0] / r3.models[i].covariance[0], 16.0 / 9.0, 1e-9);
    EXPECT_EQ(r4.models[i].covariance[3], r0.models[i].covariance[3]);
  }
  EXPECT_LT(voe(r3.mask, a.liver), 10.0);
  EXPECT_LT(voe(r4.mask, a.liver), 1.0);
}
