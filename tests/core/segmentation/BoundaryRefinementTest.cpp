// The boundary refinement's session-4 rules (docs/segmentation.md, "Fifth
// round B"), each on a small generated volume with a known answer.
#include <algorithm>
#include <cmath>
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


// A liver block and an organ of the same CT number pressed against it (the
// spleen), both in fat; the graph cut held both, the post-processing erased
// the organ, and the mask misses the liver's outer voxel layer on the fat
// side. The band grows the organ back along the whole contact face unless
// keepErasedOut keeps the erased voxels out; the liver's missed layer is
// added back in both cases.
TEST(BoundaryRefinement, KeepErasedOutDoesNotGrowAnErasedOrganBack) {
  const int nx = 60, ny = 40, nz = 24;
  auto liver = [](double x, double y, double z) { return x > 7.5 && x < 33.5 && y > 7.5 && y < 31.5 && z > 3.5 && z < 19.5; };
  auto organ = [](double x, double y, double z) { return x > 33.5 && x < 51.5 && y > 7.5 && y < 31.5 && z > 3.5 && z < 19.5; };
  const auto ct = partialVolumeCT(nx, ny, nz, [&](double x, double y, double z) {
    return liver(x, y, z) || organ(x, y, z) ? 100.0 : -100.0;
  }, 15.0);
  const Mask truth = maskOf(nx, ny, nz, [&](int x, int y, int z) { return liver(x, y, z); });
  const Mask organMask = maskOf(nx, ny, nz, [&](int x, int y, int z) { return organ(x, y, z); });
  // Voxel boundaries at half-integers: no voxel is partial. One voxel short
  // of the liver on the fat sides (x = 8, y = 8 and y = 31).
  const Mask start = maskOf(nx, ny, nz, [&](int x, int y, int z) { return liver(x, y, z) && x > 8 && y > 8 && y < 31; });
  Mask cut = start;
  for (size_t i = 0; i < cut.size(); ++i) cut.data[i] |= organMask.data[i];
  RefinementParameters p;
  p.enabled = p.twoSided = p.splitForeign = true;
  p.localRadiusMM = 2.5;
  p.edgeStopSigma = 3;
  Mask grown = start, bounded = start;
  refineBoundary(ct, grown, p, 2, nullptr, &cut);
  p.keepErasedOut = true;
  refineBoundary(ct, bounded, p, 2, nullptr, &cut);
  auto inOrgan = [&](const Mask& m) {
    size_t n = 0;
    for (size_t i = 0; i < m.size(); ++i) n += m.data[i] && organMask.data[i];
    return n;
  };
  std::cout << "organ voxels grown " << inOrgan(grown) << ", bounded " << inOrgan(bounded) << "; VOE start "
            << voe(start, truth) << " %, grown " << voe(grown, truth) << " %, bounded " << voe(bounded, truth) << " %\n";
  EXPECT_GT(inOrgan(grown), size_t(200));  // the face is 24 x 16 voxels: at least a layer of it
  EXPECT_EQ(inOrgan(bounded), size_t(0));
  EXPECT_LT(voe(bounded, truth), 0.5 * voe(start, truth));  // the missed layer came back
}


