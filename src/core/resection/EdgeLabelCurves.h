#pragma once
// Curves given as labelled mesh edges, MeshCNN style (the TSMCN liver
// meshes): an .edges file with one "v0 v1" pair (0-based vertex ids) per
// line and an .eseg file with one integer label per line for the edge on
// the same line (there: 1 background, 2 falciform ligament, 3 ridge). The
// edges of one label are chained into ordered polylines.
#include <array>
#include <string>
#include <vector>

#include "mapping/TriMesh.h"
#include "resection/ResectionPaths.h"

namespace hepatica {

struct LabelledEdges {
  std::vector<std::array<int, 2>> edges;
  std::vector<int> labels; ///< one per edge
};

/// Throws io::IOError naming the file and line for malformed or mismatched files.
LabelledEdges readMeshCnnEdges(const std::string& edgesPath, const std::string& esegPath);

/// Vertex chains of the edges with `label`: a chain runs between vertices
/// that are not simple pass-throughs (ends and junctions) or around a loop.
/// Longest first (by the number of edges).
std::vector<std::vector<int>> chainEdges(const LabelledEdges& edges, int label);

/// The longest path (in mm) through the label's edges — the curve's main
/// course, with short side spurs and gaps between pieces left out — as a
/// named curve on the mesh. `vertices` are the mesh's points in file order
/// (the ids the .edges file uses). Throws std::invalid_argument when the
/// label has no edges or refers to vertices the mesh lacks.
SurfaceCurve labelledCurve(const Matrix3Xr& vertices, const LabelledEdges& edges, int label, const std::string& name);

} // namespace hepatica
