#include "resection/EdgeLabelCurves.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "io/IOCommon.h"

namespace hepatica {

namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::IOError(path, "cannot open the file");
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    out.push_back(line);
  }
  return out;
}

using Graph = std::map<int, std::vector<int>>;

Graph labelGraph(const LabelledEdges& e, int label) {
  Graph g;
  for (size_t i = 0; i < e.edges.size(); ++i)
    if (e.labels[i] == label) g[e.edges[i][0]].push_back(e.edges[i][1]), g[e.edges[i][1]].push_back(e.edges[i][0]);
  return g;
}

} // namespace

LabelledEdges readMeshCnnEdges(const std::string& edgesPath, const std::string& esegPath) {
  LabelledEdges out;
  const auto edgeLines = lines(edgesPath), labelLines = lines(esegPath);
  for (size_t i = 0; i < edgeLines.size(); ++i) {
    std::istringstream s(edgeLines[i]);
    int a, b;
    std::string rest;
    if (!(s >> a >> b) || (s >> rest) || a < 0 || b < 0 || a == b)
      throw io::IOError(edgesPath, "line " + std::to_string(i + 1) + ": expected two different vertex ids, got '" +
                                       edgeLines[i] + "'");
    out.edges.push_back({a, b});
  }
  for (size_t i = 0; i < labelLines.size(); ++i) {
    std::istringstream s(labelLines[i]);
    double v;
    std::string rest;
    if (!(s >> v) || (s >> rest) || v != std::floor(v))
      throw io::IOError(esegPath, "line " + std::to_string(i + 1) + ": expected one integer label, got '" +
                                      labelLines[i] + "'");
    out.labels.push_back(int(v));
  }
  if (out.labels.size() != out.edges.size())
    throw io::IOError(esegPath, std::to_string(out.labels.size()) + " labels for " + std::to_string(out.edges.size()) +
                                    " edges in " + edgesPath + " (one label per edge line is needed)");
  return out;
}

std::vector<std::vector<int>> chainEdges(const LabelledEdges& edges, int label) {
  const Graph g = labelGraph(edges, label);
  std::map<std::pair<int, int>, bool> used;
  auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  std::vector<std::vector<int>> out;
  auto walk = [&](int from, int next) {
    std::vector<int> chain{from};
    int prev = from, cur = next;
    used[key(prev, cur)] = true;
    while (true) {
      chain.push_back(cur);
      const auto& n = g.at(cur);
      if (n.size() != 2) break;
      const int nx = n[0] == prev ? n[1] : n[0];
      if (used[key(cur, nx)]) break;
      used[key(cur, nx)] = true;
      prev = cur, cur = nx;
    }
    out.push_back(chain);
  };
  for (const auto& [v, n] : g)
    if (n.size() != 2)
      for (int w : n)
        if (!used[key(v, w)]) walk(v, w);
  for (const auto& [v, n] : g) // loops of pass-through vertices only
    for (int w : n)
      if (!used[key(v, w)]) walk(v, w);
  std::stable_sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.size() > b.size(); });
  return out;
}

SurfaceCurve labelledCurve(const Matrix3Xr& V, const LabelledEdges& edges, int label, const std::string& name) {
  const Graph g = labelGraph(edges, label);
  if (g.empty()) throw std::invalid_argument(name + ": no edge has label " + std::to_string(label));
  for (const auto& [v, n] : g)
    if (v >= int(V.rows()))
      throw std::invalid_argument(name + ": edge vertex " + std::to_string(v) + " is not in the mesh (" +
                                  std::to_string(V.rows()) + " vertices): wrong mesh for these edges?");
  auto pos = [&](int v) { return Vec3{V(v, 0), V(v, 1), V(v, 2)}; };
  auto len = [&](int a, int b) {
    const Vec3 p = pos(a), q = pos(b);
    return std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
  };
  auto farthest = [&](int s, std::map<int, double>& d, std::map<int, int>& prev) {
    d.clear(), prev.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    d[s] = 0, q.push({0, s});
    int best = s;
    while (!q.empty()) {
      auto [dv, v] = q.top();
      q.pop();
      if (dv > d[v]) continue;
      if (dv > d[best]) best = v;
      for (int w : g.at(v)) {
        const double nd = dv + len(v, w);
        auto it = d.find(w);
        if (it == d.end() || nd < it->second) d[w] = nd, prev[w] = v, q.push({nd, w});
      }
    }
    return best;
  };
  // The longest shortest path of each connected piece (its diameter); keep the longest.
  std::map<int, bool> seen;
  SurfaceCurve best;
  best.name = name;
  double bestLength = -1;
  std::map<int, double> d;
  std::map<int, int> prev;
  for (const auto& [v, n] : g) {
    if (seen[v]) continue;
    const int a = farthest(v, d, prev);
    for (const auto& [w, dw] : d) seen[w] = true;
    const int b = farthest(a, d, prev);
    if (d[b] <= bestLength) continue;
    bestLength = d[b];
    best.points.clear();
    for (int w = b;; w = prev[w]) {
      best.points.push_back(pos(w));
      if (w == a) break;
    }
  }
  return best;
}

} // namespace hepatica
