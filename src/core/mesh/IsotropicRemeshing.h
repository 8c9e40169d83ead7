#pragma once
// Isotropic remeshing of a closed surface to a target vertex count (the
// paper resamples to 12k vertices) or a target edge length, with CGAL's
// PMP::isotropic_remeshing (split / collapse / flip / tangential relaxation,
// projected back onto the input surface).
#include <cstddef>

#include <vtkSmartPointer.h>

#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

struct RemeshOptions {
  /// Used when targetEdgeLength is 0.
  int targetVertices = 12000;
  /// In mesh units (mm); > 0 overrides targetVertices.
  double targetEdgeLength = 0;
  /// CGAL remeshing iterations per attempt.
  int iterations = 3;
  /// Accepted relative deviation from targetVertices.
  double tolerance = 0.05;
  /// Remeshing runs with the edge length corrected from the achieved count.
  int maxAttempts = 5;
};

struct RemeshReport {
  int targetVertices = 0;  // 0 when an edge length was given
  double edgeLength = 0;   // the one finally used
  size_t vertices = 0, faces = 0;
  int attempts = 0;
  bool withinTolerance = true;
  double volumeBefore = 0, volumeAfter = 0;
  long genus = 0;
  double seconds = 0;
};

/// Edge length of equilateral triangles giving about n vertices on a closed
/// genus-0 surface of this area (F = 2V - 4, F = A / (sqrt(3)/4 L^2)).
double edgeLengthForVertexCount(double area, int vertices);

/// The input must be a closed, consistently oriented 2-manifold (repair it
/// first); throws std::invalid_argument otherwise and std::runtime_error
/// when remeshing changed the topology.
vtkSmartPointer<vtkPolyData> remeshIsotropic(vtkPolyData* mesh, const RemeshOptions& options = {},
                                             RemeshReport* report = nullptr, Progress& progress = noProgress());

} // namespace hepatica
