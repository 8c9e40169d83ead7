#pragma once
// Logic of the Surface module (Qt-free): a closed genus-0 liver surface for
// spherical mapping from a model or a segment, the same pipeline as
// `hepatica-cli surface` (mesh/SurfacePreparation.h, docs/surface.md):
// repair -> (smoothing) -> isotropic remeshing.
//
// Three phases so the GUI can run the middle one on a worker thread and
// leave the scene untouched on failure or cancel:
//   gather()  - GUI thread: copies the mesh or the segment's mask out of the scene
//   compute() - any thread: label surface, repair, smoothing, remeshing (Progress, Cancelled)
//   apply()   - GUI thread: adds "<input> prepared" and hides the input (one undo step)
#include <string>
#include <utility>
#include <vector>

#include <vtkSmartPointer.h>

#include "mesh/SurfacePreparation.h"
#include "scene/DisplayNode.h"
#include "scene/ImageGeometry.h"
#include "util/Progress.h"

class vtkImageData;
class vtkPolyData;

namespace hepatica {

class Scene;

struct SurfaceParameters {
  std::string inputID;        // a ModelNode or a SegmentationNode
  std::string segmentID;      // segmentation input: the segment; empty = every segment together
  bool repair = true;
  bool volumetric = false;    // repair: rebuild from voxels where cutting self-intersections loses > 3 %
  bool cutHandles = false;    // repair: cut handles whose shortest loop is at most maxHandleLoop mm
  double maxHandleLoop = MeshRepairOptions().maxHandleLoopLength;
  int smoothingIterations = 0;
  int targetVertices = 12000; // 0 (and no edge length) = keep the resolution
  double targetEdgeLength = 0; // mm; > 0 remeshes to this length instead of a vertex count
  bool hideInput = true;
};

struct SurfaceInput {
  SurfaceParameters parameters;
  std::string name;                     // the model's, or "<segmentation> <segment>"
  vtkSmartPointer<vtkPolyData> mesh;    // model input (a copy)
  vtkSmartPointer<vtkImageData> mask;   // segment input (a copy, 0/1)
  ImageGeometry geometry;               // of the mask
  std::string transformID;              // the input's parent transform, kept by the output
  Color color{0.9, 0.6, 0.4};
};

struct SurfaceResult {
  SurfacePreparationResult preparation;
  bool fromLabel = false;
  int labelSurfaceVertices = 0;         // of the surface made from the mask
};

class SurfaceLogic {
public:
  explicit SurfaceLogic(Scene* scene) : scene_(scene) {}

  /// Throws std::invalid_argument naming the problem (nothing selected, a
  /// model without triangles, an empty segment, invalid remeshing values).
  SurfaceInput gather(const SurfaceParameters& p) const;
  /// Throws std::invalid_argument (MeshRepairRefused for a refused repair)
  /// whose message names the input, the defect and what to do next.
  static SurfaceResult compute(const SurfaceInput& in, Progress& progress = noProgress());
  /// Adds the prepared model; returns its ID.
  std::string apply(const SurfaceInput& in, const SurfaceResult& r);
  /// gather + compute + apply (headless use and tests).
  std::string run(const SurfaceParameters& p, SurfaceResult* result = nullptr, Progress& progress = noProgress());

  /// The defects of the input as it is (nothing changed): one sentence
  /// each, empty when it is ready for mapping. Throws like gather().
  std::vector<std::string> check(const SurfaceParameters& p) const;

  /// Rows of the report table: {quantity, value}.
  static std::vector<std::pair<std::string, std::string>> reportRows(const SurfaceResult& r);

private:
  Scene* scene_;
};

} // namespace hepatica
