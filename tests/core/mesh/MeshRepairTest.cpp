// Repair of generated surfaces with known defects: holes, duplicate and
// degenerate faces, several components, flipped orientation, handles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Dense>
#include <vtkPolyData.h>

#include "SurfaceShapes.h"
#include "mesh/MeshRepair.h"

using namespace hepatica;
using namespace hepatica::test;

namespace {

/// The sphere without the faces whose centroid lies within `radius` of the north pole.
vtkSmartPointer<vtkPolyData> sphereWithHole(double holeRadius) {
  TriangleSoup s = soupFromPolyData(sphere());
  std::vector<std::array<std::int64_t, 3>> kept;
  for (const auto& t : s.triangles) {
    const auto c = centroid(s, t);
    if (std::hypot(c[0], c[1], c[2] - 10) > holeRadius) kept.push_back(t);
  }
  s.triangles = kept;
  return fromSoup(s);
}

void expectClosedGenusZero(const MeshRepairResult& r) {
  const MeshTopology t = analyzeTopology(r.mesh);
  EXPECT_TRUE(t.closed()) << t.boundaryEdges << " boundary, " << t.nonManifoldEdges << " non-manifold edges";
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus(), 0);
  EXPECT_EQ(t.eulerCharacteristic, 2);
  EXPECT_TRUE(r.report.closed);
  EXPECT_EQ(r.report.genus, 0);
  EXPECT_EQ(r.report.eulerCharacteristic, 2);
  EXPECT_GT(r.report.volume, 0);
}

/// The largest angle (degrees) between the normals of two faces sharing an edge.
double largestNormalTurn(const TriangleSoup& s) {
  std::map<std::pair<std::int64_t, std::int64_t>, size_t> faceOfEdge;
  auto normal = [&](size_t f) {
    const auto& t = s.triangles[f];
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = Eigen::Vector3d(s.points[size_t(t[k])].data());
    return Eigen::Vector3d((p[1] - p[0]).cross(p[2] - p[0]).normalized());
  };
  double largest = 0;
  for (size_t f = 0; f < s.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto a = s.triangles[f][k], b = s.triangles[f][(k + 1) % 3];
      const auto other = faceOfEdge.find({b, a});
      if (other == faceOfEdge.end()) {
        faceOfEdge[{a, b}] = f;
        continue;
      }
      const double c = std::clamp(normal(f).dot(normal(other->second)), -1.0, 1.0);
      largest = std::max(largest, std::acos(c) * 180 / M_PI);
    }
  return largest;
}

/// The sphere with its equatorial vertex at +x moved 2 mm along +y, past its
/// neighbour (edges are 1.3 mm): the faces on that side fold over onto the
/// ones beside them, as in the pleats of the shared 3Dircadb-20 export.
vtkSmartPointer<vtkPolyData> sphereWithFoldedVertex() {
  TriangleSoup s = soupFromPolyData(sphere());
  size_t v = 0;
  for (size_t i = 0; i < s.points.size(); ++i)
    if (s.points[i][0] > s.points[v][0] + 1e-9 || (std::abs(s.points[i][0] - s.points[v][0]) <= 1e-9 && std::abs(s.points[i][2]) < std::abs(s.points[v][2])))
      v = i;
  s.points[v][1] += 2.0;
  return fromSoup(s);
}

} // namespace

TEST(MeshRepair, FoldedOverFacesAreCutOutAndRefilled) {
  auto input = sphereWithFoldedVertex();
  ASSERT_GT(largestNormalTurn(soupFromPolyData(input)), 150.0);
  MeshRepairResult r = repairMesh(input);
  expectClosedGenusZero(r);
  EXPECT_GT(r.report.pleatFacesFound, 0u);
  EXPECT_GT(r.report.facesRemovedAroundDefects, 0u);
  EXPECT_LT(largestNormalTurn(soupFromPolyData(r.mesh)), 120.0);
  EXPECT_NE(::testing::PrintToString(r.report.fixes()).find("pleats"), std::string::npos)
      << ::testing::PrintToString(r.report.fixes());
  // Without the pleat cut the fold stays.
  MeshRepairOptions keep;
  keep.cutPleats = false;
  EXPECT_GT(largestNormalTurn(soupFromPolyData(repairMesh(input, keep).mesh)), 150.0);
}

