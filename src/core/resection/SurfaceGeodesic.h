#pragma once
// Shortest paths on a triangle surface between picked points, for drawing
// resection curves by hand: Dijkstra on a graph of the mesh vertices plus
// `steinerPoints` evenly spaced points on every edge, joined across each
// triangle, so paths may cross faces instead of zig-zagging along edges
// (with 3 points per edge the length is within 2 % of the true
// geodesic on regular meshes; 0 = plain edge paths).
#include <vector>

#include "mapping/TriMesh.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

class SurfaceGraph {
public:
  explicit SurfaceGraph(const TriMesh& mesh, int steinerPoints = 3);
  int nearestVertex(const Vec3& p) const;
  /// Points from the vertex nearest `from` to the vertex nearest `to`, all on the surface.
  std::vector<Vec3> shortestPath(const Vec3& from, const Vec3& to, double* length = nullptr) const;
  int nodeCount() const { return int(position_.size()); }

private:
  std::vector<Vec3> position_;
  std::vector<int> start_, target_; // CSR adjacency
  std::vector<double> weight_;
  int vertices_ = 0;
};

/// A curve through the control points (in order; back to the first when
/// closed) following the surface between consecutive points.
std::vector<Vec3> surfaceCurveThrough(const SurfaceGraph& graph, const std::vector<Vec3>& controlPoints, bool closed,
                                      double* length = nullptr);

} // namespace hepatica
