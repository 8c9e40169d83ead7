#pragma once
// Logic of the Segment Editor module (Qt-free): the segment being edited,
// brush strokes, scissors, islands and the paper's "re-apply anatomical
// constraints" step, each change one undo step of the scene's UndoStack.
//
// A stroke (press - drag - release) is one step, opened by its first dab
// that changes a voxel, so clicks that change nothing leave no step. Strokes,
// scissors, islands and the constraints keep only the voxels they changed
// (VoxelChange), not a copy of the segmentation. Points
// are in the segmentation's own LPS frame (the caller maps world points
// through the inverse of a parent transform).
#include <memory>
#include <string>
#include <vector>

#include "editing/SegmentEditing.h"
#include "editing/VoxelChange.h"
#include "scene/Node.h"
#include "scene/ImageGeometry.h"
#include "segmentation/AnatomicalPostProcessing.h"
#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

class Scene;
class SegmentationNode;
class VolumeNode;

class SegmentEditorLogic {
public:
  explicit SegmentEditorLogic(Scene* scene) : scene_(scene) {}
  Scene* scene() const { return scene_; }

  // --- what is edited ---------------------------------------------------------
  void setTarget(SegmentationNode* node, const std::string& segmentId);
  /// Null when the node left the scene or the segment was removed.
  SegmentationNode* segmentation() const;
  const std::string& segmentId() const { return segmentId_; }
  bool hasTarget() const { return segmentation() != nullptr; }

  /// A new, empty segmentation on a volume's grid (referencing it) with one
  /// segment "Segment_1"-like `segmentName`; undoable. Becomes the target.
  SegmentationNode* createSegmentation(VolumeNode* volume, const std::string& segmentName = "Liver");
  /// A new segment in the target segmentation; undoable. Becomes the target.
  std::string addSegment(const std::string& name);

  // --- brush ------------------------------------------------------------------
  double brushDiameterMM() const { return diameter_; }
  void setBrushDiameterMM(double mm);
  BrushShape brushShape() const { return shape_; }
  void setBrushShape(BrushShape s) { shape_ = s; }

  /// Starts a stroke with a dab at `lps`; `normal` is the slice view's normal.
  void beginStroke(EditAction action, const Vec3& lps, const Vec3& normal);
  /// Sweeps the brush from the last point to `lps`.
  void continueStroke(const Vec3& lps);
  /// Ends the stroke; returns the voxels it changed.
  size_t endStroke();
  bool inStroke() const { return stroking_; }

  // --- one-shot tools ----------------------------------------------------------
  /// Scissors; returns the voxels changed (0: nothing, no undo step).
  size_t cut(const std::vector<Vec3>& polygon, const Vec3& normal, PolygonRegion region, PolygonExtent extent,
             EditAction action);
  /// Removes the island under an LPS point.
  size_t removeIslandAt(const Vec3& lps);
  size_t keepLargestIsland();

  // --- re-apply anatomical constraints (paper §2.6, the IVC workflow) ----------
  /// The post-processing of the best segmentation pipeline without its
  /// bottleneck search: the user's cut is authoritative.
  static PostProcessingParameters defaultConstraints();
  /// Everything the computation needs, copied so it can run off the GUI
  /// thread while the scene stays untouched.
  struct ConstraintJob {
    std::string nodeID, segmentId;
    unsigned long layerTime = 0; ///< the layer's MTime when copied: later edits refuse the result
    Mask mask;
    Volume<float> ct; ///< empty when no CT on the same grid was given
    PostProcessingParameters params;
  };
  /// std::invalid_argument without a target.
  ConstraintJob prepareConstraints(const VolumeNode* ct, const PostProcessingParameters& params) const;
  /// Cancelled (from `progress`) stops it within a slice.
  static Mask computeConstraints(const ConstraintJob& job, int threads = 2, Progress& progress = noProgress());
  /// Writes the result as one undo step that keeps only the changed voxels
  /// (a snapshot only when the result covers another segment of the
  /// segment's layer); returns the voxels changed.
  size_t applyConstraints(const ConstraintJob& job, const Mask& result);
  /// The three above in a row.
  size_t reapplyAnatomicalConstraints(const VolumeNode* ct, const PostProcessingParameters& params = defaultConstraints());

private:
  EditResult dab(const Vec3& from, const Vec3& to);
  /// Runs `edit(node, recorder)` on the target and records what it changed
  /// as one undo step; returns the voxels changed.
  template <class Edit> size_t recordedEdit(const std::string& label, Edit edit);

  Scene* scene_;
  std::string nodeID_, segmentId_;
  double diameter_ = 10.0;
  BrushShape shape_ = BrushShape::Disc;
  // Stroke state
  bool stroking_ = false, stepOpen_ = false;
  EditAction action_ = EditAction::Paint;
  Vec3 last_{0, 0, 0}, normal_{0, 0, 1};
  size_t strokeChanged_ = 0;
  std::unique_ptr<VoxelChangeRecorder> recorder_; // the stroke's voxels before it
};

} // namespace hepatica
