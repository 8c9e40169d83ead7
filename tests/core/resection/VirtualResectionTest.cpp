// Virtual resection: known volumes of plane splits of a ball, tumour
// exclusion from the FLRV, segment selections, curve surfaces.
#include <cmath>

#include <gtest/gtest.h>

#include "SyntheticLiver.h"
#include "resection/VirtualResection.h"

using namespace hepatica;

namespace {

PlacedMask ball(double radius, double spacing, const Vec3& c = {0, 0, 0}, const PlacedMask* onGrid = nullptr) {
  PlacedMask g = onGrid ? *onGrid : gridCovering({-radius, radius, -radius, radius, -radius, radius}, spacing, 2 * spacing);
  for (int k = 0; k < g.mask.nz; ++k)
    for (int j = 0; j < g.mask.ny; ++j)
      for (int i = 0; i < g.mask.nx; ++i) {
        const Vec3 p = g.position(i, j, k);
        g.mask.at(i, j, k) = std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) <= radius;
      }
  return g;
}

double capML(double r, double h) { return M_PI * h * h * (3 * r - h) / 3 / 1000; }

} // namespace

TEST(VirtualResection, APlaneThroughABallSplitsKnownVolumes) {
  const PlacedMask b = ball(50, 1.0);
  const ResectionSurface plane = ResectionSurface::fromPlane({{0, 0, 20.5}, {0, 0, 1}}); // between voxel centres
  const VirtualResection r = resectBySurface(b, plane, ResectedSide::Smaller);
  const double whole = 4.0 / 3.0 * M_PI * 50 * 50 * 50 / 1000;
  EXPECT_NEAR(r.volumes.liverML, whole, 0.01 * whole);
  EXPECT_NEAR(r.volumes.resectedML, capML(50, 29.5), 0.02 * capML(50, 29.5));
  EXPECT_NEAR(r.volumes.remnantML + r.volumes.resectedML, r.volumes.liverML, 1e-6);
  EXPECT_NEAR(r.volumes.flrvML, r.volumes.remnantML, 1e-9); // no tumour
  EXPECT_NEAR(r.volumes.flrvPercent, 100 * r.volumes.remnantML / r.volumes.liverML, 1e-9);
  const VirtualResection big = resectBySurface(b, plane, ResectedSide::Negative);
  EXPECT_NEAR(big.volumes.resectedML, r.volumes.remnantML, 1e-9);
}

TEST(VirtualResection, TumoursAreLeftOutOfTheRemnantVolume) {
  const PlacedMask b = ball(50, 1.0);
  const PlacedMask tumour = ball(10, 1.0, {0, 0, -20}, &b); // in the remnant
  const VirtualResection r = resectBySurface(b, ResectionSurface::fromPlane({{0, 0, 20}, {0, 0, 1}}), ResectedSide::Positive,
                                             &tumour.mask);
  const double t = 4.0 / 3.0 * M_PI * 1000 / 1000;
  EXPECT_NEAR(r.volumes.tumourML, t, 0.05 * t);
  EXPECT_NEAR(r.volumes.flrvML, r.volumes.remnantML - r.volumes.tumourML, 1e-9);
  EXPECT_NEAR(r.volumes.flrvPercent, 100 * r.volumes.flrvML / (r.volumes.liverML - r.volumes.tumourML), 1e-9);
}

TEST(VirtualResection, AResectionThatDoesNotSplitIsRefused) {
  const PlacedMask b = ball(20, 1.0);
  EXPECT_THROW(resectBySurface(b, ResectionSurface::fromPlane({{0, 0, 40}, {0, 0, 1}}), ResectedSide::Positive),
               std::invalid_argument);
  PlacedMask segments = b; // everything is segment 5
  for (auto& v : segments.mask.data) v = v ? 5 : 0;
  EXPECT_THROW(resectSegments(b, segments, {2, 3}), std::invalid_argument);
  EXPECT_THROW(resectSegments(b, segments, {5}), std::invalid_argument);
}

TEST(VirtualResection, SegmentSelectionRemovesThoseSegments) {
  const PlacedMask b = ball(30, 1.0);
  PlacedMask segments = b;
  for (int k = 0; k < b.mask.nz; ++k)
    for (int j = 0; j < b.mask.ny; ++j)
      for (int i = 0; i < b.mask.nx; ++i)
        if (b.mask.at(i, j, k)) segments.mask.at(i, j, k) = b.position(i, j, k)[0] > 0 ? 2 : (b.position(i, j, k)[1] > 0 ? 3 : 6);
  size_t n23 = 0;
  for (uint8_t l : segments.mask.data) n23 += l == 2 || l == 3;
  const VirtualResection r = resectSegments(b, segments, parseSegmentList("II, iii"));
  EXPECT_NEAR(r.volumes.resectedML, double(n23) * b.voxelML(), 1e-9);
  EXPECT_EQ(parseSegmentList("2,8"), (std::vector<int>{2, 8}));
  EXPECT_THROW(parseSegmentList("IX"), std::invalid_argument);
}

TEST(VirtualResection, SurfaceThroughCurvesInterpolatesThem) {
  // Points on the paraboloid z = 0.01 (x^2 + y^2) - 10: the spline reproduces it between them.
  std::vector<Vec3> pts;
  for (int r = 1; r <= 4; ++r)
    for (int a = 0; a < 24; ++a) {
      const double x = 10.0 * r * std::cos(a * M_PI / 12), y = 10.0 * r * std::sin(a * M_PI / 12);
      pts.push_back({x, y, 0.01 * (x * x + y * y) - 10});
    }
  const ResectionSurface s = ResectionSurface::fromPoints(pts, 1e-3);
  for (const Vec3& p : {Vec3{15, 5, 0.01 * 250 - 10}, Vec3{-22, 13, 0.01 * (484 + 169) - 10}})
    EXPECT_NEAR(s.height(p), 0.0, 0.3);
  EXPECT_GT(std::abs(s.height({15, 5, 10})), 15.0);
  // A flat ring of points gives the plane split.
  std::vector<Vec3> ring;
  for (int a = 0; a < 36; ++a) ring.push_back({40 * std::cos(a * M_PI / 18), 40 * std::sin(a * M_PI / 18), 20.5});
  const PlacedMask b = ball(50, 1.0);
  const VirtualResection r = resectBySurface(b, ResectionSurface::fromPoints(ring), ResectedSide::Smaller);
  EXPECT_NEAR(r.volumes.resectedML, capML(50, 29.5), 0.02 * capML(50, 29.5));
  EXPECT_THROW(ResectionSurface::fromPoints({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}), std::invalid_argument);
}
