#include "mapping/MeshAdjacency.h"

#include <algorithm>

namespace hepatica {

CompressedRows symmetricRows(int n, const std::vector<std::pair<int, int>>& edges) {
  CompressedRows g;
  g.start.assign(size_t(n) + 1, 0);
  for (const auto& [a, b] : edges) ++g.start[size_t(a) + 1], ++g.start[size_t(b) + 1];
  for (int v = 0; v < n; ++v) g.start[size_t(v) + 1] += g.start[size_t(v)];
  g.entries.resize(size_t(g.start[size_t(n)]));
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (const auto& [a, b] : edges) {
    g.entries[size_t(fill[size_t(a)]++)] = b;
    g.entries[size_t(fill[size_t(b)]++)] = a;
  }
  return g;
}

CompressedRows vertexNeighbours(const Faces& F, int n) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(size_t(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges.emplace_back(F(f, k), F(f, (k + 1) % 3));
  CompressedRows all = symmetricRows(n, edges);
  // Sort and drop the repeats (an inner edge comes from both of its faces) in place.
  CompressedRows g;
  g.start.assign(size_t(n) + 1, 0);
  g.entries.reserve(all.entries.size() / 2);
  for (int v = 0; v < n; ++v) {
    const auto first = all.entries.begin() + all.begin(v), last = all.entries.begin() + all.end(v);
    std::sort(first, last);
    g.entries.insert(g.entries.end(), first, std::unique(first, last));
    g.start[size_t(v) + 1] = int(g.entries.size());
  }
  return g;
}

CompressedRows vertexFaces(const Faces& F, int n) {
  CompressedRows g;
  g.start.assign(size_t(n) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++g.start[size_t(F(f, k)) + 1];
  for (int v = 0; v < n; ++v) g.start[size_t(v) + 1] += g.start[size_t(v)];
  g.entries.resize(size_t(3 * F.rows()));
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) g.entries[size_t(fill[size_t(F(f, k))]++)] = int(f);
  return g;
}

Rings ringsFrom(const CompressedRows& graph, const std::vector<int>& seeds, int maxLevel) {
  Rings r;
  r.level.assign(size_t(graph.rows()), -1);
  for (int s : seeds)
    if (r.level[size_t(s)] < 0) r.level[size_t(s)] = 0, r.order.push_back(s);
  for (size_t head = 0; head < r.order.size(); ++head) {
    const int v = r.order[head], next = r.level[size_t(v)] + 1;
    if (next > maxLevel) break; // the queue holds levels in order: the rest are at maxLevel too
    for (int e = graph.begin(v); e < graph.end(v); ++e)
      if (const int w = graph.at(e); r.level[size_t(w)] < 0) r.level[size_t(w)] = next, r.order.push_back(w);
  }
  return r;
}

} // namespace hepatica
