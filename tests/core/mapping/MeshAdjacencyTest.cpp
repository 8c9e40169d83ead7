#include <gtest/gtest.h>

#include <algorithm>

#include "MappingTestMeshes.h"
#include "mapping/MeshAdjacency.h"

using namespace hepatica;

namespace {

std::vector<int> row(const CompressedRows& g, int i) {
  return {g.entries.begin() + g.begin(i), g.entries.begin() + g.end(i)};
}

Faces tetrahedron() {
  Faces F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return F;
}

} // namespace

TEST(MeshAdjacency, SymmetricRowsKeepEdgeOrderInBothEnds) {
  const CompressedRows g = symmetricRows(4, {{0, 2}, {1, 0}, {2, 3}, {0, 2}});
  ASSERT_EQ(g.rows(), 4);
  EXPECT_EQ(row(g, 0), (std::vector<int>{2, 1, 2}));
  EXPECT_EQ(row(g, 1), (std::vector<int>{0}));
  EXPECT_EQ(row(g, 2), (std::vector<int>{0, 3, 0}));
  EXPECT_EQ(row(g, 3), (std::vector<int>{2}));
}

TEST(MeshAdjacency, NeighboursAreSortedOnceEach) {
  const CompressedRows g = vertexNeighbours(tetrahedron(), 5); // vertex 4 is on no face
  ASSERT_EQ(g.rows(), 5);
  EXPECT_EQ(row(g, 0), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(row(g, 3), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(g.size(4), 0);
}

TEST(MeshAdjacency, IcosphereDegreesAndFaceStars) {
  const TriMesh m = test::icosphere(4);
  const CompressedRows nb = vertexNeighbours(m.F, m.vertexCount());
  const CompressedRows star = vertexFaces(m.F, m.vertexCount());
  int fivefold = 0;
  for (int v = 0; v < m.vertexCount(); ++v) {
    ASSERT_TRUE(nb.size(v) == 5 || nb.size(v) == 6) << v;
    fivefold += nb.size(v) == 5;
    EXPECT_EQ(star.size(v), nb.size(v)) << v; // closed manifold: as many faces as edges around a vertex
    for (int w : row(nb, v)) EXPECT_EQ(std::count(nb.entries.begin() + nb.begin(w), nb.entries.begin() + nb.end(w), v), 1);
    const std::vector<int> faces = row(star, v);
    EXPECT_TRUE(std::is_sorted(faces.begin(), faces.end()));
    for (int f : faces) EXPECT_TRUE(m.F(f, 0) == v || m.F(f, 1) == v || m.F(f, 2) == v);
  }
  EXPECT_EQ(fivefold, 12);
  EXPECT_EQ(star.entries.size(), size_t(3 * m.faceCount()));
}

TEST(MeshAdjacency, RingsStopAtTheirLevelAndIgnoreRepeatedSeeds) {
  const TriMesh m = test::icosphere(6);
  const CompressedRows nb = vertexNeighbours(m.F, m.vertexCount());
  int pole = 0;
  while (nb.size(pole) != 5) ++pole;
  const Rings two = ringsFrom(nb, {pole, pole}, 2);
  EXPECT_EQ(two.order.front(), pole);
  EXPECT_EQ(std::count(two.level.begin(), two.level.end(), 0), 1);
  EXPECT_EQ(std::count(two.level.begin(), two.level.end(), 1), 5);
  EXPECT_EQ(std::count(two.level.begin(), two.level.end(), 2), 10);
  EXPECT_EQ(two.order.size(), size_t(16));
  for (size_t i = 1; i < two.order.size(); ++i)
    EXPECT_LE(two.level[size_t(two.order[i - 1])], two.level[size_t(two.order[i])]);
  const Rings all = ringsFrom(nb, {pole});
  EXPECT_EQ(all.order.size(), size_t(m.vertexCount()));
  EXPECT_EQ(*std::min_element(all.level.begin(), all.level.end()), 0);
}

TEST(MeshAdjacency, UnconnectedVerticesAreNotReached) {
  const CompressedRows g = symmetricRows(5, {{0, 1}, {1, 2}, {3, 4}});
  const Rings r = ringsFrom(g, {2});
  EXPECT_EQ(r.order, (std::vector<int>{2, 1, 0}));
  EXPECT_EQ(r.level, (std::vector<int>{2, 1, 0, -1, -1}));
}
