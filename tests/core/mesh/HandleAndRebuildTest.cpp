// The repair's two fallbacks for what it refused before session 8, on
// generated shapes with known answers: handles cut along their shortest
// loop (a thin torus), a long handle refused, and surfaces rebuilt from a
// winding-number voxelisation (a fold through itself, a hollow ball, loose
// pieces).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include <vtkPolyData.h>

#include "SurfaceShapes.h"
#include "mesh/HandleCutting.h"
#include "mesh/MeshRepair.h"
#include "mesh/VolumetricRebuild.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Length of a regular n-gon inscribed in a circle of radius r.
double polygonPerimeter(int n, double r) { return 2 * n * r * std::sin(kPi / n); }

/// Solid angle of triangle abc seen from p (van Oosterom and Strackee).
double solidAngle(const std::array<double, 3>& p, const std::array<double, 3>& a, const std::array<double, 3>& b,
                  const std::array<double, 3>& c) {
  double x[3][3];
  const std::array<double, 3>* v[3] = {&a, &b, &c};
  double len[3];
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) x[i][k] = (*v[i])[k] - p[k];
    len[i] = std::sqrt(x[i][0] * x[i][0] + x[i][1] * x[i][1] + x[i][2] * x[i][2]);
  }
  const double det = x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) -
                     x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) +
                     x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]);
  auto dot = [&](int i, int j) { return x[i][0] * x[j][0] + x[i][1] * x[j][1] + x[i][2] * x[j][2]; };
  const double denominator = len[0] * len[1] * len[2] + dot(0, 1) * len[2] + dot(0, 2) * len[1] + dot(1, 2) * len[0];
  return 2 * std::atan2(det, denominator);
}

/// Monte-Carlo volume of {generalised winding number >= 1/2} (Jacobson et
/// al. 2013), independent of the voxel code under test.
double windingVolume(const TriangleSoup& s, int samples) {
  std::array<double, 3> lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  for (const auto& p : s.points)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0;
  for (int i = 0; i < samples; ++i) {
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = lo[k] + u(rng) * (hi[k] - lo[k]);
    double w = 0;
    for (const auto& t : s.triangles)
      w += solidAngle(p, s.points[size_t(t[0])], s.points[size_t(t[1])], s.points[size_t(t[2])]);
    if (w / (4 * kPi) >= 0.5) ++inside;
  }
  return double(inside) / samples * (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
}

TriangleSoup joined(const TriangleSoup& a, const TriangleSoup& b) {
  TriangleSoup s = a;
  const auto offset = std::int64_t(s.points.size());
  s.points.insert(s.points.end(), b.points.begin(), b.points.end());
  for (auto t : b.triangles) s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return s;
}

/// Two spheres (radius 10, centres 10 apart on x) as ONE closed surface that
/// passes through itself: each loses the cap of its pole inside the other
/// (15 degrees), and a tube inside the lens joins the two rims. Its inside,
/// counted as the union of the folds, is the union of the two balls.
TriangleSoup spheresFoldedIntoOne() {
  const int theta = 48, phi = 24;
  auto ring = [&](double cx, double sign, int k) { // latitude ring k (from the pole facing the other ball)
    std::vector<std::array<double, 3>> r;
    const double a = kPi * k / phi;
    for (int i = 0; i < theta; ++i) {
      const double b = 2 * kPi * i / theta;
      r.push_back({cx + sign * 10 * std::cos(a), 10 * std::sin(a) * std::cos(b), 10 * std::sin(a) * std::sin(b)});
    }
    return r;
  };
  TriangleSoup s;
  // Rings 1..phi-1 of each ball plus its far pole; ring 1 (15 degrees) is the rim.
  auto addBall = [&](double cx, double sign) {
    const auto first = std::int64_t(s.points.size());
    for (int k = 1; k < phi; ++k)
      for (const auto& p : ring(cx, sign, k)) s.points.push_back(p);
    const auto pole = std::int64_t(s.points.size());
    s.points.push_back({cx - sign * 10, 0, 0});
    auto at = [&](int k, int i) { return first + std::int64_t((k - 1) * theta + (i % theta)); };
    for (int k = 1; k + 1 < phi; ++k)
      for (int i = 0; i < theta; ++i) {
        s.triangles.push_back({at(k, i), at(k + 1, i), at(k + 1, i + 1)});
        s.triangles.push_back({at(k, i), at(k + 1, i + 1), at(k, i + 1)});
      }
    for (int i = 0; i < theta; ++i) s.triangles.push_back({at(phi - 1, i), pole, at(phi - 1, i + 1)});
    if (sign < 0) // the mirrored ball: turn its faces back to agree with the first
      for (size_t f = s.triangles.size() - size_t(theta) * (2 * phi - 3); f < s.triangles.size(); ++f)
        std::swap(s.triangles[f][1], s.triangles[f][2]);
    return first; // its rim: the first theta points
  };
  const std::int64_t a = addBall(0, +1), b = addBall(10, -1);
  // The tube from A's rim (x = 9.66) to B's (x = 0.34), same angles.
  for (int i = 0; i < theta; ++i) {
    const std::int64_t a0 = a + i, a1 = a + (i + 1) % theta, b0 = b + i, b1 = b + (i + 1) % theta;
    s.triangles.push_back({a0, a1, b1});
    s.triangles.push_back({a0, b1, b0});
  }
  return s;
}

} // namespace

