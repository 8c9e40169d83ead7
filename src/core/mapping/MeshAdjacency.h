#pragma once
// Vertex adjacency of a triangle mesh (or of any symmetric graph, such as a
// sparse matrix's pattern) in compressed rows, and breadth-first rings on it.
#include <climits>
#include <utility>
#include <vector>

#include "mapping/TriMesh.h"

namespace hepatica {

/// Rows of integers stored back to back: row i is entries[start[i] .. start[i+1]).
struct CompressedRows {
  std::vector<int> start{0}, entries;
  int rows() const { return int(start.size()) - 1; }
  int begin(int i) const { return start[size_t(i)]; }
  int end(int i) const { return start[size_t(i) + 1]; }
  int size(int i) const { return end(i) - begin(i); }
  int at(int k) const { return entries[size_t(k)]; }
};

/// The graph of the undirected edges (a, b) on n vertices: each edge is in
/// the rows of both ends, rows in edge order (an edge listed twice is there twice).
CompressedRows symmetricRows(int n, const std::vector<std::pair<int, int>>& edges);
/// Each vertex's neighbours along the faces' edges, sorted, each once.
CompressedRows vertexNeighbours(const Faces& F, int n);
/// Each vertex's incident faces, in face order.
CompressedRows vertexFaces(const Faces& F, int n);

/// Breadth-first levels from the seeds (level 0): `order` lists the
/// vertices reached in visiting order (seeds first, repeats ignored),
/// `level` is -1 for vertices beyond `maxLevel` or not connected.
struct Rings {
  std::vector<int> level, order;
};
Rings ringsFrom(const CompressedRows& graph, const std::vector<int>& seeds, int maxLevel = INT_MAX);

} // namespace hepatica
