#include "resection/projection/CurveFeatureRefinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "mapping/MeshAdjacency.h"
#include "resection/ResectionPaths.h"
#include "resection/projection/CurveProjection.h"

namespace hepatica {

namespace {

Vec3 vertex(const TriMesh& m, int v) { return {m.V(v, 0), m.V(v, 1), m.V(v, 2)}; }

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

int nearestIn(const TriMesh& m, const std::vector<char>& allowed, const Vec3& p) {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (int v = 0; v < m.vertexCount(); ++v)
    if (allowed[size_t(v)] && dist(vertex(m, v), p) < bd) bd = dist(vertex(m, v), p), best = v;
  return best;
}

/// The end moved to the corridor vertex within `radius` whose 1-ring mean likelihood is highest (a single
/// noisy vertex does not pull it).
int movedEnd(const TriMesh& m, const CompressedRows& a, const Eigen::VectorXd& p, const std::vector<char>& allowed,
             int from, double radius, const Vec3* otherEnd) {
  if (radius <= 0) return from;
  auto ringMean = [&](int v) {
    double s = p[v];
    for (int k = a.begin(v); k < a.end(v); ++k) s += p[a.at(k)];
    return s / double(1 + a.size(v));
  };
  int best = from;
  double bestScore = ringMean(from); // only a strictly likelier vertex moves the end (a flat likelihood keeps it)
  const double span = otherEnd ? dist(vertex(m, from), *otherEnd) : 0.0;
  for (int v = 0; v < m.vertexCount(); ++v) {
    if (!allowed[size_t(v)] || dist(vertex(m, v), vertex(m, from)) > radius) continue;
    if (otherEnd && dist(vertex(m, v), *otherEnd) < span) continue;
    const double s = ringMean(v);
    if (s > bestScore) bestScore = s, best = v;
  }
  return best;
}

/// Vertex ids of the cheapest corridor path from s to t (empty when t is not reached).
std::vector<int> cheapestPath(const TriMesh& mesh, const CompressedRows& adj, const Eigen::VectorXd& p,
                              const std::vector<char>& inside, double epsilon, int s, int t) {
  std::vector<double> d(size_t(mesh.vertexCount()), std::numeric_limits<double>::infinity());
  std::vector<int> prev(size_t(mesh.vertexCount()), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  d[size_t(s)] = 0, queue.push({0.0, s});
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[size_t(v)]) continue;
    if (v == t) break;
    for (int k = adj.begin(v); k < adj.end(v); ++k) {
      const int u = adj.at(k);
      if (!inside[size_t(u)]) continue;
      const double w = dist(vertex(mesh, v), vertex(mesh, u)) * (epsilon + 1.0 - 0.5 * (p[v] + p[u]));
      if (dv + w < d[size_t(u)]) d[size_t(u)] = dv + w, prev[size_t(u)] = v, queue.push({dv + w, u});
    }
  }
  std::vector<int> ids;
  if (!std::isfinite(d[size_t(t)])) return ids;
  for (int v = t; v >= 0; v = prev[size_t(v)]) ids.push_back(v);
  std::reverse(ids.begin(), ids.end());
  return ids;
}

double meanNearest(const TriMesh& m, const Eigen::VectorXd& p, const std::vector<Vec3>& curve) {
  std::vector<char> all(size_t(m.vertexCount()), 1);
  double s = 0;
  for (const Vec3& q : curve) s += p[nearestIn(m, all, q)];
  return s / double(curve.size());
}

} // namespace

CurveRefinement refineCurve(const TriMesh& mesh, const Eigen::VectorXd& p, const std::vector<Vec3>& projected,
                            const CurveRefinementOptions& o) {
  if (p.size() != mesh.V.rows())
    throw std::invalid_argument("curve refinement: " + std::to_string(p.size()) + " likelihood values for " +
                                std::to_string(mesh.V.rows()) + " vertices");
  if (projected.size() < 2) throw std::invalid_argument("curve refinement: the curve needs at least two points");
  if (!(o.corridorRadius > 0) || !(o.epsilon > 0) || o.endRadius < 0 || !(o.spacing > 0))
    throw std::invalid_argument("curve refinement: corridor, epsilon and spacing must be > 0 and the end radius >= 0");
  const int n = mesh.vertexCount();
  std::vector<char> inside(size_t(n), 0);
  CurveRefinement r;
  for (int v = 0; v < n; ++v)
    if (pointToPolyline(vertex(mesh, v), projected) <= o.corridorRadius) inside[size_t(v)] = 1, ++r.corridorVertices;
  const CompressedRows adj = vertexNeighbours(mesh.F, n);
  const int s0 = nearestIn(mesh, inside, projected.front()), t0 = nearestIn(mesh, inside, projected.back());
  const int s = movedEnd(mesh, adj, p, inside, s0, o.endRadius, o.keepSpan ? &projected.back() : nullptr);
  const int t = movedEnd(mesh, adj, p, inside, t0, o.endRadius, o.keepSpan ? &projected.front() : nullptr);
  std::vector<int> ids = cheapestPath(mesh, adj, p, inside, o.epsilon, s, t);
  if (ids.empty() && (s != s0 || t != t0)) ids = cheapestPath(mesh, adj, p, inside, o.epsilon, s0, t0); // an end moved
  // into a piece of the corridor the other end does not reach (seen on 1 of 60 real pairs): keep the ends
  if (ids.empty())
    throw std::invalid_argument("curve refinement: the curve's ends are not connected within the " +
                                std::to_string(o.corridorRadius) + " mm corridor");
  std::vector<Vec3> path;
  for (int v : ids) path.push_back(vertex(mesh, v));
  r.endShift[0] = dist(path.front(), projected.front()), r.endShift[1] = dist(path.back(), projected.back());
  r.curve = path.size() > 1 ? resamplePolyline(path, false, o.spacing) : path;
  r.meanLikelihoodBefore = meanNearest(mesh, p, projected);
  r.meanLikelihoodAfter = meanNearest(mesh, p, r.curve);
  return r;
}

} // namespace hepatica