TEST(MeshRepair, HonestSharpEdgesAreKept) {
  // A flat hexagonal bipyramid: well-shaped faces whose normals turn by 135
  // degrees across the rim, as on the sharp borders of coarse liver exports.
  TriangleSoup s;
  const double apothem = std::sqrt(3.0) / 2, height = apothem * std::tan(M_PI / 8);
  for (int k = 0; k < 6; ++k) s.points.push_back({std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0});
  s.points.push_back({0, 0, height});
  s.points.push_back({0, 0, -height});
  for (std::int64_t k = 0; k < 6; ++k) {
    s.triangles.push_back({k, (k + 1) % 6, 6});
    s.triangles.push_back({(k + 1) % 6, k, 7});
  }
  auto input = fromSoup(s);
  ASSERT_NEAR(largestNormalTurn(s), 135.0, 0.01);
  MeshRepairResult r = repairMesh(input);
  expectClosedGenusZero(r);
  EXPECT_FALSE(r.report.changed()) << ::testing::PrintToString(r.report.fixes());
  EXPECT_EQ(r.report.pleatFacesFound, 0u);
  EXPECT_EQ(r.report.outputFaces, 12u);
}

TEST(MeshRepair, CleanSphereIsUnchanged) {
  auto input = sphere();
  MeshRepairResult r = repairMesh(input);
  expectClosedGenusZero(r);
  EXPECT_FALSE(r.report.changed()) << ::testing::PrintToString(r.report.fixes());
  EXPECT_EQ(r.report.outputFaces, size_t(input->GetNumberOfPolys()));
  EXPECT_NEAR(r.report.volume, volumeOf(input), 1e-9 * volumeOf(input));
}

TEST(MeshRepair, HoleIsClosedToGenusZero) {
  auto input = sphereWithHole(3.5);
  ASSERT_GT(analyzeTopology(input).boundaryEdges, 10u);
  MeshRepairResult r = repairMesh(input);
  expectClosedGenusZero(r);
  EXPECT_EQ(r.report.holesFound, 1u);
  EXPECT_EQ(r.report.holesClosed, 1u);
  EXPECT_GT(r.report.holeFacesAdded, 0u);
  // The faired patch restores most of the cap: the volume of a ball of radius 10.
  const double ball = 4.0 / 3.0 * M_PI * 1000;
  EXPECT_NEAR(r.report.volume, ball, 0.03 * ball);
}

TEST(MeshRepair, DuplicateAndDegenerateFacesAreRemoved) {
  auto clean = sphere();
  TriangleSoup s = soupFromPolyData(clean);
  const size_t faces = s.triangles.size();
  for (int i = 0; i < 5; ++i) s.triangles.push_back(s.triangles[size_t(i * 7)]); // same orientation
  for (int i = 0; i < 4; ++i) {                                                     // reversed copies
    auto t = s.triangles[size_t(100 + i * 3)];
    s.triangles.push_back({t[0], t[2], t[1]});
  }
  for (int i = 0; i < 3; ++i) s.triangles.push_back({std::int64_t(i), std::int64_t(i), std::int64_t(i + 5)});
  // Duplicate vertices: re-point one face corner at an exact copy of its point.
  s.points.push_back(s.points[size_t(s.triangles[200][0])]);
  s.triangles[200][0] = std::int64_t(s.points.size() - 1);
  MeshRepairResult r = repairMesh(fromSoup(s));
  expectClosedGenusZero(r);
  EXPECT_EQ(r.report.duplicateFaces, 9u);
  EXPECT_GE(r.report.degenerateFaces, 3u);
  EXPECT_EQ(r.report.mergedVertices, 1u);
  EXPECT_EQ(r.report.outputFaces, faces);
  EXPECT_NEAR(r.report.volume, volumeOf(clean), 1e-9 * volumeOf(clean));
}

