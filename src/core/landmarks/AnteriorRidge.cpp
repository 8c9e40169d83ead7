#include "landmarks/AnteriorRidge.h"
#include "landmarks/SurfacePoint3d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include "landmarks/LandmarkProposal.h"
#include "mapping/MeshAdjacency.h"

namespace hepatica {

namespace {

CompressedRows edgeGraph(vtkPolyData* s) {
  std::vector<std::pair<int, int>> edges;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < s->GetNumberOfCells(); ++c) {
    s->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 3) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = int(ids->GetId(k)), b = int(ids->GetId((k + 1) % 3));
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  if (edges.empty()) throw std::invalid_argument("surface has no triangles");
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return symmetricRows(int(s->GetNumberOfPoints()), edges);
}

using Item = std::pair<double, int>;
using MinQueue = std::priority_queue<Item, std::vector<Item>, std::greater<Item>>;

} // namespace

Eigen::VectorXd surfaceSharpness(vtkPolyData* surface, const Eigen::MatrixX3d& normals, double radius) {
  const int n = int(surface->GetNumberOfPoints());
  const CompressedRows g = edgeGraph(surface);
  std::vector<Eigen::Vector3d> p(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) p[size_t(i)] = pointOf(surface, i);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  std::vector<double> d(size_t(n), std::numeric_limits<double>::infinity());
  std::vector<int> touched;
  for (int i = 0; i < n; ++i) {
    // Dijkstra limited to the radius; `touched` resets only what it reached.
    MinQueue q;
    d[size_t(i)] = 0, touched.assign(1, i), q.push({0.0, i});
    double sum = 0;
    int count = 0;
    while (!q.empty()) {
      const auto [di, v] = q.top();
      q.pop();
      if (di > d[size_t(v)]) continue;
      if (v != i) sum += (p[size_t(v)] - p[size_t(i)]).dot(normals.row(i)), ++count;
      for (int k = g.begin(v); k < g.end(v); ++k) {
        const int w = g.at(k);
        const double dw = di + (p[size_t(w)] - p[size_t(v)]).norm();
        if (dw <= radius && dw < d[size_t(w)]) {
          if (std::isinf(d[size_t(w)])) touched.push_back(w);
          d[size_t(w)] = dw, q.push({dw, w});
        }
      }
    }
    for (int v : touched) d[size_t(v)] = std::numeric_limits<double>::infinity();
    if (count > 0) out[i] = -sum / double(count) / radius;
  }
  return out;
}

AnteriorRidge traceAnteriorRidge(vtkPolyData* surface, const SurfaceFrame& frame, const RidgeOptions& o) {
  const int n = int(surface->GetNumberOfPoints());
  const Eigen::MatrixX3d normals = outwardVertexNormals(surface);
  AnteriorRidge r;
  r.radius = o.radius > 0 ? o.radius : o.radiusFraction * (frame.hi - frame.lo).norm();
  r.sharpness = surfaceSharpness(surface, normals, r.radius);
  std::vector<double> sorted(r.sharpness.data(), r.sharpness.data() + n);
  const size_t qi = size_t(std::clamp(o.sharpQuantile, 0.0, 1.0) * (n - 1));
  std::nth_element(sorted.begin(), sorted.begin() + long(qi), sorted.end());
  const double full = std::max(1e-9, sorted[qi]);

  std::vector<double> vertexCost(static_cast<size_t>(n));
  Eigen::MatrixX3d q(n, 3); // frame coordinates (mm)
  for (int i = 0; i < n; ++i) {
    q.row(i) = (frame.axes.transpose() * (pointOf(surface, i) - frame.centre)).transpose();
    const Eigen::Vector3d nf = frame.axes.transpose() * normals.row(i).transpose();
    const double s = std::clamp(r.sharpness[i] / full, 0.0, 1.0);
    const bool offSide = nf[1] > o.maxPosterior || nf[2] > o.maxSuperior;
    vertexCost[size_t(i)] = (o.epsilon + 1.0 - s) * (offSide ? o.offSideFactor : 1.0);
  }
  Eigen::Index from = 0, to = 0;
  (q * o.rightEnd.normalized()).maxCoeff(&from);
  (q * o.leftEnd.normalized()).maxCoeff(&to);

  const CompressedRows g = edgeGraph(surface);
  std::vector<double> d(size_t(n), std::numeric_limits<double>::infinity());
  std::vector<int> prev(size_t(n), -1);
  MinQueue queue;
  d[size_t(from)] = 0, queue.push({0.0, int(from)});
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[size_t(v)]) continue;
    if (v == int(to)) break;
    for (int k = g.begin(v); k < g.end(v); ++k) {
      const int w = g.at(k);
      const double len = (q.row(w) - q.row(v)).norm();
      const double dw = dv + len * 0.5 * (vertexCost[size_t(v)] + vertexCost[size_t(w)]);
      if (dw < d[size_t(w)]) d[size_t(w)] = dw, prev[size_t(w)] = v, queue.push({dw, w});
    }
  }
  if (std::isinf(d[size_t(to)])) return r;
  for (int v = int(to); v >= 0; v = prev[size_t(v)]) r.path.push_back(v);
  std::reverse(r.path.begin(), r.path.end());
  r.arc.assign(1, 0.0);
  for (size_t k = 1; k < r.path.size(); ++k) r.arc.push_back(r.arc.back() + (q.row(r.path[k]) - q.row(r.path[k - 1])).norm());
  return r;
}

} // namespace hepatica
