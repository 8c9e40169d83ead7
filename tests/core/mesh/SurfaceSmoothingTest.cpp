// Volume-keeping smoothing: a noisy sphere gets smoother and keeps its volume.
#include <random>

#include <gtest/gtest.h>

#include "SurfaceShapes.h"
#include "mesh/MeshTopology.h"
#include "mesh/SurfaceSmoothing.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

vtkSmartPointer<vtkPolyData> noisySphere() {
  TriangleSoup s = soupFromPolyData(sphere(10, 64, 32));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.3, 0.3); // 3 % of the radius
  for (auto& p : s.points) {
    const double f = 1 + noise(rng) / 10;
    for (auto& x : p) x *= f;
  }
  return fromSoup(s);
}

/// Standard deviation of the vertex radii (0 on a perfect sphere).
double radialSpread(vtkPolyData* mesh) {
  double sum = 0, sq = 0;
  const vtkIdType n = mesh->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    mesh->GetPoint(i, p);
    const double r = std::hypot(p[0], p[1], p[2]);
    sum += r;
    sq += r * r;
  }
  return std::sqrt(sq / n - (sum / n) * (sum / n));
}

} // namespace

TEST(SurfaceSmoothing, WindowedSincKeepsVolumeWithinOnePercent) {
  auto input = noisySphere();
  SmoothingOptions options;
  options.restoreVolume = false; // the filter on its own
  SmoothingReport report;
  auto out = smoothSurface(input, options, &report);
  const double v0 = volumeOf(input), v1 = volumeOf(out);
  EXPECT_LT(std::abs(v1 - v0) / v0, 0.01) << "volume " << v0 << " -> " << v1;
  EXPECT_NEAR(report.filterVolumeChange, (v1 - v0) / v0, 1e-12);
  EXPECT_LT(radialSpread(out), 0.5 * radialSpread(input));
}

TEST(SurfaceSmoothing, RestoreMakesVolumeExact) {
  auto input = noisySphere();
  SmoothingReport report;
  auto out = smoothSurface(input, {}, &report);
  EXPECT_NEAR(volumeOf(out), volumeOf(input), 1e-9 * volumeOf(input));
  EXPECT_NEAR(report.volumeAfter, report.volumeBefore, 1e-9 * report.volumeBefore);
  // Only positions move: same points in the same order, same triangles.
  EXPECT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
  EXPECT_EQ(out->GetNumberOfPolys(), input->GetNumberOfPolys());
  const MeshTopology t = analyzeTopology(out);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
}

TEST(SurfaceSmoothing, RejectsBadParameters) {
  SmoothingOptions bad;
  bad.passBand = 0;
  EXPECT_THROW(smoothSurface(sphere(), bad), std::invalid_argument);
  vtkNew<vtkPolyData> empty;
  EXPECT_THROW(smoothSurface(empty), std::invalid_argument);
}