TEST(MeshRepair, ZeroAreaFaceIsRemoved) {
  TriangleSoup s = soupFromPolyData(sphere());
  // Split one edge at its midpoint with a sliver: the face (a, m, b) has zero area.
  auto t = s.triangles[300];
  const auto &a = s.points[size_t(t[0])], &b = s.points[size_t(t[1])];
  s.points.push_back({(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2});
  const std::int64_t m = std::int64_t(s.points.size() - 1);
  s.triangles[300] = {t[0], m, t[2]};
  s.triangles.push_back({m, t[1], t[2]});
  // The neighbour across (a, b) still uses the edge b-a: the sliver (b, m, a) closes it.
  s.triangles.push_back({t[1], m, t[0]});
  ASSERT_TRUE(analyzeTopology(fromSoup(s)).closed());
  MeshRepairResult r = repairMesh(fromSoup(s));
  expectClosedGenusZero(r);
  EXPECT_GE(r.report.degenerateFaces, 1u);
}

TEST(MeshRepair, LargestComponentIsKeptAndReported) {
  const double far[3] = {40, 0, 0};
  auto big = sphere(10), small = sphere(3, 16, 8, far);
  TriangleSoup s = soupFromPolyData(big), t = soupFromPolyData(small);
  const std::int64_t offset = std::int64_t(s.points.size());
  s.points.insert(s.points.end(), t.points.begin(), t.points.end());
  for (auto tri : t.triangles) s.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
  MeshRepairResult r = repairMesh(fromSoup(s));
  expectClosedGenusZero(r);
  EXPECT_EQ(r.report.componentsBefore, 2u);
  EXPECT_EQ(r.report.componentsAfter, 1u);
  EXPECT_EQ(r.report.facesDroppedWithComponents, t.triangles.size());
  EXPECT_NEAR(r.report.volume, volumeOf(big), 1e-9 * volumeOf(big));
  bool reported = false;
  for (const auto& fix : r.report.fixes()) reported |= fix.find("component") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(MeshRepair, SeveralComponentsKeptByOptionAreRefused) {
  const double far[3] = {40, 0, 0};
  TriangleSoup s = soupFromPolyData(sphere(10)), t = soupFromPolyData(sphere(3, 16, 8, far));
  const std::int64_t offset = std::int64_t(s.points.size());
  s.points.insert(s.points.end(), t.points.begin(), t.points.end());
  for (auto tri : t.triangles) s.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
  MeshRepairOptions options;
  options.keepLargestComponent = false;
  try {
    repairMesh(fromSoup(s), options);
    FAIL() << "two components accepted";
  } catch (const MeshRepairRefused& e) {
    EXPECT_NE(std::string(e.what()).find("2 components"), std::string::npos) << e.what();
    EXPECT_EQ(e.report.componentsAfter, 2u);
  }
}

TEST(MeshRepair, FlippedHalfIsOrientedOutward) {
  TriangleSoup s = soupFromPolyData(sphere());
  size_t flipped = 0;
  for (auto& t : s.triangles)
    if (centroid(s, t)[2] > 0) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
  ASSERT_GT(flipped, 100u);
  MeshRepairResult r = repairMesh(fromSoup(s));
  expectClosedGenusZero(r);
  EXPECT_GT(volumeOf(r.mesh), 0);
  EXPECT_NEAR(volumeOf(r.mesh), volumeOf(sphere()), 1e-9 * volumeOf(sphere()));
  EXPECT_GT(r.report.reorientedFaces, 0u);
}

TEST(MeshRepair, InsideOutSphereIsReversed) {
  TriangleSoup s = soupFromPolyData(sphere());
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  ASSERT_LT(signedVolume(s), 0);
  MeshRepairResult r = repairMesh(fromSoup(s));
  expectClosedGenusZero(r);
  EXPECT_TRUE(r.report.orientationReversed);
  EXPECT_GT(volumeOf(r.mesh), 0);
}

TEST(MeshRepair, TorusIsRefusedWithItsGenus) {
  try {
    repairMesh(torus());
    FAIL() << "a torus was accepted as genus 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("genus 1"), std::string::npos) << e.what();
  }
  MeshRepairOptions lenient;
  lenient.requireGenusZero = false;
  MeshRepairResult r = repairMesh(torus(), lenient);
  EXPECT_EQ(r.report.genus, 1);
  EXPECT_TRUE(r.report.closed);
}

TEST(MeshRepair, SelfIntersectionsAreFoundAndReported) {
  // A dent: pull a ring of vertices on one side through the opposite side.
  TriangleSoup s = soupFromPolyData(sphere());
  for (auto& p : s.points)
    if (p[2] > 9.0) p[2] -= 19.5;
  auto input = fromSoup(s);
  const SurfaceDefects before = findSurfaceDefects(input);
  ASSERT_GT(before.selfIntersections, 0);
  MeshRepairOptions options;
  options.maxAreaLoss = 1; // the cut-out cap is refilled flat: allowed here
  MeshRepairResult r = repairMesh(input, options);
  expectClosedGenusZero(r);
  EXPECT_EQ(r.report.selfIntersectionsFound, size_t(before.selfIntersections));
  EXPECT_LE(r.report.selfIntersectionsRemaining, r.report.selfIntersectionsFound);
}

TEST(MeshRepair, EmptyMeshIsRejected) {
  vtkNew<vtkPolyData> empty;
  EXPECT_THROW(repairMesh(empty), std::invalid_argument);
}

TEST(SurfaceDefects, CleanSphereHasNone) {
  const SurfaceDefects d = findSurfaceDefects(sphere());
  EXPECT_TRUE(d.genusZeroClosed()) << ::testing::PrintToString(d.list());
  EXPECT_EQ(d.selfIntersections, 0);
}

TEST(SurfaceDefects, NamesEachDefect) {
  EXPECT_NE(::testing::PrintToString(findSurfaceDefects(sphereWithHole(3)).list()).find("boundary edges"),
            std::string::npos);
  EXPECT_NE(::testing::PrintToString(findSurfaceDefects(torus()).list()).find("genus 1"), std::string::npos);
  TriangleSoup s = soupFromPolyData(sphere());
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  EXPECT_TRUE(findSurfaceDefects(fromSoup(s)).inward);
  s = soupFromPolyData(sphere());
  std::swap(s.triangles[10][1], s.triangles[10][2]);
  EXPECT_GT(findSurfaceDefects(fromSoup(s)).inconsistentEdges, 0u);
}
