#include "resection/projection/CurveFeatureRefinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include "mapping/MeshAdjacency.h"
#include "mesh/SurfaceLocator.h"
#include "resection/ResectionPaths.h"
#include "resection/projection/CurveProjection.h"
#include "scene/VectorMath.h"

namespace hepatica {

namespace {

/// The mesh's vertices in a spatial index (the end moves and the nearest-vertex look-ups would otherwise scan every
/// vertex per query: fine at 6k, not at 50k).
class VertexIndex {
public:
  explicit VertexIndex(const TriMesh& m) : mesh_(m), points_(toPolyData(m)) {
    locator_->SetDataSet(points_);
    locator_->BuildLocator();
  }
  /// The nearest vertex with allowed[v] (-1 when none is).
  int nearest(const Vec3& p, const std::vector<char>& allowed) const {
    const int v = int(locator_->FindClosestPoint(p.data()));
    if (v >= 0 && allowed[size_t(v)]) return v;
    int best = -1; // the nearest vertex lies outside the allowed set only for a point off the corridor: rare
    double bd = std::numeric_limits<double>::infinity();
    for (int u = 0; u < mesh_.vertexCount(); ++u)
      if (allowed[size_t(u)] && distance(vertexPosition(mesh_, u), p) < bd) bd = distance(vertexPosition(mesh_, u), p), best = u;
    return best;
  }
  int nearest(const Vec3& p) const { return int(locator_->FindClosestPoint(p.data())); }
  std::vector<int> within(const Vec3& p, double radius) const {
    vtkNew<vtkIdList> ids;
    locator_->FindPointsWithinRadius(radius, p.data(), ids);
    std::vector<int> out(size_t(ids->GetNumberOfIds()));
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) out[size_t(k)] = int(ids->GetId(k));
    std::sort(out.begin(), out.end()); // the scan order of the full scan this replaces: ties resolve alike
    return out;
  }

private:
  const TriMesh& mesh_;
  vtkSmartPointer<vtkPolyData> points_;
  vtkNew<vtkStaticPointLocator> locator_;
};

/// The end moved to the corridor vertex within `radius` whose 1-ring mean likelihood is highest (a single
/// noisy vertex does not pull it).
int movedEnd(const TriMesh& m, const VertexIndex& index, const CompressedRows& a, const Eigen::VectorXd& p,
             const std::vector<char>& allowed, int from, double radius, const Vec3* otherEnd) {
  if (radius <= 0) return from;
  auto ringMean = [&](int v) {
    double s = p[v];
    for (int k = a.begin(v); k < a.end(v); ++k) s += p[a.at(k)];
    return s / double(1 + a.size(v));
  };
  int best = from;
  double bestScore = ringMean(from); // only a strictly likelier vertex moves the end (a flat likelihood keeps it)
  const Vec3 start = vertexPosition(m, from);
  const double span = otherEnd ? distance(start, *otherEnd) : 0.0;
  for (int v : index.within(start, radius)) {
    if (!allowed[size_t(v)] || distance(vertexPosition(m, v), start) > radius) continue;
    if (otherEnd && distance(vertexPosition(m, v), *otherEnd) < span) continue;
    const double s = ringMean(v);
    if (s > bestScore) bestScore = s, best = v;
  }
  return best;
}

/// The curve moved by the translation (a grid within the radius) under which its points, each taken at its nearest
/// vertex, are likeliest; a point the translation lifts more than 1.5 steps off the surface counts 0.
std::vector<Vec3> shiftedToLikeliest(const TriMesh& mesh, const VertexIndex& index, const Eigen::VectorXd& p,
                                     const std::vector<Vec3>& curve, const CurveRefinementOptions& o, Vec3& best) {
  const std::vector<Vec3> samples = resamplePolyline(curve, false, 2.0 * o.shiftStep);
  const double offSurface = 1.5 * o.shiftStep, radius = o.shiftRadius; // the coarse grid is 2 steps apart
  const SurfaceLocator surface(toPolyData(mesh));
  auto scoreOf = [&](const Vec3& t) {
    double score = 0;
    for (const Vec3& q : samples) {
      const Vec3 moved = add(q, t);
      if (surface.closest(moved).distance <= offSurface) score += p[index.nearest(moved)];
    }
    return score / double(samples.size()) - o.shiftPenalty * norm(t) / radius;
  };
  best = {0, 0, 0};
  double bestScore = scoreOf(best); // only a strictly likelier translation moves the curve (a flat likelihood keeps it)
  auto search = [&](const Vec3 centre, int steps, double step) { // centre: already scored
    for (int i = -steps; i <= steps; ++i)
      for (int j = -steps; j <= steps; ++j)
        for (int k = -steps; k <= steps; ++k) {
          const Vec3 t = add(centre, {i * step, j * step, k * step});
          if (norm(t) > radius + 1e-9 || (i == 0 && j == 0 && k == 0)) continue;
          const double score = scoreOf(t);
          if (score > bestScore + 1e-9) bestScore = score, best = t;
        }
  };
  // Coarse to fine: the ball at twice the step, then the step and half of it around the best so far (8x fewer
  // evaluations than the whole ball at the step; the likelihood varies over a few edges, not within one).
  search({0, 0, 0}, int(std::floor(radius / (2 * o.shiftStep))), 2 * o.shiftStep);
  search(best, 1, o.shiftStep);
  search(best, 1, 0.5 * o.shiftStep);
  std::vector<Vec3> out;
  for (const Vec3& q : curve) {
    const Vec3 on = vertexPosition(mesh, index.nearest(add(q, best)));
    if (out.empty() || distance(out.back(), on) > 0) out.push_back(on);
  }
  if (out.size() < 2) out = curve; // the whole curve fell onto one vertex: keep it where it was
  return out;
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
      const double w = distance(vertexPosition(mesh, v), vertexPosition(mesh, u)) * (epsilon + 1.0 - 0.5 * (p[v] + p[u]));
      if (dv + w < d[size_t(u)]) d[size_t(u)] = dv + w, prev[size_t(u)] = v, queue.push({dv + w, u});
    }
  }
  std::vector<int> ids;
  if (!std::isfinite(d[size_t(t)])) return ids;
  for (int v = t; v >= 0; v = prev[size_t(v)]) ids.push_back(v);
  std::reverse(ids.begin(), ids.end());
  return ids;
}

