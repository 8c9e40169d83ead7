#pragma once
// A compact triangle mesh for the mapping solvers: vertices as an n x 3
// Eigen matrix, faces as int triplets. Conversion from/to vtkPolyData keeps
// the input's vertex and triangle order when no repair was needed.
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "mesh/MeshTopology.h"
#include "scene/ImageGeometry.h"

class vtkPolyData;

namespace hepatica {

using Matrix3Xr = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TriMesh {
  Matrix3Xr V; // one row per vertex
  Faces F;     // one row per triangle (vertex indices, orientation as in the input)
  int vertexCount() const { return int(V.rows()); }
  int faceCount() const { return int(F.rows()); }
};

/// Vertex v as a point (curves, planes and locators work on Vec3; the mesh keeps Eigen rows).
inline Vec3 vertexPosition(const TriMesh& m, int v) { return {m.V(v, 0), m.V(v, 1), m.V(v, 2)}; }

/// What fromPolyData had to change; empty `changes` means the mesh is the
/// input's points and triangles in their order.
struct TriMeshConversion {
  std::vector<std::string> changes;   // human-readable, one per kind of repair
  std::vector<int> originalPoint;     // mesh vertex -> input point id
  std::vector<int> originalCell;      // mesh face -> input cell id
  bool repaired() const { return !changes.empty(); }
};

/// Triangulates polygons (fan), drops lines/vertices, points used by no
/// polygon and faces that repeat a vertex. Throws std::invalid_argument when
/// nothing is left.
TriMesh fromPolyData(vtkPolyData* poly, TriMeshConversion* conversion = nullptr);
/// Points and triangles only (no arrays).
vtkSmartPointer<vtkPolyData> toPolyData(const TriMesh& mesh);
/// The same points with new coordinates (n x 3).
vtkSmartPointer<vtkPolyData> toPolyData(const Matrix3Xr& vertices, const Faces& faces);

/// Same counts as analyzeTopology() (mesh/MeshTopology.h) but by sorting
/// edges, several times faster on large meshes (the mapping checks every input).
MeshTopology topologyOf(const TriMesh& mesh);

/// Throws std::invalid_argument naming the defect unless the mesh is one
/// closed genus-0 2-manifold; `what` names the mesh in the message.
void requireGenusZero(const TriMesh& mesh, const std::string& what = "mesh");

Eigen::VectorXd faceAreas(const Matrix3Xr& V, const Faces& F);
double meanEdgeLength(const Matrix3Xr& V, const Faces& F);
/// Enclosed volume (> 0 when the faces are oriented outward).
double signedVolume(const Matrix3Xr& V, const Faces& F);

} // namespace hepatica
