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
  off.seedModel.meanSpreadFromRegion = 0;
  off.seedModel.meanSpreadWithinRegion = 0;  // the symmetric widening (the gate: the test below)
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

// seedModel.meanSpreadWithinRegion: the widened deviation of mu is k x spread, less
// |seed mean - region median| / t, so the model's +-t deviations end inside median +- t k spread.
TEST(AdaptiveSeedModel, MeanSpreadWithinRegionWidensAnOffCentreSeedLess) {
  AdaptiveModelInfo region;
  region.regionMeanMedian = 100;
  region.regionMeanSpread = 6;
  EXPECT_DOUBLE_EQ(regionMeanDeviationFloor(108, region, 1.5, 0), 9.0);  // off: k x spread for every seed
  EXPECT_DOUBLE_EQ(regionMeanDeviationFloor(100, region, 1.5, 2), 9.0);  // at the median: the same
  EXPECT_DOUBLE_EQ(regionMeanDeviationFloor(108, region, 1.5, 2), 5.0);  // 8 HU off: 9 - 8 / 2
  EXPECT_DOUBLE_EQ(regionMeanDeviationFloor(92, region, 1.5, 2), 5.0);   // below: symmetric
  EXPECT_DOUBLE_EQ(108 + 2 * regionMeanDeviationFloor(108, region, 1.5, 2), 100 + 2 * 9.0);
  EXPECT_DOUBLE_EQ(regionMeanDeviationFloor(130, region, 1.5, 2), 0.0);  // nothing left: no widening
}

namespace {
// A liver whose level rises from 80 HU (y <= 24) to 100 HU (y >= 72) in a 30 HU body, one seed
// in its darker half and one at its bright end; against that end an organ like phantom 1's kidney: a core at
// `organHU` in a 3-voxel 160 HU capsule, so the region grown from the seeds does not enter it.
struct BrightNeighbour {
  Volume<float> ct;
  Mask liver, core;
  ImageGeometry geometry;
  std::vector<Vec3> seeds;
  explicit BrightNeighbour(float organHU) {
    const int nx = 96, ny = 104, nz = 30;
    geometry.spacing = {1.0, 1.0, 2.0};
    ct = Volume<float>(nx, ny, nz, {1.0, 1.0, 2.0}, -1000.f);
    liver = Mask(nx, ny, nz, ct.spacing, 0);
    core = liver;
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const double bx = (x - 48) / 47.0, by = (y - 52) / 51.0;
          if (bx * bx + by * by > 1) continue;
          const double lx = (x - 48) / 34.0, ly = (y - 46) / 32.0, lz = (z - 15) / 13.0;
          const bool in = lx * lx + ly * ly + lz * lz <= 1;
          const int dx = std::abs(x - 48), dy = std::abs(y - 90), dz = std::abs(z - 15);
          const bool capsule = !in && dx <= 24 && dy <= 12 && dz <= 12;
          const bool inner = dx <= 21 && dy <= 9 && dz <= 10;
          ct.at(x, y, z) = in ? float(80.0 + 20.0 * std::clamp((y - 24) / 48.0, 0.0, 1.0))
                              : inner ? organHU : capsule ? 160.f : 30.f;
          liver.at(x, y, z) = in;
          // The core's windows see neither the capsule nor the liver.
          core.at(x, y, z) = dx <= 16 && dy <= 4 && dz <= 10;
        }
    addNoise(ct, 8.0, 13);
    seeds = {geometry.indexToPhysical({48, 39, 15}), geometry.indexToPhysical({48, 67, 15})};
  }
};
// The mean of a VOI map over `m` (on the CT grid).
double meanOver(const Volume<float>& voiMap, const Box& voi, const Mask& m) {
  double sum = 0;
  size_t n = 0;
  for (int z = 0; z < m.nz; ++z)
    for (int y = 0; y < m.ny; ++y)
      for (int x = 0; x < m.nx; ++x)
        if (m.at(x, y, z)) {
          const bool in = x >= voi.lo[0] && x < voi.hi[0] && y >= voi.lo[1] && y < voi.hi[1] && z >= voi.lo[2] &&
                          z < voi.hi[2];
          sum += in ? voiMap.at(x - voi.lo[0], y - voi.lo[1], z - voi.lo[2]) : 0.0;
          ++n;
        }
  return n ? sum / double(n) : 0.0;
}
} // namespace

// The gate on a generated volume: the bright seed's symmetric widening gives the organ's core a
// high seed probability (the kidney of phantom 1 / 10 / 1); kept inside the region's range
// (meanSpreadWithinRegion 1) the bright seed widens little and the core stays as unlikely as
// without the widening, while the dark seed still widens over the liver's middle.
TEST(AdaptiveSeedModel, MeanSpreadWithinRegionKeepsTheBrighterOrganOut) {
  const BrightNeighbour a(106.f);
  auto base = LiverSegmentationParameters::best();
  base.computeSurface = false;
  base.keepIntermediateMaps = true;
  base.adaptiveModel.minGrowth = 100;  // the global model left out of P*, as on the phantoms
  auto run = [&](double k, double t) {
    auto p = base;
    p.seedModel.meanSpreadFromRegion = k;
    p.seedModel.meanSpreadWithinRegion = t;
    return segmentLiver(a.ct, a.geometry, a.seeds, p);
  };
  const auto r0 = run(0, 0), r1 = run(1.5, 0), r2 = run(1.5, 1);
  ASSERT_EQ(r1.models.size(), 2u);
  const auto& region = r1.modelRegion;
  const double full = 1.5 * region.regionMeanSpread;
  // The region spans the ramp only (the capsule keeps it out of the organ).
  EXPECT_GT(region.regionMeanMedian, 85);
  EXPECT_LT(region.regionMeanMedian, 95);
  EXPECT_LT(region.regionMeanSpread, 10);
  // The bright seed lies well above the region's median. Widened: k x spread (off), k x spread -
  // |offset| (on), never below the seed's own deviation.
  EXPECT_GT(r1.models[1].mean[0] - region.regionMeanMedian, 5);
  for (size_t i = 0; i < 2; ++i) {
    const double offset = std::fabs(r1.models[i].mean[0] - region.regionMeanMedian);
    EXPECT_NEAR(std::sqrt(r1.models[i].covariance[0]), full, 1e-9);
    const double gated = std::max(full - offset, std::sqrt(r0.models[i].covariance[0]));
    EXPECT_NEAR(std::sqrt(r2.models[i].covariance[0]), gated, 1e-9);
  }
  const double p0 = meanOver(r0.probability, r0.voi, a.core), p1 = meanOver(r1.probability, r1.voi, a.core),
               p2 = meanOver(r2.probability, r2.voi, a.core);
  EXPECT_LT(p0, 0.05);
  EXPECT_GT(p1, 0.2);   // the symmetric widening reaches the organ
  EXPECT_LT(p2, 0.05);  // the gated one does not
  // The liver: the dark seed's widening still recovers what the seed patches miss.
  EXPECT_GT(voe(r0.mask, a.liver), 10.0);
  EXPECT_LT(voe(r2.mask, a.liver), 1.0);
  std::printf("region %.1f +- %.1f; P* over the organ core %.3f / %.3f / %.3f; VOE %.1f / %.1f / %.1f\n",
              region.regionMeanMedian, region.regionMeanSpread, p0, p1, p2, voe(r0.mask, a.liver),
              voe(r1.mask, a.liver), voe(r2.mask, a.liver));
}
