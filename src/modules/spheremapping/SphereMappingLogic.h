#pragma once
// Logic of the Spherical Mapping module (Qt-free): registration of a source
// liver onto a target through landmark-aligned spherical maps, the same
// steps as `hepatica-cli register` (docs/mapping.md), on scene nodes.
//
// Three phases so the GUI can run the middle one on a worker thread and
// leave the scene untouched on failure or cancel:
//   gather()  - GUI thread: copies the meshes and landmark points out of the scene
//   compute() - any thread: maps, aligns, registers (Progress, Cancelled)
//   apply()   - GUI thread: adds the result nodes (one undo step)
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "mapping/FlashMap.h"
#include "mapping/MapQuality.h"
#include "mapping/MappingLandmarks.h"
#include "mapping/MappingPipeline.h"
#include "scene/ViewNames.h"
#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

class Node;
class Scene;

/// How the results are shown.
enum class MappingDisplay {
  /// Each in its own 3D view (layout "dual3d"; see showInViews): by
  /// default the source sphere in "3d", the target sphere in "3d2".
  SeparateViews,
  /// One 3D view: spheres beside their livers and the registered source
  /// beside the target, placed by transforms.
  SideBySide,
};

/// What one 3D view shows in the two-view display.
enum class MappingShown { SourceSphere, TargetSphere, SourceLiver, TargetLiver, Registered };

struct SphereMappingParameters {
  std::string sourceModelID, targetModelID, sourceLandmarksID, targetLandmarksID;
  std::string subset;     // "1,2,3,4,10": labels (or 1-based positions); empty = all labels
  double gamma = 10.0;    // landmark weight of eq. 13
  MappingDisplay display = MappingDisplay::SeparateViews;
};

struct SphereMappingInput {
  SphereMappingParameters parameters;
  std::string sourceName, targetName;
  MappingMesh source, target;
  LandmarkPairs pairs;
};

struct SphereMappingResult {
  vtkSmartPointer<vtkPolyData> sourceSphere, targetSphere, registered; // unit spheres; registered in LPS mm
  MapQuality sourceQuality, targetQuality;
  LandmarkMismatch before, after;
  int flashIterations = 0;
  int flippedTriangles = 0;        // of the source's aligned map
  double distanceMean = 0, distanceMax = 0; // |distance to target| of the registered source, mm
  int unlocatedVertices = 0;
  Matrix3Xr sourceSphereLandmarks, targetSphereLandmarks;
  std::vector<std::string> labels, warnings, notes;
  double seconds = 0;
};

struct SphereMappingNodes {
  std::string sourceSphereID, targetSphereID, registeredID, sourceSphereLandmarksID, targetSphereLandmarksID;
  std::string sourceModelID, targetModelID; // the inputs
};

/// View names of the two 3D views (views/ViewLayout: "3d" and its second 3D view).
inline constexpr const char* kLeftThreeDView = viewname::ThreeD;
inline constexpr const char* kRightThreeDView = viewname::SecondThreeD;

class SphereMappingLogic {
public:
  explicit SphereMappingLogic(Scene* scene) : scene_(scene) {}

  /// Throws std::invalid_argument naming the problem (missing or empty
  /// node, landmark sets that do not match, fewer than 3 pairs, a mesh that
  /// is not closed genus 0 - with the suggestion to prepare the surface).
  SphereMappingInput gather(const SphereMappingParameters& p) const;
  static SphereMappingResult compute(const SphereMappingInput& in, Progress& progress = noProgress());
  SphereMappingNodes apply(const SphereMappingInput& in, const SphereMappingResult& r);

  /// gather + compute + apply (headless use and tests).
  SphereMappingNodes run(const SphereMappingParameters& p, SphereMappingResult* result = nullptr,
                         Progress& progress = noProgress());

  /// Two-view display: `left` only in the "3d" view, `right` only in "3d2"
  /// (per-view visibility of the display nodes; landmarks follow their
  /// model). Livers and the registered source stay in the slice views;
  /// spheres not chosen are hidden. One undo step; missing nodes are skipped.
  void showInViews(const SphereMappingNodes& ids, MappingShown left, MappingShown right);

  static std::vector<std::string> parseSubset(const std::string& text);
  /// Rows of the report table: {name, value}.
  static std::vector<std::pair<std::string, std::string>> reportRows(const SphereMappingResult& r);

  /// Per-vertex mean |angle difference| (degrees) of the corners at each vertex.
  static std::vector<double> vertexAngleDistortion(const Faces& F, int vertexCount, const MapQuality& q);

private:
  Scene* scene_;
};

} // namespace hepatica
