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
#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

class Node;
class Scene;

struct SphereMappingParameters {
  std::string sourceModelID, targetModelID, sourceLandmarksID, targetLandmarksID;
  std::string subset;     // "1,2,3,4,10": labels (or 1-based positions); empty = all labels
  double gamma = 10.0;    // landmark weight of eq. 13
  bool placeBeside = true; // spheres beside their livers, the registered source beside the target (transforms)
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
};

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

  static std::vector<std::string> parseSubset(const std::string& text);
  /// Rows of the report table: {name, value}.
  static std::vector<std::pair<std::string, std::string>> reportRows(const SphereMappingResult& r);

  /// Per-vertex mean |angle difference| (degrees) of the corners at each vertex.
  static std::vector<double> vertexAngleDistortion(const Faces& F, int vertexCount, const MapQuality& q);

private:
  Scene* scene_;
};

} // namespace hepatica