// The piece-level bound (erasedBrighterHU): a liver block with a lobe of the
// same CT number on one side and an organ 5 HU brighter on the other (as the
// phantom's spleen: within the voxel-level noise, so without a bound the
// band grows it), both in the graph cut and both erased by the
// post-processing. keepErasedOut keeps both out; erasedBrighterHU 2 keeps
// only the organ out, so the band grows the lobe back as without a bound.
TEST(BoundaryRefinement, ErasedBrighterHUKeepsOnlyTheBrighterPieceOut) {
  const int nx = 72, ny = 40, nz = 24;
  auto rows = [](double y, double z) { return y > 7.5 && y < 31.5 && z > 3.5 && z < 19.5; };
  auto lobe = [&](double x, double y, double z) { return x > 7.5 && x < 17.5 && rows(y, z); };
  auto liver = [&](double x, double y, double z) { return x > 17.5 && x < 43.5 && rows(y, z); };
  auto organ = [&](double x, double y, double z) { return x > 43.5 && x < 61.5 && rows(y, z); };
  const auto ct = partialVolumeCT(nx, ny, nz, [&](double x, double y, double z) {
    return organ(x, y, z) ? 105.0 : liver(x, y, z) || lobe(x, y, z) ? 100.0 : -100.0;
  }, 10.0);
  const Mask organMask = maskOf(nx, ny, nz, [&](int x, int y, int z) { return organ(x, y, z); });
  const Mask lobeMask = maskOf(nx, ny, nz, [&](int x, int y, int z) { return lobe(x, y, z); });
  const Mask start = maskOf(nx, ny, nz, [&](int x, int y, int z) { return liver(x, y, z); });
  Mask cut = start;
  for (size_t i = 0; i < cut.size(); ++i) cut.data[i] |= organMask.data[i] | lobeMask.data[i];
  RefinementParameters p;
  p.enabled = p.twoSided = p.splitForeign = true;
  p.localRadiusMM = 2.5;
  p.edgeStopSigma = 3;
  Mask free = start, all = start, bright = start;
  refineBoundary(ct, free, p, 2, nullptr, &cut);
  p.erasedBrighterHU = 2;
  refineBoundary(ct, bright, p, 2, nullptr, &cut);
  p.erasedBrighterHU = 0;
  p.keepErasedOut = true;
  refineBoundary(ct, all, p, 2, nullptr, &cut);
  auto in = [](const Mask& m, const Mask& part) {
    size_t n = 0;
    for (size_t i = 0; i < m.size(); ++i) n += m.data[i] && part.data[i];
    return n;
  };
  std::cout << "organ / lobe voxels grown: no bound " << in(free, organMask) << " / " << in(free, lobeMask)
            << ", keepErasedOut " << in(all, organMask) << " / " << in(all, lobeMask) << ", erasedBrighterHU 2 "
            << in(bright, organMask) << " / " << in(bright, lobeMask) << "\n";
  EXPECT_GT(in(free, organMask), size_t(200));  // the contact face is 24 x 16 voxels
  EXPECT_GT(in(free, lobeMask), size_t(200));
  EXPECT_EQ(in(all, lobeMask), size_t(0));
  EXPECT_EQ(in(bright, organMask), size_t(0));
  EXPECT_EQ(in(bright, lobeMask), in(free, lobeMask));
}

// A liver ball whose halves lie at 85 and 115 HU (s = 20 HU: a spread like
// the one noise and inhomogeneity give the 30 HU phantoms, 15.6 HU), a 3-voxel rim
// of 65 HU (stomach wall) in front of fat, the mask 2 voxels too large.
// t s = 2.5 s takes the rim (-35 HU) into the liver-like class, so it forms
// no foreign class and stays; with the class at most 20 HU wide
// (liverClassMaxHU) the rim is a soft class of its own and goes.
TEST(BoundaryRefinement, LiverClassMaxHUSeparatesARimWhenTheLiverSpreads) {
  auto r2 = [](double x, double y, double z) { return sq(x - 30) + sq(y - 30) + sq(z - 12); };
  const auto ct = partialVolumeCT(60, 60, 24, [&](double x, double y, double z) {
    return r2(x, y, z) <= 14 * 14 ? (x < 30 ? 85.0 : 115.0) : r2(x, y, z) <= 17 * 17 ? 65.0 : -100.0;
  }, 8.0);
  const Mask truth = maskOf(60, 60, 24, [&](int x, int y, int z) { return r2(x, y, z) <= 14 * 14; });
  const Mask start = maskOf(60, 60, 24, [&](int x, int y, int z) { return r2(x, y, z) <= 16 * 16; });
  RefinementParameters p;
  p.enabled = p.twoSided = p.splitForeign = true;
  p.localRadiusMM = 2.5;
  p.edgeStopSigma = 3;
  Mask wide = start, capped = start;
  RefinementInfo info;
  refineBoundary(ct, wide, p, 2, &info);
  p.liverClassMaxHU = 20;
  refineBoundary(ct, capped, p, 2);
  std::cout << "s " << info.sigma << " HU; VOE before " << voe(start, truth) << " %, t s wide " << voe(wide, truth)
            << " %, capped at 20 HU " << voe(capped, truth) << " %\n";
  EXPECT_GT(2.5 * info.sigma, 35.0);  // the rim lies inside the uncapped class
  EXPECT_GT(voe(wide, truth), 20.0);
  EXPECT_LT(voe(capped, truth), 0.5 * voe(wide, truth));
}


