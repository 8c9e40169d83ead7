// Hand-drawn curves on the surface (shortest paths between picked points)
// and MeshCNN-style labelled edges imported as curves.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "TestData.h"
#include "core/mapping/MappingTestMeshes.h"
#include "io/IOCommon.h"
#include "io/ModelIO.h"
#include "resection/EdgeLabelCurves.h"
#include "resection/SurfaceGeodesic.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"

using namespace hepatica;

namespace {

TriMesh sphere50() {
  TriMesh m = test::icosphere(20); // 4002 vertices
  m.V *= 50.0;
  return m;
}

} // namespace

TEST(SurfaceGeodesic, ApproachesTheGreatCircleOnASphere) {
  const TriMesh m = sphere50();
  const SurfaceGraph refined(m, 3), edges(m, 0);
  const Vec3 a{50, 0, 0}, b{0, 0, 50}, c{-50 / std::sqrt(2.0), 50 / std::sqrt(2.0), 0};
  for (const auto& [from, to, angle] : {std::make_tuple(a, b, M_PI / 2), std::make_tuple(a, c, 3 * M_PI / 4)}) {
    double refinedLength = 0, edgeLength = 0;
    const std::vector<Vec3> path = refined.shortestPath(from, to, &refinedLength);
    edges.shortestPath(from, to, &edgeLength);
    const double arc = 50 * angle;
    EXPECT_NEAR(refinedLength, arc, 0.02 * arc);
    EXPECT_GE(edgeLength, refinedLength - 1e-9); // more freedom can only shorten
    EXPECT_GE(refinedLength, arc * 0.995);       // inscribed chords stay near the arc from below
    for (const Vec3& p : path) EXPECT_NEAR(std::hypot(p[0], p[1], p[2]), 50, 0.5); // on the (inscribed) surface
  }
}

TEST(SurfaceGeodesic, ClosedCurveThroughControlPoints) {
  const SurfaceGraph g(sphere50());
  double length = 0;
  const std::vector<Vec3> ring = surfaceCurveThrough(g, {{50, 0, 0}, {0, 50, 0}, {-50, 0, 0}, {0, -50, 0}}, true, &length);
  EXPECT_NEAR(length, 2 * M_PI * 50, 0.02 * 2 * M_PI * 50); // the equator
  for (const Vec3& p : ring) EXPECT_LT(std::abs(p[2]), 3.0);
  EXPECT_THROW(surfaceCurveThrough(g, {{50, 0, 0}}, false), std::invalid_argument);
}

namespace {

/// A 5 x 5 vertex grid (z = 0) of triangles.
TriMesh grid5() {
  TriMesh m;
  m.V.resize(25, 3);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) m.V.row(j * 5 + i) << i * 10.0, j * 10.0, 0;
  m.F.resize(32, 3);
  int f = 0;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const int v = j * 5 + i;
      m.F.row(f++) << v, v + 1, v + 6;
      m.F.row(f++) << v, v + 6, v + 5;
    }
  return m;
}

void writeLines(const std::filesystem::path& p, const std::vector<std::string>& lines) {
  std::ofstream out(p);
  for (const auto& l : lines) out << l << "\n";
}

} // namespace

