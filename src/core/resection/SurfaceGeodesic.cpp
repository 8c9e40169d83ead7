#include "resection/SurfaceGeodesic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <unordered_map>

namespace hepatica {

namespace {

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

} // namespace

SurfaceGraph::SurfaceGraph(const TriMesh& mesh, int steinerPoints) {
  if (mesh.vertexCount() == 0 || mesh.faceCount() == 0) throw std::invalid_argument("surface: the mesh is empty");
  if (steinerPoints < 0) throw std::invalid_argument("surface: steiner points per edge must be >= 0");
  vertices_ = mesh.vertexCount();
  for (int v = 0; v < vertices_; ++v) position_.push_back(vertexPosition(mesh, v));
  std::unordered_map<uint64_t, int> edgeBase;
  auto edgeNodes = [&](int a, int b, std::vector<int>& out) {
    const int lo = std::min(a, b), hi = std::max(a, b);
    const uint64_t key = (uint64_t(uint32_t(lo)) << 32) | uint32_t(hi);
    auto [it, added] = edgeBase.emplace(key, int(position_.size()));
    if (added)
      for (int t = 1; t <= steinerPoints; ++t) {
        const double u = double(t) / (steinerPoints + 1);
        position_.push_back({position_[lo][0] + u * (position_[hi][0] - position_[lo][0]),
                             position_[lo][1] + u * (position_[hi][1] - position_[lo][1]),
                             position_[lo][2] + u * (position_[hi][2] - position_[lo][2])});
      }
    for (int t = 0; t < steinerPoints; ++t) out.push_back(it->second + t);
  };
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> nodes;
  for (int f = 0; f < mesh.faceCount(); ++f) {
    nodes.assign({mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)});
    for (int c = 0; c < 3; ++c) edgeNodes(mesh.F(f, c), mesh.F(f, (c + 1) % 3), nodes);
    for (size_t i = 0; i < nodes.size(); ++i)
      for (size_t j = i + 1; j < nodes.size(); ++j) pairs.push_back({nodes[i], nodes[j]});
  }
  start_.assign(position_.size() + 1, 0);
  for (auto& [a, b] : pairs) ++start_[a + 1], ++start_[b + 1];
  for (size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
  target_.resize(start_.back());
  weight_.resize(start_.back());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (auto& [a, b] : pairs) {
    const double w = dist(position_[a], position_[b]);
    target_[fill[a]] = b, weight_[fill[a]++] = w;
    target_[fill[b]] = a, weight_[fill[b]++] = w;
  }
}

int SurfaceGraph::nearestVertex(const Vec3& p) const {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (int v = 0; v < vertices_; ++v) {
    const double d = dist(position_[v], p);
    if (d < bd) bd = d, best = v;
  }
  return best;
}

std::vector<Vec3> SurfaceGraph::shortestPath(const Vec3& from, const Vec3& to, double* length) const {
  const int s = nearestVertex(from), t = nearestVertex(to);
  std::vector<double> d(position_.size(), std::numeric_limits<double>::infinity());
  std::vector<int> prev(position_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  d[s] = 0;
  queue.push({0.0, s});
  while (!queue.empty()) {
    auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[v]) continue;
    if (v == t) break;
    for (int e = start_[v]; e < start_[v + 1]; ++e) {
      const double nd = dv + weight_[e];
      if (nd < d[target_[e]]) d[target_[e]] = nd, prev[target_[e]] = v, queue.push({nd, target_[e]});
    }
  }
  if (d[t] == std::numeric_limits<double>::infinity())
    throw std::invalid_argument("surface: the two points lie on unconnected pieces of the surface");
  std::vector<Vec3> path;
  for (int v = t; v >= 0; v = prev[v]) path.push_back(position_[v]);
  std::reverse(path.begin(), path.end());
  if (length) *length = d[t];
  return path;
}

std::vector<Vec3> surfaceCurveThrough(const SurfaceGraph& graph, const std::vector<Vec3>& controlPoints, bool closed,
                                      double* length) {
  if (controlPoints.size() < 2) throw std::invalid_argument("a surface curve needs at least two control points");
  std::vector<Vec3> out;
  double total = 0;
  const size_t n = controlPoints.size(), legs = closed ? n : n - 1;
  for (size_t i = 0; i < legs; ++i) {
    double l = 0;
    std::vector<Vec3> leg = graph.shortestPath(controlPoints[i], controlPoints[(i + 1) % n], &l);
    total += l;
    out.insert(out.end(), leg.begin() + (out.empty() ? 0 : 1), leg.end());
  }
  if (closed && out.size() > 1) out.pop_back(); // the first point again
  if (length) *length = total;
  return out;
}

} // namespace hepatica