// liverClassTissueMM: the cap narrows only the noise part of s. Noisy case:
// an even liver ball (100 HU, noise 40) behind a 75 HU rim the mask includes;
// s is noise, the smoothed liver hardly spreads, the cap applies and the
// result is the plain cap's. Tissue case: a quiet liver whose level rises
// 65 -> 135 HU along x (enhancement), the mask exact; s is the liver's own
// spread, the plain cap makes its dark end a foreign class and cuts it away,
// with the tissue rule the class keeps t s and the result is the uncapped one.
TEST(BoundaryRefinement, LiverClassTissueMMCapsOnlyTheNoise) {
  auto r2 = [](double x, double y, double z) { return sq(x - 32) + sq(y - 32) + sq(z - 16); };
  RefinementParameters p;
  p.enabled = p.twoSided = p.splitForeign = true;
  p.localRadiusMM = 2.5;
  p.edgeStopSigma = 3;
  auto run = [&](const Volume<float>& ct, const Mask& start, double capHU, double tissueMM, RefinementInfo* info) {
    RefinementParameters q = p;
    q.liverClassMaxHU = capHU;
    q.liverClassTissueMM = tissueMM;
    Mask m = start;
    refineBoundary(ct, m, q, 2, info);
    return m;
  };
  const Mask truth = maskOf(64, 64, 32, [&](int x, int y, int z) { return r2(x, y, z) <= 18 * 18; });

  const auto noisy = partialVolumeCT(64, 64, 32, [&](double x, double y, double z) {
    return r2(x, y, z) <= 18 * 18 ? 100.0 : r2(x, y, z) <= 21 * 21 ? 75.0 : -100.0;
  }, 40.0);
  const Mask tooLarge = maskOf(64, 64, 32, [&](int x, int y, int z) { return r2(x, y, z) <= 20 * 20; });
  RefinementInfo noise;
  const Mask nWide = run(noisy, tooLarge, 0, 0, nullptr), nCap = run(noisy, tooLarge, 20, 0, nullptr),
             nTissue = run(noisy, tooLarge, 20, 3, &noise);

  const auto ramp = partialVolumeCT(64, 64, 32, [&](double x, double y, double z) {
    return r2(x, y, z) <= 18 * 18 ? 65.0 + 70.0 * (x - 14) / 36 : -100.0;
  }, 5.0);
  RefinementInfo tissue;
  const Mask tWide = run(ramp, truth, 0, 0, nullptr), tCap = run(ramp, truth, 20, 0, nullptr),
             tTissue = run(ramp, truth, 20, 3, &tissue);

  std::cout << "noisy: s " << noise.sigma << " tissue " << noise.tissueSigma << " half " << noise.liverHalfWidth
            << "; VOE t s " << voe(nWide, truth) << " %, cap " << voe(nCap, truth) << " %, cap + tissue "
            << voe(nTissue, truth) << " %\nramp: s " << tissue.sigma << " tissue " << tissue.tissueSigma << " half "
            << tissue.liverHalfWidth << "; VOE t s " << voe(tWide, truth) << " %, cap " << voe(tCap, truth)
            << " %, cap + tissue " << voe(tTissue, truth) << " %\n";
  EXPECT_GT(2.5 * noise.sigma, 25.0);  // the rim lies inside the uncapped class
  EXPECT_LT(noise.tissueSigma, 0.5 * noise.sigma);
  EXPECT_DOUBLE_EQ(noise.liverHalfWidth, 20.0);
  EXPECT_EQ(nTissue.data, nCap.data);
  EXPECT_LT(voe(nCap, truth), voe(nWide, truth) - 2.0);

  EXPECT_GT(tissue.tissueSigma, 0.8 * tissue.sigma);
  EXPECT_DOUBLE_EQ(tissue.liverHalfWidth, 2.5 * tissue.sigma);  // not capped
  EXPECT_GT(voe(tCap, truth), voe(tWide, truth) + 3.0);
  EXPECT_LT(voe(tTissue, truth), voe(tWide, truth) + 0.5);
}

