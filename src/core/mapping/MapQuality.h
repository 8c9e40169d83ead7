#pragma once
// Quality of a spherical map: angle distortion per corner (surface angle vs
// the angle of the corresponding flat triangle on the sphere, in degrees,
// as the reference implementation measures it) with its histogram, area
// distortion per face, flipped triangles, and landmark mismatch.
#include <stdexcept>
#include <string>
#include <vector>

#include "mapping/TriMesh.h"

namespace hepatica {

struct MapQualityOptions {
  int histogramBins = 60;        // over [-histogramRange, +histogramRange]
  double histogramRange = 30.0;  // degrees; differences outside go to the end bins
};

struct MapQuality {
  Eigen::VectorXd angleDifference; // per corner (face * 3 + k): sphere angle - surface angle, degrees
  double angleDistortionMean = 0, angleDistortionSd = 0, angleDistortionMax = 0; // of |difference|
  std::vector<double> histogramEdges; // bins + 1 edges, degrees
  std::vector<int> histogramCounts;   // signed differences per bin
  Eigen::VectorXd areaLogRatio;       // per face: log((sphere area / sphere total) / (surface area / surface total))
  double areaDistortionMean = 0;      // mean |areaLogRatio|
  int flippedTriangles = 0;           // orientation on the sphere differs from the surface's
};

/// Thrown (with requireBijective) when a spherical or FLASH map stays folded:
/// a folded map is never returned. The CLI reports it as bad input (exit 2),
/// prefixed with the mesh's path.
struct FoldedMapError : std::runtime_error {
  FoldedMapError(const std::string& what, int folded) : std::runtime_error(what), foldedTriangles(folded) {}
  int foldedTriangles;
};

MapQuality evaluateMap(const TriMesh& mesh, const Matrix3Xr& sphere, const MapQualityOptions& options = {});

/// Corner angles (radians) of every face, face * 3 + k.
Eigen::VectorXd cornerAngles(const Matrix3Xr& V, const Faces& F);

struct LandmarkMismatch {
  double mean = 0, max = 0; // Euclidean (chord) distances on the unit sphere
  double meanEdgeLength = 0; // of the sphere mesh, for scale
};
/// Distances between sphere(landmarks[i]) and targets.row(i).
LandmarkMismatch landmarkMismatch(const Matrix3Xr& sphere, const Faces& F, const std::vector<int>& landmarks,
                                  const Matrix3Xr& targets);

} // namespace hepatica