TEST(EdgeLabelCurves, ChainsLabelledEdgesIntoOrderedCurves) {
  const auto dir = test::tempDir("edge-labels");
  // Label 2: the path 0-1-2-3-4 along the first row given out of order, with a spur 2-7;
  // label 3: a loop 6-7-12-11; the rest background.
  writeLines(dir / "m.edges", {"2 3", "0 1", "7 2", "3 4", "1 2", "6 7", "7 12", "12 11", "11 6", "10 15", "5 10"});
  writeLines(dir / "m.eseg", {"2", "2", "2", "2", "2", "3", "3", "3", "3", "1", "1"});
  const LabelledEdges e = readMeshCnnEdges((dir / "m.edges").string(), (dir / "m.eseg").string());
  ASSERT_EQ(e.edges.size(), 11u);
  const auto chains = chainEdges(e, 2);
  ASSERT_EQ(chains.size(), 3u); // 0-1-2, 2-3-4 and the spur 2-7 meet at junction 2
  const auto loop = chainEdges(e, 3);
  ASSERT_EQ(loop.size(), 1u);
  EXPECT_EQ(loop[0].size(), 5u); // around and back to the start
  EXPECT_EQ(loop[0].front(), loop[0].back());
  const TriMesh m = grid5();
  const SurfaceCurve c = labelledCurve(m.V, e, 2, "ligament");
  ASSERT_EQ(c.points.size(), 5u); // the main course, without the 10 mm spur
  EXPECT_NEAR(c.length(), 40, 1e-9);
  for (size_t i = 1; i < c.points.size(); ++i) EXPECT_NEAR(std::abs(c.points[i][0] - c.points[i - 1][0]), 10, 1e-9);
  EXPECT_EQ(c.name, "ligament");
  EXPECT_THROW(labelledCurve(m.V, e, 5, "none"), std::invalid_argument);
}

TEST(EdgeLabelCurves, MalformedFilesNameTheProblem) {
  const auto dir = test::tempDir("edge-labels-bad");
  writeLines(dir / "a.edges", {"0 1", "1 2"});
  writeLines(dir / "a.eseg", {"2"});
  EXPECT_THROW(readMeshCnnEdges((dir / "a.edges").string(), (dir / "a.eseg").string()), io::IOError);
  writeLines(dir / "b.edges", {"0 x"});
  writeLines(dir / "b.eseg", {"2"});
  try {
    readMeshCnnEdges((dir / "b.edges").string(), (dir / "b.eseg").string());
    FAIL();
  } catch (const io::IOError& err) {
    EXPECT_NE(std::string(err.what()).find("line 1"), std::string::npos);
  }
  EXPECT_THROW(readMeshCnnEdges((dir / "missing.edges").string(), (dir / "a.eseg").string()), io::IOError);
  writeLines(dir / "c.edges", {"0 99"});
  writeLines(dir / "c.eseg", {"2"});
  const LabelledEdges far = readMeshCnnEdges((dir / "c.edges").string(), (dir / "c.eseg").string());
  EXPECT_THROW(labelledCurve(grid5().V, far, 2, "x"), std::invalid_argument);
}

TEST(EdgeLabelCurves, RealTsmcnLiverLigamentAndRidge) {
  HEPATICA_REQUIRE_SHARED(obj, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-10.obj");
  HEPATICA_REQUIRE_SHARED(edges, "tsmcn-liver-meshes/3dircadb_edges/3Dircadb-10.edges");
  HEPATICA_REQUIRE_SHARED(eseg, "tsmcn-liver-meshes/3dircadb_eseg/3Dircadb-10.eseg");
  vtkSmartPointer<vtkPolyData> poly = io::readModel(obj.string())->polyData();
  ASSERT_EQ(poly->GetNumberOfPoints(), 1880) << "vertex ids of the .edges file need the OBJ's vertices in order";
  Matrix3Xr V(poly->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) V.row(i) << poly->GetPoint(i)[0], poly->GetPoint(i)[1], poly->GetPoint(i)[2];
  const LabelledEdges e = readMeshCnnEdges(edges.string(), eseg.string());
  EXPECT_EQ(e.edges.size(), 5653u);
  const SurfaceCurve ligament = labelledCurve(V, e, 2, "ligament");
  const SurfaceCurve ridge = labelledCurve(V, e, 3, "ridge");
  std::printf("3Dircadb-10: ligament %zu points %.1f mm, ridge %zu points %.1f mm\n", ligament.points.size(),
              ligament.length(), ridge.points.size(), ridge.length());
  EXPECT_GT(ligament.length(), 30);
  EXPECT_LT(ligament.length(), 300);
  EXPECT_GT(ridge.length(), ligament.length());
}
