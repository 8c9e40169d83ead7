#include "mapping/CoarseSphereMesh.h"

#include <map>
#include <stdexcept>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include "mapping/MeshAdjacency.h"

namespace hepatica {

namespace {

std::vector<int> spreadWithRings(const CompressedRows& neighbours, const std::vector<int>& required, int rings) {
  const int n = neighbours.rows();
  std::vector<char> covered(size_t(n), 0), kept(size_t(n), 0);
  std::vector<int> stamp(size_t(n), -1), frontier, next, out;
  auto keep = [&](int v) {
    kept[size_t(v)] = 1;
    out.push_back(v);
    // Mark everything within `rings` edges (a bounded breadth-first search).
    frontier.assign(1, v);
    stamp[size_t(v)] = v;
    covered[size_t(v)] = 1;
    for (int r = 0; r < rings && !frontier.empty(); ++r, frontier.swap(next)) {
      next.clear();
      for (int u : frontier)
        for (int k = neighbours.begin(u); k < neighbours.end(u); ++k) {
          const int w = neighbours.at(k);
          if (stamp[size_t(w)] == v) continue;
          stamp[size_t(w)] = v, covered[size_t(w)] = 1, next.push_back(w);
        }
    }
  };
  for (int v : required)
    if (!kept[size_t(v)]) keep(v);
  for (int v = 0; v < n; ++v)
    if (!covered[size_t(v)]) keep(v);
  return out;
}

} // namespace

std::vector<int> spreadVertices(const Faces& F, int vertexCount, const std::vector<int>& required, int target, int* ringsUsed) {
  const CompressedRows neighbours = vertexNeighbours(F, vertexCount);
  std::vector<int> out;
  for (int rings = 1;; ++rings) {
    out = spreadWithRings(neighbours, required, rings);
    // Beyond 32 rings the spread no longer thins (a mesh of a few huge faces).
    if (int(out.size()) <= target || rings == 32) {
      if (ringsUsed) *ringsUsed = rings;
      return out;
    }
  }
}

Faces sphericalDelaunay(const Matrix3Xr& points, double orientation) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  const Eigen::Index n = points.rows();
  if (n < 4) throw std::runtime_error("spherical Delaunay triangulation: " + std::to_string(n) + " points, at least 4 needed");
  std::vector<Point> input;
  input.reserve(size_t(n));
  std::map<std::array<double, 3>, int> index;
  for (Eigen::Index i = 0; i < n; ++i) {
    input.emplace_back(points(i, 0), points(i, 1), points(i, 2));
    if (!index.emplace(std::array<double, 3>{points(i, 0), points(i, 1), points(i, 2)}, int(i)).second)
      throw std::runtime_error("spherical Delaunay triangulation: point " + std::to_string(i) + " repeats an earlier one");
  }
  CGAL::Surface_mesh<Point> hull;
  CGAL::convex_hull_3(input.begin(), input.end(), hull);
  if (Eigen::Index(hull.number_of_vertices()) != n)
    throw std::runtime_error("spherical Delaunay triangulation: " + std::to_string(n - Eigen::Index(hull.number_of_vertices())) +
                             " of " + std::to_string(n) + " points are not corners of their convex hull (too close together)");
  Faces F(Eigen::Index(hull.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (const auto f : hull.faces()) {
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      const Point& p = hull.point(v);
      F(row, k++) = index.at({p.x(), p.y(), p.z()});
    }
    if (k != 3) throw std::runtime_error("spherical Delaunay triangulation: a hull face has " + std::to_string(k) + " corners");
    if (orientation < 0) std::swap(F(row, 1), F(row, 2));
    ++row;
  }
  return F;
}

} // namespace hepatica
