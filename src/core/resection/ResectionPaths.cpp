#include "resection/ResectionPaths.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "scene/MarkupsNode.h"

namespace hepatica {

namespace {

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

} // namespace

double SurfaceCurve::length() const {
  double l = 0;
  for (size_t i = 1; i < points.size(); ++i) l += dist(points[i - 1], points[i]);
  if (closed && points.size() > 2) l += dist(points.back(), points.front());
  return l;
}

const std::vector<PathDefinition>& standardResectionPaths() {
  static const std::vector<PathDefinition> paths = {
      {"LHV", {4}, {2, 3}}, {"MHV", {5, 8}, {4}}, {"RHV", {6, 7}, {5, 8}}, {"LPV", {2}, {3}}, {"RPV", {5, 6}, {7, 8}}};
  return paths;
}

std::vector<int> vertexSegments(const TriMesh& mesh, const PlacedMask& labels, int searchVoxels) {
  std::vector<int> out(mesh.vertexCount(), 0);
  const Mask& m = labels.mask;
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    const Vec3 p = vertexPosition(mesh, v);
    const Vec3 ijk = labels.geometry.physicalToIndex(p);
    const int c[3] = {int(std::lround(ijk[0])), int(std::lround(ijk[1])), int(std::lround(ijk[2]))};
    double best = 1e300;
    for (int dz = -searchVoxels; dz <= searchVoxels; ++dz)
      for (int dy = -searchVoxels; dy <= searchVoxels; ++dy)
        for (int dx = -searchVoxels; dx <= searchVoxels; ++dx) {
          const int i = c[0] + dx, j = c[1] + dy, k = c[2] + dz;
          if (!m.contains(i, j, k) || !m.at(i, j, k)) continue;
          const double d = std::pow((i - ijk[0]) * m.spacing[0], 2) + std::pow((j - ijk[1]) * m.spacing[1], 2) +
                           std::pow((k - ijk[2]) * m.spacing[2], 2);
          if (d < best) best = d, out[v] = m.at(i, j, k);
        }
  }
  return out;
}

std::vector<SurfaceCurve> boundaryCurves(const TriMesh& mesh, const std::vector<int>& vertexLabel,
                                         const PathDefinition& path) {
  auto side = [&](int v) {
    const int l = vertexLabel[v];
    if (std::find(path.sideA.begin(), path.sideA.end(), l) != path.sideA.end()) return 1;
    if (std::find(path.sideB.begin(), path.sideB.end(), l) != path.sideB.end()) return 2;
    return 0;
  };
  std::unordered_map<uint64_t, int> id;
  std::vector<Vec3> mid;
  std::vector<std::vector<int>> link;
  auto crossing = [&](int a, int b) {
    const int sa = side(a), sb = side(b);
    if (!sa || !sb || sa == sb) return -1;
    auto [it, added] = id.emplace(edgeKey(a, b), int(mid.size()));
    if (added) {
      mid.push_back({(mesh.V(a, 0) + mesh.V(b, 0)) / 2, (mesh.V(a, 1) + mesh.V(b, 1)) / 2, (mesh.V(a, 2) + mesh.V(b, 2)) / 2});
      link.emplace_back();
    }
    return it->second;
  };
  for (int f = 0; f < mesh.faceCount(); ++f) {
    int e[3], n = 0;
    for (int c = 0; c < 3; ++c) {
      const int x = crossing(mesh.F(f, c), mesh.F(f, (c + 1) % 3));
      if (x >= 0) e[n++] = x;
    }
    if (n == 2) link[e[0]].push_back(e[1]), link[e[1]].push_back(e[0]);
  }
  std::vector<uint8_t> used(mid.size(), 0);
  std::vector<SurfaceCurve> out;
  auto walk = [&](int start) {
    SurfaceCurve c;
    c.name = path.name;
    int prev = -1, cur = start;
    while (cur >= 0 && !used[cur]) {
      used[cur] = 1;
      c.points.push_back(mid[cur]);
      int next = -1;
      for (int w : link[cur])
        if (w != prev && !used[w]) { next = w; break; }
      if (next < 0)
        for (int w : link[cur])
          if (w == start && c.points.size() > 2) c.closed = true;
      prev = cur;
      cur = next;
    }
    return c;
  };
  for (size_t s = 0; s < mid.size(); ++s) // open pieces first, from their ends
    if (!used[s] && link[s].size() <= 1) out.push_back(walk(int(s)));
  for (size_t s = 0; s < mid.size(); ++s)
    if (!used[s]) out.push_back(walk(int(s)));
  for (SurfaceCurve& c : out)
    if (!c.closed && c.points.size() > 1 && c.points.front()[2] < c.points.back()[2])
      std::reverse(c.points.begin(), c.points.end());
  std::sort(out.begin(), out.end(), [](const SurfaceCurve& a, const SurfaceCurve& b) { return a.length() > b.length(); });
  return out;
}

std::vector<Vec3> resamplePolyline(const std::vector<Vec3>& points, bool closed, double spacing) {
  if (points.size() < 2 || spacing <= 0) return points;
  std::vector<Vec3> in = points;
  if (closed) in.push_back(points.front());
  std::vector<Vec3> out{in.front()};
  double carried = 0; // distance along the polyline since the last output point
  for (size_t i = 1; i < in.size(); ++i) {
    const double len = dist(in[i - 1], in[i]);
    double t = spacing - carried;
    while (t <= len) {
      const double u = t / len;
      out.push_back({in[i - 1][0] + u * (in[i][0] - in[i - 1][0]), in[i - 1][1] + u * (in[i][1] - in[i - 1][1]),
                     in[i - 1][2] + u * (in[i][2] - in[i - 1][2])});
      t += spacing;
    }
    carried = len - (t - spacing);
  }
  if (closed) {
    if (out.size() > 1 && dist(out.back(), in.front()) < 0.5 * spacing) out.pop_back();
  } else if (dist(out.back(), in.back()) > 1e-9) {
    if (out.size() > 1 && dist(out.back(), in.back()) < 0.5 * spacing) out.back() = in.back();
    else out.push_back(in.back());
  }
  return out;
}

vtkSmartPointer<MarkupsNode> curveToMarkups(const SurfaceCurve& curve) {
  auto node = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
  node->setName(curve.name);
  node->setType(curve.closed ? MarkupsNode::Type::ClosedCurve : MarkupsNode::Type::OpenCurve);
  for (const Vec3& p : curve.points) node->addPoint(p);
  return node;
}

SurfaceCurve curveFromMarkups(const MarkupsNode& node) {
  const bool closed = node.type() == MarkupsNode::Type::ClosedCurve;
  if (!closed && node.type() != MarkupsNode::Type::OpenCurve)
    throw std::invalid_argument("markup '" + node.name() + "' is not a curve");
  if (node.pointCount() == 0) throw std::invalid_argument("curve '" + node.name() + "' has no points");
  SurfaceCurve c;
  c.name = node.name();
  c.closed = closed;
  for (int i = 0; i < node.pointCount(); ++i) c.points.push_back(node.point(i).position);
  return c;
}

} // namespace hepatica
