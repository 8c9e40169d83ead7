#pragma once
// Landmarks for the maps: surface points snapped to mesh vertices, and
// source/target point lists matched by label (markups .mrk.json).
//
// Matching rule: a landmark pairs with the target landmark of the same label
// (exact, case-sensitive). A subset entry names a label; when no point has
// that label and the entry is a number k, it means the k-th point (1-based)
// of each file. Without a subset every label must occur in both files.
#include <string>
#include <vector>

#include "mapping/TriMesh.h"

namespace hepatica {

class MarkupsNode;

struct LabeledPoints {
  std::vector<std::string> labels;
  Matrix3Xr points; // one row per label
};

/// The defined control points of the node(s), in file order (Undefined/Preview points are skipped).
LabeledPoints labeledPoints(const std::vector<const MarkupsNode*>& nodes);

struct LandmarkPairs {
  std::vector<std::string> labels;
  Matrix3Xr source, target;
};

/// Throws std::invalid_argument for mismatched sets (labels on one side
/// only, repeated labels, subset entries not found) or fewer than 3 pairs.
LandmarkPairs matchLandmarks(const LabeledPoints& source, const LabeledPoints& target,
                             const std::vector<std::string>& subset = {});

struct SnappedLandmarks {
  std::vector<int> vertices;
  std::vector<double> distances;   // point to its vertex
  std::vector<std::string> warnings;
};

/// Nearest vertex of each point; a warning for each point farther than
/// `warnDistance` (negative: twice the mean edge length) from the mesh.
SnappedLandmarks snapToVertices(const TriMesh& mesh, const Matrix3Xr& points, const std::vector<std::string>& labels,
                                double warnDistance = -1.0);

} // namespace hepatica
