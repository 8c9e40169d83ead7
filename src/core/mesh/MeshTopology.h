#pragma once
// Topological facts about a triangle surface: components, boundary and
// non-manifold edges, Euler characteristic and genus (when closed).
#include <cstddef>

class vtkPolyData;

namespace hepatica {

struct MeshTopology {
  size_t vertices = 0;      // vertices used by at least one face
  size_t edges = 0;         // distinct undirected edges
  size_t faces = 0;         // polygons (triangles after triangulation)
  size_t components = 0;    // face-connected components
  size_t boundaryEdges = 0; // edges with one face
  size_t nonManifoldEdges = 0; // edges with three or more faces
  long eulerCharacteristic = 0; // V - E + F
  bool closed() const { return faces > 0 && boundaryEdges == 0 && nonManifoldEdges == 0; }
  /// Total genus of a closed mesh, from chi = 2C - 2g; -1 when not closed.
  long genus() const { return closed() ? (2 * long(components) - eulerCharacteristic) / 2 : -1; }
};

/// Polygons only (lines and vertices ignored); polygons with n > 3 sides count as n-2 triangles.
MeshTopology analyzeTopology(vtkPolyData* mesh);

} // namespace hepatica
