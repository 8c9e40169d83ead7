#pragma once
// From a liver and its portal and hepatic venous trees (masks on one grid)
// to the plan a surgeon reads: named vessel branches, functional segments
// I-VIII with volumes, and the resection paths LHV, MHV, RHV, LPV, RPV on
// the liver surface. Each stage is its own file; this runs them in order.
#include <string>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "resection/FunctionalSegments.h"
#include "resection/ResectionPaths.h"
#include "resection/VesselAnatomy.h"
#include "resection/VesselSkeleton.h"

namespace hepatica {

class SegmentationNode;

struct HepatectomyInputs {
  PlacedMask liver;                          ///< the grid everything is on
  Mask portal, hepatic;                      ///< on the liver's grid
  vtkSmartPointer<vtkPolyData> liverSurface; ///< optional; else the surface of the liver mask
};

struct HepatectomyOptions {
  SkeletonOptions skeleton;
  VesselRules rules;
  SegmentOptions segments;
  double pathPointSpacingMM = 2.0;
  /// A vessel tree with less of its voxels inside the liver is refused ("outside the liver").
  double minVesselInsideFraction = 0.25;
};

struct HepatectomyPlan {
  PortalBranches portal;
  HepaticVeins hepatic;
  FunctionalSegments segments;
  TriMesh surface;
  std::vector<SurfaceCurve> paths;  ///< the longest piece of each standard path found
  std::vector<std::string> warnings;
  double skeletonSeconds = 0, segmentSeconds = 0, pathSeconds = 0;
};

/// Throws std::invalid_argument with the reason for unusable input: an
/// empty liver or vessel mask, vessels outside the liver, missing branches.
HepatectomyPlan planHepatectomy(const HepatectomyInputs& inputs, const HepatectomyOptions& options = {},
                                Progress& progress = noProgress());

/// The segments as a segmentation node (segments "I".."VIII", label values 1-8, one layer).
vtkSmartPointer<SegmentationNode> segmentsToNode(const FunctionalSegments& segments);

} // namespace hepatica
