#pragma once
// Voxel edits of one segment of a SegmentationNode: the operations behind
// the Segment Editor's tools, usable (and tested) without a GUI.
//
// Painting writes the segment's label into its layer (so it replaces other
// segments of the same layer there, and leaves segments of other layers
// alone); erasing clears only the segment's own voxels. Every call changes
// nothing outside the box it returns and fires ModifiedEvent on the node at
// most once, and only when a voxel changed. Undo is the caller's: pass a
// VoxelChangeRecorder to the calls of one stroke and record the change it
// finishes as one undo step.
//
// All geometry is in the segmentation's LPS mm (a parent transform is the
// caller's business). Voxel centres decide membership: a brush covers the
// voxels whose centres lie within the radius; a slice is the voxels the
// plane cuts through (centre within half the voxel's extent along the normal).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "scene/ImageGeometry.h"
#include "segmentation/Volume.h"

namespace hepatica {

class SegmentationNode;
class VoxelChangeRecorder;

enum class EditAction { Paint, Erase };
enum class BrushShape {
  Disc,   ///< on the slice plane only (2D brush)
  Sphere, ///< a ball (3D brush)
};

struct EditResult {
  Box box;              ///< bounding box (half-open) of the changed voxels; empty when none
  size_t changed = 0;   ///< voxels whose value changed
};

/// A brush dab, or the swept brush from `from` to `to` (a capsule, so fast
/// mouse moves leave no gaps). `planeNormal` (unit, LPS) selects the slice
/// for Disc (measured in-plane) and is ignored for Sphere. The radius is at
/// least half the smallest voxel spacing, so a dab always reaches the voxel
/// under the pointer.
/// A `recorder` (on the same node) is told of every voxel before it is
/// written, for undo; the same holds for the other edits below.
EditResult paintBrush(SegmentationNode& node, const std::string& segmentId, const Vec3& from, const Vec3& to,
                      double radiusMM, BrushShape shape, const Vec3& planeNormal, EditAction action,
                      VoxelChangeRecorder* recorder = nullptr);
inline EditResult paintBrush(SegmentationNode& node, const std::string& segmentId, const Vec3& centre,
                             double radiusMM, BrushShape shape, const Vec3& planeNormal, EditAction action,
                             VoxelChangeRecorder* recorder = nullptr) {
  return paintBrush(node, segmentId, centre, centre, radiusMM, shape, planeNormal, action, recorder);
}

enum class PolygonRegion { Inside, Outside };
enum class PolygonExtent {
  Slice,     ///< the voxels the polygon's plane cuts through
  AllSlices, ///< the prism swept by the polygon along the plane normal, through the whole grid
};

/// Scissors: a closed polygon (LPS points on a plane of unit normal
/// `planeNormal`, any orientation; the even-odd rule decides inside) paints
/// or erases the voxels inside or outside it, on the plane or through all
/// slices. Fewer than 3 points change nothing.
EditResult editPolygon(SegmentationNode& node, const std::string& segmentId, const std::vector<Vec3>& polygon,
                       const Vec3& planeNormal, PolygonRegion region, PolygonExtent extent, EditAction action,
                       VoxelChangeRecorder* recorder = nullptr);

/// Islands are 6-connected components (voxels sharing a face), as in the
/// segmentation's largest-component step. Removes the island holding
/// `voxel` (IJK); nothing when that voxel is not in the segment.
EditResult removeIsland(SegmentationNode& node, const std::string& segmentId, const std::array<int, 3>& voxel,
                        VoxelChangeRecorder* recorder = nullptr);
/// Removes every island but the largest (the first in raster order on ties).
EditResult keepLargestIsland(SegmentationNode& node, const std::string& segmentId,
                             VoxelChangeRecorder* recorder = nullptr);
/// Makes the segment exactly `mask` (nonzero = in; the segmentation's grid)
/// within its own layer, writing only the voxels that differ. Nullopt, and
/// nothing written, when `mask` covers voxels of another segment of that
/// layer: painting would take them from it (SegmentationNode::setSegmentMask
/// moves the segment to a free layer instead).
std::optional<EditResult> replaceSegmentVoxels(SegmentationNode& node, const std::string& segmentId, const Mask& mask,
                                               VoxelChangeRecorder* recorder = nullptr);
/// Number of islands of a segment.
int countIslands(const SegmentationNode& node, const std::string& segmentId);

/// The voxel (IJK) whose centre is nearest to an LPS point, false outside the grid.
bool voxelAt(const SegmentationNode& node, const Vec3& lps, std::array<int, 3>& ijk);

} // namespace hepatica
