#pragma once
// One projection run as the CLI (`hepatica-cli project`) and the Resection
// Projection module do it: labelled landmarks matched per landmark subset,
// snapped to vertices, a route (direct or through a reference liver) aligned
// per subset, every target curve projected, and each compared with the
// source's own curve of the same name (Tables 4-5 statistics). The livers'
// conformal maps are given (mapLiver), so they are computed once for all
// subsets. The Figure-10 chart of a study is built by subsetChart.
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "mapping/MappingLandmarks.h"
#include "plot/Figure.h"
#include "resection/projection/CurveFeatureRefinement.h"
#include "resection/projection/CurveLikelihood.h"
#include "resection/projection/CurveProjection.h"

namespace hepatica {

class MarkupsNode;

/// A landmark subset: `entries` are labels or 1-based positions (matchLandmarks);
/// empty = every label the source and target share. `name` is how it is shown.
struct LandmarkSubset {
  std::string name = "all";
  std::vector<std::string> entries;
};

struct ProjectionStudyInput {
  const MappedLiver* source = nullptr;
  const MappedLiver* target = nullptr;
  const MappedLiver* reference = nullptr; ///< optional: project target -> reference -> source
  LabeledPoints sourceLandmarks, targetLandmarks, referenceLandmarks;
  /// Names used in messages (a file path in the CLI, a node name in the GUI).
  std::string sourceLandmarksName = "source landmarks", targetLandmarksName = "target landmarks",
              referenceLandmarksName = "reference landmarks";
  std::vector<vtkSmartPointer<MarkupsNode>> targetCurves; ///< may be empty (only the routes are wanted)
  std::vector<vtkSmartPointer<MarkupsNode>> sourceCurves; ///< optional, matched to the target's by name
  std::vector<LandmarkSubset> subsets; ///< empty: one subset, "all"
  /// FLASH's gamma, and optionally the shape-feature refinement of the sphere
  /// (refineByShape; docs/mapping.md "Shape-feature refinement"), for every leg.
  AlignmentOptions alignment;
  /// Optional: projected curves named like a model's curve are refined on the
  /// source by its likelihood (CurveFeatureRefinement.h) before the distances.
  std::vector<CurveLikelihoodModel> curveModels;
  CurveRefinementOptions curveRefinement;
  /// Optional: target curves with these names (a falciform ligament) have the
  /// projected end at the umbilical notch put on the source's proposed notch,
  /// the displacement faded along the curve, and with anchorSuperiorEnd the
  /// other end on the source's proposed superior end; a refinement then keeps
  /// the anchored ends (NotchAnchoredCurve.h anchorOnLigamentEnds). The notch
  /// and superior end are proposed on both livers' own surfaces (LPS).
  std::vector<std::string> notchAnchoredCurves;
  bool anchorSuperiorEnd = false;
};

struct NamedDistance {
  std::string curve;
  CurveDistance distance;
};

struct SubsetProjection {
  std::string subset;              ///< its name ("all", "1,2,3,4,10")
  std::vector<std::string> labels; ///< the landmark labels used, in order
  ProjectionRoute route;           ///< kept for projecting more (segments, points)
  /// One per target curve with defined points, same name and type, in input order.
  std::vector<vtkSmartPointer<MarkupsNode>> projected;
  std::vector<NamedDistance> distances; ///< curves the source has a namesake of, in target order
  CurveDistance average;                ///< of `distances` (zero when there are none)
  std::vector<std::string> refined;     ///< the curves refined by a curve model, in target order
  std::vector<std::string> anchored;    ///< the curves anchored on the source's notch, in target order
};

struct ProjectionStudy {
  std::vector<SubsetProjection> subsets;
  std::vector<std::string> warnings; ///< each once: far-off landmarks, empty or off-surface curves
  bool throughReference = false;
};

/// Throws std::invalid_argument for bad landmarks (naming the set and the
/// label), different landmark counts, livers that are not genus 0, curves
/// given but none with defined points, a notch-anchored name no target curve
/// has, a liver on which the notch cannot be proposed. Progress: one equal share per subset.
ProjectionStudy runProjectionStudy(const ProjectionStudyInput& input, Progress& progress = noProgress());

/// The paper's Figure 10: one group per curve, per subset two bars, the
/// mean and the RMS distance (legend "SUBSET mean", "SUBSET rms"). Empty
/// figure panels when no subset has distances.
plot::Figure subsetChart(const ProjectionStudy& study);

} // namespace hepatica