TEST(HandleCutting, ShortestLoopOfAThinTorusGoesRoundTheTube) {
  // Ring 20, tube 2 (24 vertices round it): the meridian, 12.5 mm, against
  // 113 mm round the hole.
  const TriangleSoup s = soupFromPolyData(torus(20, 2, 48, 24));
  const HandleLoop loop = shortestHandleLoop(s);
  // The meridian ring of edges, or a loop a hair shorter that cuts one corner
  // through a diagonal where the tube's inner side is most tightly meshed.
  EXPECT_LE(loop.length, polygonPerimeter(24, 2) + 1e-9);
  EXPECT_GT(loop.length, 0.99 * polygonPerimeter(24, 2));
  EXPECT_GE(loop.vertices.size(), 22u);
  EXPECT_LE(loop.vertices.size(), 24u);
  for (auto v : loop.vertices) { // on one meridian: all at distance 2 from the ring circle
    const auto& p = s.points[size_t(v)];
    EXPECT_NEAR(std::hypot(std::hypot(p[0], p[1]) - 20, p[2]), 2, 1e-6);
  }
  EXPECT_TRUE(shortestHandleLoop(soupFromPolyData(sphere())).vertices.empty()) << "a sphere has no handle";
}

TEST(HandleCutting, SampledBasePointsFindALoopAsShortWithinOnePercent) {
  const TriangleSoup s = soupFromPolyData(torus(20, 2, 48, 24));
  const double exact = shortestHandleLoop(s).length, sampled = shortestHandleLoop(s, 50).length;
  EXPECT_GE(sampled, exact - 1e-9);
  EXPECT_LT(sampled, 1.01 * exact);
}

TEST(MeshRepair, ThinTorusBecomesGenusZeroWithOneHandleCut) {
  auto input = torus(20, 2, 48, 24);
  MeshRepairOptions cut;
  cut.cutHandles = true;
  const MeshRepairResult r = repairMesh(input, cut);
  const MeshTopology t = analyzeTopology(r.mesh);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus(), 0);
  ASSERT_EQ(r.report.handleLoopLengths.size(), 1u);
  EXPECT_NEAR(r.report.handleLoopLengths[0], polygonPerimeter(24, 2), 0.01 * polygonPerimeter(24, 2));
  EXPECT_EQ(r.report.selfIntersectionsRemaining, 0u);
  // A bent tube with two caps: the torus less the band cut round the tube
  // (one ring of faces either side of the loop, 2 of the 48 steps), refilled.
  const double torusVolume = 2 * kPi * kPi * 20 * 2 * 2;
  EXPECT_NEAR(volumeOf(r.mesh), torusVolume, 0.1 * torusVolume);
  EXPECT_LT(r.report.distanceToInput.maxAtoB, 2.0) << "the caps lie inside the tube";
  const auto fixes = ::testing::PrintToString(r.report.fixes());
  EXPECT_NE(fixes.find("1 handle cut"), std::string::npos) << fixes;
}

