#pragma once
// A surface that folds through itself wholesale (decimated exports whose thin
// parts cross each other) rebuilt from its inside: a voxel grid marked by
// winding numbers along rays in the three axis directions (majority vote),
// the largest piece kept, cavities filled, and the boundary turned back into
// a surface with surfaceFromMask (docs/surface.md "Volumetric rebuild").
#include <array>
#include <cstddef>

#include "mesh/CgalMeshOps.h"
#include "util/Progress.h"

namespace hepatica {

struct VolumetricRebuildOptions {
  /// Voxel edge: the mean edge length / voxelsPerEdge, at most maxVoxelSize
  /// (mesh units, mm), made coarser until the grid has at most maxVoxels.
  double voxelsPerEdge = 4;
  double maxVoxelSize = 1.0;
  size_t maxVoxels = 12'000'000;
  /// Morphological closing of the inside (a cube of this half-width, mm);
  /// 0 = none. Closes tunnels narrower than about twice the radius, and
  /// fills notches as well.
  double closingRadius = 0;
  /// The rebuilt surface is decimated to about this many vertices (0 = keep
  /// the marching-cubes resolution).
  int targetVertices = 10000;
};

struct VolumetricRebuildReport {
  double voxelSize = 0;
  std::array<int, 3> dims{};
  size_t insideVoxels = 0;       ///< after the vote, before clean-up
  size_t droppedVoxels = 0;      ///< inside voxels of the smaller pieces
  size_t filledCavityVoxels = 0; ///< enclosed outside voxels made inside
  size_t closedVoxels = 0;       ///< added by the closing
  size_t pieces = 0;             ///< 6-connected inside pieces before keeping the largest
};

/// `surface`: closed, each component consistently oriented, overall outward
/// (folds may cross). Inside = a winding number >= 1 (the union of the
/// folds) along at least two of the three axis directions. Throws
/// std::invalid_argument when nothing is inside.
TriangleSoup volumetricRebuild(const TriangleSoup& surface, const VolumetricRebuildOptions& options,
                               VolumetricRebuildReport& report, Progress& progress = noProgress());

/// Distances between two surfaces, sampled at the vertices and face
/// centroids of each onto the triangles of the other.
struct SurfaceDistance {
  double meanAtoB = 0, maxAtoB = 0, meanBtoA = 0, maxBtoA = 0;
  double hausdorff() const { return maxAtoB > maxBtoA ? maxAtoB : maxBtoA; }
};
SurfaceDistance surfaceDistance(const TriangleSoup& a, const TriangleSoup& b);

} // namespace hepatica
