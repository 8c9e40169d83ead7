#pragma once
// Logic of the Resection Projection module (Qt-free): a target liver's
// resection curves projected onto a source liver through landmark-aligned
// spherical maps - directly or through a reference liver - for one or more
// landmark subsets, compared with the source's own curves (the paper's
// Table 4 statistics and Figure 10 chart). The same run as `hepatica-cli
// project` (core resection/projection/ProjectionStudy.h), on scene nodes.
//
//   gather()  - GUI thread: checks the inputs and copies them out of the scene
//   compute() - any thread: maps, aligns, projects (Progress, Cancelled)
//   apply()   - GUI thread: adds the projected curves (one undo step)
#include <cstdint>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "plot/Figure.h"
#include "resection/projection/ProjectionStudy.h"
#include "resection/projection/SegmentProjection.h"
#include "util/Progress.h"

namespace hepatica {

class MarkupsNode;
class Scene;
class SegmentationNode;

struct ResectionProjectionParameters {
  std::string sourceModelID, targetModelID, sourceLandmarksID, targetLandmarksID;
  std::string referenceModelID, referenceLandmarksID; ///< both empty: direct projection
  std::vector<std::string> targetCurveIDs, sourceCurveIDs; ///< source curves optional (for the distances)
  /// Optional segment projection (first subset's route): segments over the
  /// target liver, and the source liver's voxels (every segment of it).
  std::string targetSegmentsID, sourceLabelID;
  /// Subsets separated by ';', each "all" or a comma list: "all; 1,2,3,4,10".
  std::string subsets = "all";
  double gamma = 10.0;
  /// After FLASH, warp the source sphere so the livers' shape features match
  /// (AlignmentOptions::refineByShape): seconds more per alignment.
  bool refineByShape = false;
  /// Target curves (names, comma-separated; empty: none) whose end at the
  /// umbilical notch goes onto the source's proposed notch, the shift faded
  /// along the curve (ProjectionStudyInput::notchAnchoredCurves: a falciform
  /// ligament); with anchorSuperiorEnd the other end onto the source's
  /// proposed superior end of the ligament too.
  std::string notchAnchoredCurves;
  bool anchorSuperiorEnd = false;
};

struct ResectionProjectionInput {
  ResectionProjectionParameters parameters;
  std::string sourceName, targetName, referenceName;
  TriMesh source, target, reference; ///< reference empty when direct
  ProjectionStudyInput study;        ///< landmarks, curves (copies), subsets; liver pointers set by compute
  vtkSmartPointer<SegmentationNode> targetSegments; ///< a copy; null without segment projection
  PlacedMask sourceLiver;
  std::string sourceLabelName;
};

/// One row of the table: a curve of a subset, or the subset's "Average".
struct ProjectionTableRow {
  std::string subset, curve;
  CurveDistance distance;
};

struct ResectionProjectionResult {
  ProjectionStudy study;
  std::vector<ProjectionTableRow> table;
  plot::Figure chart;                   ///< Figure 10: mean and RMS per curve and subset
  std::vector<std::uint8_t> chartPng;  ///< the chart as PNG bytes (empty without source curves)
  SegmentProjectionResult segments;    ///< segments.segments null without segment projection
  double seconds = 0;
};

struct ResectionProjectionNodes {
  std::vector<std::string> curveIDs; ///< projected curves, every subset in order
  std::string segmentsID;            ///< the projected segmentation, if any
};

class ResectionProjectionLogic {
public:
  explicit ResectionProjectionLogic(Scene* scene) : scene_(scene) {}

  /// Throws std::invalid_argument with what to do first: a liver without
  /// landmarks (Landmarks module), landmark counts or labels that differ, a
  /// liver that is not closed genus 0 (Surface module), no target curve,
  /// a subset entry that names no landmark, only one of the two segment inputs.
  ResectionProjectionInput gather(const ResectionProjectionParameters& p) const;
  static ResectionProjectionResult compute(const ResectionProjectionInput& in, Progress& progress = noProgress());
  /// Adds every subset's projected curves (names kept; attributes
  /// projection.subset, projection.onto, projection.route) and the projected
  /// segmentation, in one undo step.
  ResectionProjectionNodes apply(const ResectionProjectionInput& in, const ResectionProjectionResult& r);
  ResectionProjectionNodes run(const ResectionProjectionParameters& p, ResectionProjectionResult* result = nullptr,
                               Progress& progress = noProgress());

  /// "all; 1,2,3,4,10" -> two subsets; blanks trimmed; empty text = "all".
  static std::vector<LandmarkSubset> parseSubsets(const std::string& text);
  /// The chart to a file, format by extension (.png or .svg).
  static void saveChart(const ResectionProjectionResult& r, const std::string& path);

private:
  Scene* scene_;
};

} // namespace hepatica