TEST(MeshRepair, HandleLongerThanTheLimitIsRefusedWithItsLoop) {
  // torus(): tube radius 12, loop 75 mm, over the 60 mm default.
  MeshRepairOptions cut;
  cut.cutHandles = true;
  try {
    repairMesh(torus(), cut);
    FAIL() << "a long handle was cut";
  } catch (const MeshRepairRefused& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("genus 1"), std::string::npos) << m;
    EXPECT_NE(m.find("60 mm limit"), std::string::npos) << m;
    EXPECT_NEAR(e.report.refusedHandleLoopLength, polygonPerimeter(24, 12), 0.01 * polygonPerimeter(24, 12));
    EXPECT_TRUE(e.report.handleLoopLengths.empty());
  }
  MeshRepairOptions longer = cut;
  longer.maxHandleLoopLength = 80;
  EXPECT_EQ(repairMesh(torus(), longer).report.handleLoopLengths.size(), 1u);
  EXPECT_THROW(repairMesh(torus(20, 2, 48, 24)), MeshRepairRefused) << "handles are cut only when asked";
}

TEST(VolumetricRebuild, SphereKeepsItsVolumeAndShape) {
  const TriangleSoup s = soupFromPolyData(sphere(10, 64, 32));
  VolumetricRebuildReport report;
  const TriangleSoup rebuilt = volumetricRebuild(s, {}, report);
  EXPECT_LE(report.voxelSize, 1.0);
  EXPECT_NEAR(signedVolume(rebuilt), signedVolume(s), 0.02 * signedVolume(s));
  const SurfaceDistance d = surfaceDistance(rebuilt, s);
  EXPECT_LT(d.maxAtoB, report.voxelSize);
  EXPECT_LT(d.hausdorff(), report.voxelSize);
  EXPECT_EQ(report.pieces, 1u);
}

TEST(VolumetricRebuild, HollowBallIsFilledAndLoosePiecesDropped) {
  // Outer sphere r 10 facing out, inner r 5 facing in: a shell with a cavity;
  // and a separate small ball far away.
  TriangleSoup inner = soupFromPolyData(sphere(5, 48, 24));
  for (auto& t : inner.triangles) std::swap(t[1], t[2]);
  const double far[3] = {40, 0, 0};
  const TriangleSoup s = joined(joined(soupFromPolyData(sphere(10, 64, 32)), inner),
                                soupFromPolyData(sphere(3, 32, 16, far)));
  VolumetricRebuildReport report;
  const TriangleSoup rebuilt = volumetricRebuild(s, {}, report);
  EXPECT_EQ(report.pieces, 2u);
  EXPECT_GT(report.droppedVoxels, 0u);
  EXPECT_GT(report.filledCavityVoxels, 0u);
  const double ball = 4.0 / 3.0 * kPi * 1000;
  EXPECT_NEAR(signedVolume(rebuilt), ball, 0.03 * ball) << "the cavity is filled, the far ball dropped";
  EXPECT_EQ(analyzeTopology(polyDataFromSoup(rebuilt)).components, 1u);
}

