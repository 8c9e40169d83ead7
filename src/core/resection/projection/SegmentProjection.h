#pragma once
// Functional segments of the target liver carried onto the source liver
// through a projection route (CurveProjection.h), voxel by voxel on the
// source's own grid.
//
// Surface: each source surface point takes the target's label where the
// spherical correspondence sends it (pullBackSourcePoints). Interior: the
// correspondence is only defined on the surfaces, so it is extended into the
// source volume HARMONICALLY - the map phi: source -> target is fixed on the
// source's boundary and solves Laplace's equation (6-neighbour, spacing
// weighted) inside, on a coarse grid (default 2 mm) interpolated trilinearly
// to every voxel - and each source voxel takes the target's label at phi(x).
// Why harmonic rather than "label of the nearest surface point": the target's
// interior segment boundaries (which follow its vessels, e.g. the caudate
// segment I behind the hilum) are carried over instead of being replaced by
// the source's medial surfaces, and any rigid or affine relation between the
// livers is reproduced exactly (linear maps are harmonic), so a liver and its
// moved copy exchange segments voxel for voxel up to voxelisation. phi may
// fold where the two livers differ strongly in shape; the labels stay a
// partition regardless (every liver voxel gets one segment).
//
// Voxels whose phi(x) lands outside every target segment take the nearest
// labelled target voxel within `searchVoxels`; the few left after that (a
// liver part the target's segments do not reach) take the label of the
// nearest labelled source voxel (6-connected flood inside the liver), and
// are counted.
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "resection/LiverGrid.h"
#include "resection/projection/CurveProjection.h"

namespace hepatica {

class SegmentationNode;

struct SegmentProjectionOptions {
  double gridSpacing = 2.0; ///< mm, the grid the harmonic extension is solved on
  int searchVoxels = 3;     ///< target voxels searched around phi(x) when it falls outside every segment
};

struct ProjectedSegmentVolume {
  std::string name;
  double sourceML = 0; ///< projected, on the source liver
  double targetML = 0; ///< the target segment it came from
};

struct SegmentProjectionResult {
  vtkSmartPointer<SegmentationNode> segments; ///< on the source liver's grid; names, colours, ids of the target's
  std::vector<ProjectedSegmentVolume> volumes; ///< in the target's segment order
  double sourceLiverML = 0;
  size_t outsideTargetVoxels = 0; ///< labelled by the flood fill (phi(x) far from every target segment)
  int harmonicUnknowns = 0;
  int solverIterations = 0; ///< conjugate gradients, the slowest of the three coordinates
  double seconds = 0;
};

/// `sourceLiver`: the source liver's voxels (nonzero = liver), in the frame of
/// the route's source surface. `targetSegments`: segments over the target
/// liver, in the frame of the route's target surface (overlaps: the first
/// segment wins). Throws std::invalid_argument for an empty liver or no
/// segments, and when the label and its surface do not overlap (different frames).
SegmentProjectionResult projectSegments(const ProjectionRoute& route, const SegmentationNode& targetSegments,
                                        const PlacedMask& sourceLiver, const SegmentProjectionOptions& options = {},
                                        Progress& progress = noProgress());

} // namespace hepatica