// A liver ball (100 HU) in fat (-100 HU) with partial volume, the mask
// exact. The in-plane smoothing pulls the ball's outer voxel layer 30-40 HU
// toward the fat, the ramp forms splitForeign's soft class and the layer is
// cut away; smoothed only over neighbours of a similar raw CT number
// (edgeStopSigma) the layer keeps the liver's level and stays.
TEST(BoundaryRefinement, EdgeStopKeepsTheOuterLayerAgainstFat) {
  auto r2 = [](double x, double y, double z) { return sq(x - 30) + sq(y - 30) + sq(z - 12); };
  const auto ct = partialVolumeCT(60, 60, 24, [&](double x, double y, double z) {
    return r2(x, y, z) <= 15 * 15 ? 100.0 : -100.0;
  }, 10.0);
  const Mask truth = maskOf(60, 60, 24, [&](int x, int y, int z) { return r2(x, y, z) <= 15 * 15; });
  RefinementParameters p;
  p.enabled = p.twoSided = p.splitForeign = true;
  p.localRadiusMM = 2.5;
  Mask plain = truth, stopped = truth;
  refineBoundary(ct, plain, p, 2);
  p.edgeStopSigma = 3;
  refineBoundary(ct, stopped, p, 2);
  std::cout << "VOE plain " << voe(plain, truth) << " %, edge-stopped " << voe(stopped, truth) << " %\n";
  EXPECT_GT(voe(plain, truth), 10.0);
  EXPECT_LT(voe(stopped, truth), 0.5 * voe(plain, truth));
}


// The row-wise y pass of smoothInPlane gives exactly the separable
// convolution with replicated borders, tap by tap in the same order.
TEST(BoundaryRefinement, SmoothInPlaneIsTheSeparableGaussianWithReplicatedBorders) {
  Volume<float> v(23, 17, 3, {0.7, 0.8, 2.0});
  for (size_t i = 0; i < v.size(); ++i) v.data[i] = float((i * 2654435761u) % 997) - 400.f;
  const double sigmaMM = 1.0;
  auto kernel = [&](double sigmaPx) {
    const int r = std::max(1, int(std::ceil(3 * sigmaPx)));
    std::vector<float> k(size_t(2 * r + 1));
    double sum = 0;
    for (int i = -r; i <= r; ++i) sum += k[size_t(i + r)] = float(std::exp(-0.5 * i * i / (sigmaPx * sigmaPx)));
    for (auto& x : k) x = float(x / sum);
    return k;
  };
  const auto kx = kernel(sigmaMM / v.spacing[0]), ky = kernel(sigmaMM / v.spacing[1]);
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  Volume<float> tmp = v, expected = v;
  for (int z = 0; z < v.nz; ++z)
    for (int y = 0; y < v.ny; ++y)
      for (int x = 0; x < v.nx; ++x) {
        float s = 0;
        for (int j = -rx; j <= rx; ++j) s += kx[size_t(j + rx)] * v.at(std::clamp(x + j, 0, v.nx - 1), y, z);
        tmp.at(x, y, z) = s;
      }
  for (int z = 0; z < v.nz; ++z)
    for (int y = 0; y < v.ny; ++y)
      for (int x = 0; x < v.nx; ++x) {
        float s = 0;
        for (int j = -ry; j <= ry; ++j) s += ky[size_t(j + ry)] * tmp.at(x, std::clamp(y + j, 0, v.ny - 1), z);
        expected.at(x, y, z) = s;
      }
  const auto got = smoothInPlane(v, sigmaMM, 2);
  for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(got.data[i], expected.data[i]) << "voxel " << i;
}

// The band, the local levels and the capacities are computed in parallel:
// the labels must not depend on the thread count.
TEST(BoundaryRefinement, SameLabelsOnAnyThreadCount) {
  auto r2 = [](double x, double y, double z) { return sq(x - 20) + sq(y - 22) + sq(z - 8); };
  const auto ct = partialVolumeCT(40, 44, 16, [&](double x, double y, double z) {
    return r2(x, y, z) <= 10 * 10 ? 100.0 : r2(x, y, z) <= 12 * 12 ? 50.0 : -100.0;
  }, 8.0);
  const Mask start = maskOf(40, 44, 16, [&](int x, int y, int z) { return r2(x, y, z) <= 11.5 * 11.5; });
  RefinementParameters p;
  p.enabled = p.twoSided = p.splitForeign = true;
  p.localRadiusMM = 2.5;
  Mask one = start, three = start;
  refineBoundary(ct, one, p, 1);
  refineBoundary(ct, three, p, 3);
  EXPECT_NE(countNonZero(one), countNonZero(start));  // the refinement did something
  EXPECT_EQ(one.data, three.data);
}