TEST(VolumetricRebuild, ClosingFillsANarrowGap) {
  // Two balls 1 mm apart: closing with a 1 mm cube joins them into one piece.
  const double left[3] = {-5.5, 0, 0}, right[3] = {5.5, 0, 0};
  const TriangleSoup s = joined(soupFromPolyData(sphere(5, 48, 24, left)), soupFromPolyData(sphere(5, 48, 24, right)));
  VolumetricRebuildOptions open, closed;
  closed.closingRadius = 1.0;
  VolumetricRebuildReport a, b;
  volumetricRebuild(s, open, a);
  volumetricRebuild(s, closed, b);
  EXPECT_EQ(a.pieces, 2u);
  EXPECT_EQ(b.pieces, 1u);
  EXPECT_GT(b.closedVoxels, 0u);
}

TEST(MeshRepair, SurfaceFoldedThroughItselfIsRebuiltAsTheUnion) {
  TriangleSoup s = spheresFoldedIntoOne();
  auto input = fromSoup(s);
  const MeshTopology t0 = analyzeTopology(input);
  ASSERT_TRUE(t0.closed());
  ASSERT_EQ(t0.genus(), 0);
  ASSERT_GT(findSurfaceDefects(input).selfIntersections, 0);
  MeshRepairOptions asked;
  asked.alwaysRebuild = asked.cutHandles = true; // the cut-and-refill repair (autorefinement) would also do here
  const MeshRepairResult r = repairMesh(input, asked);
  EXPECT_TRUE(r.report.volumetricRebuild);
  const MeshTopology t = analyzeTopology(r.mesh);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
  EXPECT_EQ(r.report.selfIntersectionsRemaining, 0u);
  const double ball = 4.0 / 3.0 * kPi * 1000, lens = kPi * (4 * 10 + 10) * (2 * 10 - 10) * (2 * 10 - 10) / 12.0;
  EXPECT_NEAR(r.report.volume, 2 * ball - lens, 0.03 * (2 * ball - lens)) << "the union of the two balls";
  // The rebuilt surface lies on the input's outer sheets (the inner ones,
  // inside the other ball, are gone: input-to-output distances are larger).
  EXPECT_LT(r.report.distanceToInput.maxAtoB, 2 * r.report.voxelSize);
  EXPECT_GT(r.report.distanceToInput.maxBtoA, 5.0);
}

TEST(MeshRepair, LargeFoldIsRebuiltVolumetricallyOrRefused) {
  // Push a whole cap through the opposite side: cutting it out loses far more than 3 %.
  TriangleSoup s = soupFromPolyData(sphere());
  for (auto& p : s.points)
    if (p[2] > 5.0) p[2] -= 16.0;
  auto input = fromSoup(s);
  try {
    repairMesh(input);
    FAIL() << "a large fold was cut out silently";
  } catch (const MeshRepairRefused& e) {
    EXPECT_NE(std::string(e.what()).find("of the area"), std::string::npos) << e.what();
    EXPECT_GT(e.report.areaLossOfCut, 0.03);
  }
  MeshRepairOptions fallbacks;
  fallbacks.volumetricFallback = fallbacks.cutHandles = true;
  const MeshRepairResult r = repairMesh(input, fallbacks);
  EXPECT_TRUE(r.report.volumetricRebuild);
  EXPECT_GT(r.report.areaLossOfCut, 0.03);
  const MeshTopology t = analyzeTopology(r.mesh);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
  EXPECT_EQ(r.report.selfIntersectionsRemaining, 0u);
  // The union of the folds, measured independently by solid angles.
  const double expected = windingVolume(s, 20000);
  std::cout << "folded cap: rebuilt volume " << r.report.volume << ", union by solid angles " << expected
            << ", handles cut " << r.report.handleLoopLengths.size() << "\n";
  EXPECT_LT(r.report.distanceToInput.meanAtoB, r.report.voxelSize) << "the rebuilt surface lies on the input's sheets";
  const auto fixes = ::testing::PrintToString(r.report.fixes());
  EXPECT_NE(fixes.find("voxelisation"), std::string::npos) << fixes;
}
