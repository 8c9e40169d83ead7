// Isotropic remeshing to a vertex count or an edge length: count within
// tolerance, closed, genus kept, volume kept.
#include <gtest/gtest.h>

#include <vtkPolyData.h>

#include "SurfaceShapes.h"
#include "mesh/IsotropicRemeshing.h"
#include "mesh/MeshTopology.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

double meanEdgeLength(vtkPolyData* mesh) {
  const TriangleSoup s = soupFromPolyData(mesh);
  double sum = 0;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) {
      const auto &a = s.points[size_t(t[e])], &b = s.points[size_t(t[(e + 1) % 3])];
      sum += std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    }
  return sum / (3.0 * s.triangles.size());
}

/// An ellipsoid (a sphere scaled 1 : 0.7 : 0.5), so the remesher has curvature variation.
vtkSmartPointer<vtkPolyData> ellipsoid() {
  TriangleSoup s = soupFromPolyData(sphere(60, 96, 48));
  for (auto& p : s.points) {
    p[1] *= 0.7;
    p[2] *= 0.5;
  }
  return fromSoup(s);
}

} // namespace

TEST(IsotropicRemeshing, TwelveThousandVerticesWithinFivePercent) {
  auto input = ellipsoid();
  RemeshReport report;
  auto out = remeshIsotropic(input, {}, &report);
  const MeshTopology t = analyzeTopology(out);
  EXPECT_NEAR(double(t.vertices), 12000.0, 600.0);
  EXPECT_EQ(report.vertices, t.vertices);
  EXPECT_TRUE(report.withinTolerance);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus(), 0);
  const double v0 = volumeOf(input), v1 = volumeOf(out);
  EXPECT_LT(std::abs(v1 - v0) / v0, 0.01) << v0 << " -> " << v1;
  EXPECT_GT(v1, 0); // orientation kept outward
}

TEST(IsotropicRemeshing, CoarserTargetAndEdgeLength) {
  auto input = ellipsoid();
  RemeshOptions byCount;
  byCount.targetVertices = 3000;
  RemeshReport report;
  auto out = remeshIsotropic(input, byCount, &report);
  EXPECT_NEAR(double(out->GetNumberOfPoints()), 3000.0, 150.0);
  RemeshOptions byLength;
  byLength.targetEdgeLength = 4.0;
  auto fixed = remeshIsotropic(input, byLength, &report);
  EXPECT_EQ(report.targetVertices, 0);
  EXPECT_NEAR(meanEdgeLength(fixed), 4.0, 0.6);
  EXPECT_TRUE(analyzeTopology(fixed).closed());
}

TEST(IsotropicRemeshing, TorusKeepsGenusOne) {
  RemeshOptions options;
  options.targetVertices = 4000;
  auto out = remeshIsotropic(torus(), options);
  const MeshTopology t = analyzeTopology(out);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 1);
}

TEST(IsotropicRemeshing, EdgeLengthFromArea) {
  // A unit-area patch of 1000 equilateral-triangle vertices.
  const double l = edgeLengthForVertexCount(1000.0, 1000);
  EXPECT_NEAR(2000 * std::sqrt(3.0) / 4 * l * l, 1000.0, 1e-9);
}

TEST(IsotropicRemeshing, OpenSurfaceIsRefused) {
  TriangleSoup s = soupFromPolyData(sphere());
  s.triangles.resize(s.triangles.size() - 10);
  EXPECT_THROW(remeshIsotropic(fromSoup(s)), std::invalid_argument);
  RemeshOptions bad;
  bad.targetVertices = 0;
  EXPECT_THROW(remeshIsotropic(sphere(), bad), std::invalid_argument);
}
