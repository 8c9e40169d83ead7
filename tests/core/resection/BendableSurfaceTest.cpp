// Bendable resection surface: handle grids on a plane, the spline through
// the handles, and the volumes it splits off a ball.
#include <cmath>

#include <gtest/gtest.h>
#include <vtkMassProperties.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>

#include "mapping/TriMesh.h"
#include "resection/BendableResectionSurface.h"
#include "resection/VirtualResection.h"

using namespace hepatica;

namespace {

constexpr double kRadius = 50;

PlacedMask ball(double spacing) {
  PlacedMask g = gridCovering({-kRadius, kRadius, -kRadius, kRadius, -kRadius, kRadius}, spacing, 2 * spacing);
  for (int k = 0; k < g.mask.nz; ++k)
    for (int j = 0; j < g.mask.ny; ++j)
      for (int i = 0; i < g.mask.nx; ++i) {
        const Vec3 p = g.position(i, j, k);
        g.mask.at(i, j, k) = std::hypot(p[0], p[1], p[2]) <= kRadius;
      }
  return g;
}

TriMesh sphereMesh() {
  vtkNew<vtkSphereSource> s;
  s->SetRadius(kRadius);
  s->SetThetaResolution(60);
  s->SetPhiResolution(60);
  vtkNew<vtkTriangleFilter> t;
  t->SetInputConnection(s->GetOutputPort());
  t->Update();
  return fromPolyData(t->GetOutput());
}

double capML(double h) { return M_PI * h * h * (3 * kRadius - h) / 3 / 1000; }

std::vector<Vec3> moved(std::vector<Vec3> handles, const std::function<double(size_t)>& dz) {
  for (size_t i = 0; i < handles.size(); ++i) handles[i][2] += dz(i);
  return handles;
}

} // namespace

TEST(BendableSurface, HandlesStartFlatOnThePlaneOverTheLiver) {
  const Plane plane{{0, 0, 20.5}, {0, 0, 1}};
  const std::vector<Vec3> h = handleGridOnPlane(plane, sphereMesh(), 4);
  ASSERT_EQ(h.size(), 16u);
  double extent = 0;
  for (const Vec3& p : h) {
    EXPECT_NEAR(p[2], 20.5, 1e-9);
    extent = std::max(extent, std::max(std::abs(p[0]), std::abs(p[1])));
  }
  EXPECT_NEAR(extent, 0.8 * kRadius, 0.01 * kRadius); // 10 % in from the outline on each side
  EXPECT_THROW(handleGridOnPlane(plane, sphereMesh(), 1), std::invalid_argument);
}

TEST(BendableSurface, AFlatHandleGridGivesThePlaneResult) {
  const PlacedMask b = ball(1.0);
  const Plane plane{{0, 0, 20.5}, {0, 0, 1}};
  const std::vector<Vec3> handles = handleGridOnPlane(plane, sphereMesh(), 3);
  for (ResectedSide side : {ResectedSide::Smaller, ResectedSide::Positive, ResectedSide::Negative}) {
    const VirtualResection flat = resectBySurface(b, ResectionSurface::throughPoints(handles, plane.normal), side);
    const VirtualResection planar = resectBySurface(b, ResectionSurface::fromPlane(plane), side);
    EXPECT_EQ(flat.parts.mask.data, planar.parts.mask.data);
  }
  // The orientation keeps "the side the normal points to" when the fitted normal comes out reversed.
  const VirtualResection down = resectBySurface(b, ResectionSurface::throughPoints(handles, {0, 0, -1}), ResectedSide::Positive);
  EXPECT_NEAR(down.volumes.remnantML, capML(kRadius - 20.5), 0.02 * capML(kRadius - 20.5));
}

TEST(BendableSurface, LiftingEveryHandleMovesTheCut) {
  const PlacedMask b = ball(1.0);
  const std::vector<Vec3> handles = moved(handleGridOnPlane({{0, 0, 0}, {0, 0, 1}}, sphereMesh(), 3), [](size_t) { return 20.5; });
  const VirtualResection r = resectBySurface(b, ResectionSurface::throughPoints(handles, {0, 0, 1}), ResectedSide::Positive);
  EXPECT_NEAR(r.volumes.resectedML, capML(kRadius - 20.5), 0.02 * capML(kRadius - 20.5));
}

