#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/LiverGraphCut.h"
#include "segmentation/LocalAnisotropy.h"

using namespace hepatica;
using namespace segtest;

namespace {
// Liver (100 HU) left of x = 20, another organ (180 HU) right of it; the
// probability is uninformative (0.5) in a wide band around the boundary.
struct TwoOrgans {
  Volume<float> ct, pr;
  Mask truth;
  TwoOrgans() {
    ct = twoRegion(40, 32, 6, 100.f, 180.f, [](int x, int, int) { return x < 20; }, {0.8, 0.8, 1.5});
    addNoise(ct, 8.0);
    pr = Volume<float>(40, 32, 6, ct.spacing);
    for (int z = 0; z < 6; ++z)
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 40; ++x) pr.at(x, y, z) = x < 10 ? 0.995f : x >= 30 ? 0.005f : 0.5f;
    truth = maskOf(40, 32, 6, [](int x, int, int) { return x < 20; });
  }
};
} // namespace

TEST(GraphCut, NoiseEstimateMatchesGaussianNoise) {
  Volume<float> v(80, 80, 4, {1, 1, 1}, 100.f);
  addNoise(v, 15.0);
  Volume<float> w(80, 80, 4, {1, 1, 1}, 1.f);
  EXPECT_NEAR(estimateNoiseSigma(v, w, 2), 15.0, 1.0);
}

TEST(GraphCut, SeparatesTouchingRegionsAlongTheTrueBoundary2D) {
  TwoOrgans t;
  auto g = localAnisotropy(t.ct, AnisotropyParameters{}, false, 2).g;
  GraphCutParameters p;
  GraphCutInfo info;
  Mask m = liverGraphCut(t.ct, t.pr, &g, {{5, 16, 3}}, p, 2, &info);
  EXPECT_LT(voe(m, t.truth), 2.0);
  EXPECT_NEAR(info.noiseSigma, 8.0, 1.5);
}

TEST(GraphCut, SeparatesTouchingRegionsAlongTheTrueBoundary3D) {
  TwoOrgans t;
  auto g = localAnisotropy(t.ct, AnisotropyParameters{}, false, 2).g;
  for (int n : {6, 26}) {
    GraphCutParameters p;
    p.mode = GraphCutMode::Volume3D;
    p.neighbourhood = n;
    Mask m = liverGraphCut(t.ct, t.pr, &g, {{5, 16, 3}}, p, 2);
    EXPECT_LT(voe(m, t.truth), 2.0) << n;
  }
}

TEST(GraphCut, NarrowBandMatchesFullGraphHere) {
  TwoOrgans t;
  GraphCutParameters p;
  p.mode = GraphCutMode::Volume3D;
  p.neighbourhood = 6;
  Mask full = liverGraphCut(t.ct, t.pr, nullptr, {{5, 16, 3}}, p, 2);
  p.bandRadius = 3;
  GraphCutInfo info;
  Mask band = liverGraphCut(t.ct, t.pr, nullptr, {{5, 16, 3}}, p, 2, &info);
  EXPECT_EQ(full.data, band.data);
  EXPECT_LT(info.nodes, t.ct.size());
}

TEST(GraphCut, HonoursSeeds) {
  Volume<float> ct(20, 20, 3, {1, 1, 1}, 100.f);
  Volume<float> pr(20, 20, 3, {1, 1, 1}, 0.f);  // everything says background
  GraphCutParameters p;
  Mask m = liverGraphCut(ct, pr, nullptr, {{10, 10, 1}}, p, 1);
  EXPECT_EQ(m.at(10, 10, 1), 1);
  EXPECT_EQ(m.at(10, 12, 1), 1);  // within the seed disc (radius 2)
  EXPECT_EQ(m.at(2, 2, 0), 0);
}

TEST(GraphCut, DeterministicAcrossThreadCounts) {
  TwoOrgans t;
  GraphCutParameters p;
  EXPECT_EQ(liverGraphCut(t.ct, t.pr, nullptr, {{5, 16, 3}}, p, 1).data,
            liverGraphCut(t.ct, t.pr, nullptr, {{5, 16, 3}}, p, 3).data);
}

TEST(GraphCut, RejectsBadNeighbourhood) {
  TwoOrgans t;
  GraphCutParameters p;
  p.neighbourhood = 6;  // not a 2D neighbourhood
  EXPECT_THROW(liverGraphCut(t.ct, t.pr, nullptr, {{5, 16, 3}}, p, 1), std::invalid_argument);
}