double meanNearest(const VertexIndex& index, const Eigen::VectorXd& p, const std::vector<Vec3>& curve) {
  double s = 0;
  for (const Vec3& q : curve) s += p[index.nearest(q)];
  return s / double(curve.size());
}

} // namespace

CurveRefinement refineCurve(const TriMesh& mesh, const Eigen::VectorXd& p, const std::vector<Vec3>& input,
                            const CurveRefinementOptions& o) {
  if (p.size() != mesh.V.rows())
    throw std::invalid_argument("curve refinement: " + std::to_string(p.size()) + " likelihood values for " +
                                std::to_string(mesh.V.rows()) + " vertices");
  if (input.size() < 2) throw std::invalid_argument("curve refinement: the curve needs at least two points");
  if (!(o.corridorRadius > 0) || !(o.epsilon > 0) || o.endRadius < 0 || !(o.spacing > 0) || o.shiftRadius < 0 ||
      !(o.shiftStep > 0) || o.shiftPenalty < 0 || o.anchoredEnd < -1 || o.anchoredEnd > 2)
    throw std::invalid_argument("curve refinement: corridor, epsilon, spacing and shift step must be > 0, the end and "
                                "shift radii and the shift penalty >= 0, the anchored end -1, 0, 1 or 2");
  const int n = mesh.vertexCount();
  std::vector<char> inside(size_t(n), 0);
  CurveRefinement r;
  const VertexIndex index(mesh);
  const std::vector<Vec3> projected =
      o.shiftRadius > 0 && o.anchoredEnd < 0 ? shiftedToLikeliest(mesh, index, p, input, o, r.shift) : input;
  for (int v = 0; v < n; ++v)
    if (pointToPolyline(vertexPosition(mesh, v), projected) <= o.corridorRadius) inside[size_t(v)] = 1, ++r.corridorVertices;
  const CompressedRows adj = vertexNeighbours(mesh.F, n);
  const int s0 = index.nearest(projected.front(), inside), t0 = index.nearest(projected.back(), inside);
  const bool keepFirst = o.anchoredEnd == 0 || o.anchoredEnd == 2, keepLast = o.anchoredEnd == 1 || o.anchoredEnd == 2;
  const double radius0 = keepFirst ? 0.0 : o.endRadius, radius1 = keepLast ? 0.0 : o.endRadius;
  const int s = movedEnd(mesh, index, adj, p, inside, s0, radius0, o.keepSpan ? &projected.back() : nullptr);
  const int t = movedEnd(mesh, index, adj, p, inside, t0, radius1, o.keepSpan ? &projected.front() : nullptr);
  std::vector<int> ids = cheapestPath(mesh, adj, p, inside, o.epsilon, s, t);
  if (ids.empty() && (s != s0 || t != t0)) ids = cheapestPath(mesh, adj, p, inside, o.epsilon, s0, t0); // an end moved
  // into a piece of the corridor the other end does not reach (seen on 1 of 60 real pairs): keep the ends
  if (ids.empty()) {
    double gap = 0; // the likeliest cause: the curve jumps (e.g. across a thin lobe), splitting the corridor
    for (size_t k = 1; k < projected.size(); ++k) gap = std::max(gap, distance(projected[k - 1], projected[k]));
    throw std::invalid_argument("curve refinement: the curve's ends are not connected within the " +
                                std::to_string(o.corridorRadius) + " mm corridor (largest step along the curve " +
                                std::to_string(gap) + " mm)");
  }
  std::vector<Vec3> path;
  for (int v : ids) path.push_back(vertexPosition(mesh, v));
  r.endShift[0] = distance(path.front(), input.front()), r.endShift[1] = distance(path.back(), input.back());
  r.curve = path.size() > 1 ? resamplePolyline(path, false, o.spacing) : path;
  r.meanLikelihoodBefore = meanNearest(index, p, input);
  r.meanLikelihoodAfter = meanNearest(index, p, r.curve);
  return r;
}

} // namespace hepatica