TEST(BendableSurface, AnOddBendThroughTheCentreHalvesTheBall) {
  // Left column +15 mm, right column -15 mm: the handles (and so the spline)
  // are symmetric under the half-turn about the middle column, which swaps
  // the two sides of the ball: each is half of it, however the cut bends.
  const PlacedMask b = ball(1.0);
  const ResectionSurface frame = ResectionSurface::fromPlane({{0, 0, 0}, {0, 0, 1}});
  std::vector<Vec3> handles = handleGridOnPlane({{0, 0, 0}, {0, 0, 1}}, sphereMesh(), 3);
  for (size_t i = 0; i < handles.size(); ++i) handles[i][2] += 15.0 * (1 - int(i % 3));
  const ResectionSurface bent = ResectionSurface::throughPoints(handles, {0, 0, 1});
  for (const Vec3& h : handles) EXPECT_NEAR(bent.height(h), 0, 1e-9);
  const VirtualResection r = resectBySurface(b, bent, ResectedSide::Positive);
  const double half = 2.0 / 3.0 * M_PI * std::pow(kRadius, 3) / 1000;
  EXPECT_NEAR(r.volumes.resectedML, half, 0.01 * half);
  EXPECT_NEAR(r.volumes.remnantML, half, 0.01 * half);
  // ... and it is not the plane: the bend moves a sizeable share of voxels across.
  const VirtualResection planar = resectBySurface(b, frame, ResectedSide::Positive);
  size_t differ = 0;
  for (size_t v = 0; v < r.parts.mask.size(); ++v) differ += r.parts.mask.data[v] != planar.parts.mask.data[v];
  EXPECT_GT(double(differ) * b.voxelML(), 0.1 * half);
}

TEST(BendableSurface, ABumpRemovesTheVolumeUnderIt) {
  // Centre handle of a 3 x 3 grid up 15 mm: the resected (upper) side loses
  // the ball's volume between the plane and the bent surface, integrated
  // here column by column on a 0.25 mm grid.
  const PlacedMask b = ball(1.0);
  std::vector<Vec3> handles = handleGridOnPlane({{0, 0, 0.5}, {0, 0, 1}}, sphereMesh(), 3);
  handles[4][2] += 15;
  const ResectionSurface bent = ResectionSurface::throughPoints(handles, {0, 0, 1});
  double under = 0; // ml between z = 0.5 and the surface, inside the ball
  const double step = 0.25;
  for (double x = -kRadius + step / 2; x < kRadius; x += step)
    for (double y = -kRadius + step / 2; y < kRadius; y += step) {
      const double r2 = kRadius * kRadius - x * x - y * y;
      if (r2 <= 0) continue;
      const double top = std::sqrt(r2), surfaceZ = 0.5 - bent.height({x, y, 0.5}) + 0.0;
      const double lo = std::max(std::min(0.5, surfaceZ), -top), hi = std::min(std::max(0.5, surfaceZ), top);
      if (hi > lo) under += (surfaceZ > 0.5 ? 1 : -1) * (hi - lo) * step * step / 1000;
    }
  ASSERT_GT(under, 5.0); // a real bump, not a rounding error
  const VirtualResection r = resectBySurface(b, bent, ResectedSide::Positive);
  const double expected = capML(kRadius - 0.5) - under;
  EXPECT_NEAR(r.volumes.resectedML, expected, 0.01 * expected);
}

TEST(BendableSurface, TheMeshFollowsTheSurfaceInsideTheBox) {
  const Bounds box{-50, 50, -40, 40, -30, 30};
  const ResectionSurface flat = ResectionSurface::fromPlane({{0, 0, 0}, {0, 0, 1}});
  vtkSmartPointer<vtkPolyData> m = resectionSurfaceMesh(flat, box, 32, 2.0);
  vtkNew<vtkMassProperties> area;
  area->SetInputData(m);
  area->Update();
  EXPECT_NEAR(area->GetSurfaceArea(), 104.0 * 84.0, 0.001 * 104 * 84); // the box's section, margin included
  std::vector<Vec3> handles = handleGridOnPlane({{0, 0, 0}, {0, 0, 1}}, sphereMesh(), 3);
  handles[4][2] += 12;
  const ResectionSurface bent = ResectionSurface::throughPoints(handles, {0, 0, 1});
  m = resectionSurfaceMesh(bent, box, 48, 2.0);
  ASSERT_GT(m->GetNumberOfPolys(), 1000);
  double maxHeight = 0, peak = -1e9;
  for (vtkIdType i = 0; i < m->GetNumberOfPoints(); ++i) {
    double p[3];
    m->GetPoint(i, p);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a], box[2 * a] - 2.0 - 1e-6);
      EXPECT_LE(p[a], box[2 * a + 1] + 2.0 + 1e-6);
    }
    maxHeight = std::max(maxHeight, std::abs(bent.height({p[0], p[1], p[2]})));
    peak = std::max(peak, p[2]);
  }
  EXPECT_LT(maxHeight, 0.2); // grid points lie on it; clipped edges are linear between them
  EXPECT_NEAR(peak, 12.0, 0.3);
}

TEST(BendableSurface, HandlesAboveOneAnotherAreRefused) {
  std::vector<Vec3> handles = handleGridOnPlane({{0, 0, 0}, {0, 0, 1}}, sphereMesh(), 3);
  handles[5] = {handles[4][0], handles[4][1], handles[4][2] + 10};
  EXPECT_THROW(ResectionSurface::throughPoints(handles, {0, 0, 1}), std::invalid_argument);
}
