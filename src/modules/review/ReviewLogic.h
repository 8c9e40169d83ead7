#pragma once
// Logic of the Review module (Qt-free): a segmentation compared with a
// reference the way the paper's Figure 4 shows it - reference contour in
// green, segmentation contour in orange on the slice views - with the five
// SLIVER07 metrics and their scores, and the segmentation's surface
// coloured by its signed distance to the reference in the 3D view.
//
// The work is split for the task runner: prepare() copies what is needed
// (GUI thread), compute() measures (any thread), show() puts the results in
// the scene (GUI thread). Showing adds helper nodes and hides the inputs'
// own display while reviewing; clear() removes them and restores it. None
// of this is an undo step: reviewing does not change the data.
#include <array>
#include <string>
#include <vector>

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include "evaluation/SegmentationMetrics.h"
#include "evaluation/SurfaceDistanceMap.h"
#include "scene/DisplayNode.h"
#include "scene/ImageGeometry.h"
#include "util/Progress.h"

namespace hepatica {

class ModelNode;
class Node;
class Scene;
class SegmentationNode;
class VolumeNode;

class ReviewLogic {
public:
  explicit ReviewLogic(Scene* scene) : scene_(scene) {}
  Scene* scene() const { return scene_; }

  static constexpr Color kReferenceColor{0.15, 0.85, 0.25};    // green
  static constexpr Color kSegmentationColor{1.0, 0.55, 0.0};   // orange

  struct Inputs {
    std::string segmentationID, segmentId;
    /// A SegmentationNode (then referenceSegmentId) or a label VolumeNode
    /// (then referenceLabel; 0 = every nonzero voxel).
    std::string referenceID, referenceSegmentId;
    int referenceLabel = 0;
  };
  struct Job {
    Inputs inputs;
    vtkSmartPointer<vtkImageData> segmentation, reference; // 0/1 unsigned char
    ImageGeometry segmentationGeometry, referenceGeometry;
    std::string description; // "Liver (auto) vs Liver (reference)"
  };
  struct Result {
    SegmentationMetrics metrics;
    SurfaceDistanceMap distance;
    double colourRangeMM = 1; ///< the distance colours span [-range, range]
  };

  /// Copies the two masks; std::invalid_argument naming what is missing,
  /// empty or on another grid (the metrics need one voxel grid).
  Job prepare(const Inputs& inputs) const;
  static Result compute(const Job& job, Progress& progress = noProgress());
  /// Contours overlay, distance-map model with its colour bar; the inputs'
  /// displays hidden. Replaces an earlier review display.
  void show(const Job& job, const Result& result);
  /// Removes the review display and shows the inputs again.
  void clear();

  /// The helper nodes of the current review display (null when none).
  SegmentationNode* contours() const;
  ModelNode* distanceModel() const;

  /// Where to look first: the vertex of largest |distance| (else the MSD voxel).
  static bool largestErrorPoint(const Result& result, const ImageGeometry& segmentationGeometry, Vec3& lps);
  /// Distinct nonzero values of an integer label volume (at most 256; empty
  /// for other images), for the reference label picker.
  static std::vector<int> labelValues(const VolumeNode& volume);
  /// The colour range: the 95th percentile of |distance|, at least 1 mm, in 0.5 mm steps.
  static double colourRange(const SurfaceDistanceMap& distance);

private:
  struct Hidden {
    std::string displayID;
    bool visible;
  };
  void hide(Node* data);

  Scene* scene_;
  std::string contoursID_, modelID_;
  std::vector<Hidden> hidden_;
};

} // namespace hepatica
