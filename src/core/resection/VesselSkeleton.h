#pragma once
// Centre lines of a vessel tree from its voxel mask, as a tree of points
// with radii (TEASAR: Sato et al., "TEASAR: tree-structure extraction
// algorithm for accurate and robust skeletons", Pacific Graphics 2000):
// from a root, repeatedly trace the farthest voxel not yet covered back to
// the tree along a path that a distance-to-wall penalty keeps on the centre
// line, then mark a ball around the new branch as covered.
#include <vector>

#include "resection/LiverGrid.h"
#include "util/Progress.h"

namespace hepatica {

struct VesselSkeleton {
  std::vector<Vec3> points;   ///< LPS mm (voxel centres on the centre line)
  std::vector<double> radius; ///< mm: distance from the point to the nearest voxel outside the vessel
  std::vector<int> parent;    ///< towards the root; -1 at the root
  int root = -1;

  int size() const { return int(points.size()); }
  std::vector<std::vector<int>> children() const;
  /// Nodes with no child (the root excluded unless it is the only node).
  std::vector<int> leaves() const;
  /// Makes `node` the root (the tree's edges stay, their direction flips).
  void reroot(int node);
  /// Nodes in an order where every parent precedes its children.
  std::vector<int> topologicalOrder() const;
};

struct SkeletonOptions {
  /// Side branches whose new part is shorter are dropped (wall bumps, not vessels).
  double minBranchLengthMM = 6.0;
  /// Covered ball around a traced branch: scale * radius + offset (mm).
  double coverScale = 1.6;
  double coverOffsetMM = 2.0;
  /// Centre-line penalty on each step: 1 + scale * (1 - r / r_max)^exponent.
  double penaltyScale = 5000.0;
  double penaltyExponent = 16.0;
  int threads = 0;
};

struct SkeletonResult {
  VesselSkeleton skeleton;
  size_t vesselVoxels = 0;     ///< nonzero voxels of the input
  size_t droppedVoxels = 0;    ///< in components other than the largest (not skeletonised)
};

/// Skeleton of the largest 26-connected component of `vessel`. Throws
/// std::invalid_argument when the mask is empty. `what` names it in messages.
SkeletonResult skeletonizeVessels(const PlacedMask& vessel, const std::string& what,
                                  const SkeletonOptions& options = {}, Progress& progress = noProgress());

} // namespace hepatica
