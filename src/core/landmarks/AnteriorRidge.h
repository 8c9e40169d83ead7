#pragma once
// The liver's anterior/inferior ridge from the surface alone
// (docs/landmarks.md "Session 8: ridge and notch rules"): the sharp convex
// edge between the diaphragmatic and the visceral surfaces, traced as the
// cheapest edge path between the right lobe's inferior-lateral border and
// the left lobe's lateral tip through the sharpest vertices that face anteriorly
// or inferiorly.
//
// Sharpness of a vertex = how far its geodesic neighbourhood (radius r along
// the edges, so that the other face of a thin left lobe does not count)
// falls below its tangent plane, as a mean, in units of r: ~r/(4R) on a
// sphere of radius R, ~cos(half the dihedral angle) on a crease.
#include <vector>

#include <Eigen/Dense>

class vtkPolyData;

namespace hepatica {

struct SurfaceFrame; // LandmarkProposal.h

struct RidgeOptions {
  double radius = 0;        ///< mm, sharpness scale; <= 0: radiusFraction of the bounding-box diagonal
  double radiusFraction = 0.025;
  double epsilon = 0.05;    ///< cost per mm of the sharpest vertices (keeps the path short where all are sharp)
  double sharpQuantile = 0.9; ///< sharpness at this quantile of the surface counts as fully sharp
  /// Vertices whose frame normal faces posteriorly (n_P > maxPosterior) or upward (n_S > maxSuperior) cost
  /// `offSideFactor` times more: the left lobe's posterior edge and the superior surface are not the ridge.
  double maxPosterior = 0.3, maxSuperior = 0.5, offSideFactor = 20;
  /// The ends: the vertex farthest along these frame directions (L, P, S).
  Eigen::Vector3d leftEnd{1, -0.3, -0.3}, rightEnd{-1, -0.5, -1};
};

struct AnteriorRidge {
  std::vector<int> path;     ///< vertex ids, from the patient's right end to the left end
  std::vector<double> arc;   ///< mm along the path at each vertex
  Eigen::VectorXd sharpness; ///< per surface vertex
  double radius = 0;         ///< the sharpness scale used (mm)
};

/// Per-vertex sharpness (above) with geodesic neighbourhoods of radius mm.
/// `normals`: outward unit vertex normals (n x 3).
Eigen::VectorXd surfaceSharpness(vtkPolyData* surface, const Eigen::MatrixX3d& normals, double radius);

/// Throws std::invalid_argument for a surface without triangles; the path is
/// empty when the ends are not connected.
AnteriorRidge traceAnteriorRidge(vtkPolyData* surface, const SurfaceFrame& frame, const RidgeOptions& options = {});

} // namespace hepatica
