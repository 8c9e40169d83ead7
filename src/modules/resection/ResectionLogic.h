#pragma once
// Logic of the Resection module (Qt-free, over src/core/resection): the
// hepatectomy plan from scene nodes, resection curves drawn on the liver
// surface, resection planes, and virtual resection with volumes and FLRV.
//
// Long work in three phases, so the GUI runs the middle one on a worker
// thread and leaves the scene untouched on failure or cancel:
//   gather*()  - GUI thread: copies what is needed out of the scene (throws std::invalid_argument)
//   compute*() - any thread (Progress, Cancelled)
//   apply*()   - GUI thread: replaces the previous result nodes, one undo step
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/SceneObserver.h"
#include "resection/DrawnCurve.h"
#include "resection/PlanInputs.h"
#include "resection/ResectionReport.h"
#include "resection/VirtualResection.h"
#include "util/Progress.h"

namespace hepatica {

class MarkupsNode;
class Node;
class Scene;
class SegmentationNode;

/// Node attributes the module reads and writes (saved with the scene).
namespace resection_attr {
inline constexpr const char* Liver = "resection.liver";         ///< on results: the liver node's ID
inline constexpr const char* Path = "resection.path";           ///< on a path curve: LHV ... RPV
inline constexpr const char* Segments = "resection.segments";   ///< on the functional segments: the method
inline constexpr const char* Tumour = "resection.tumour";       ///< on the segments: the tumour node's ID
inline constexpr const char* Report = "resection.report";       ///< plan / resection report (JSON text)
inline constexpr const char* PartsOf = "resection.partsOf";     ///< on resection parts: the segments node's ID
inline constexpr const char* DrawnCurve = "resection.drawnCurve"; ///< on control points: the curve node's ID
inline constexpr const char* TracedFrom = "resection.tracedFrom"; ///< on a drawn curve: the control points it follows
inline constexpr const char* Plane = "resection.plane";         ///< on a resection plane: the liver node's ID
inline constexpr const char* Closed = "resection.closed";       ///< on control points: "1" when the user asked for a closed curve
inline constexpr const char* SurfaceModel = "resection.surfaceModel"; ///< on bendable-surface handles: the model node's ID
inline constexpr const char* SurfaceNormal = "resection.surfaceNormal"; ///< on the handles: "x,y,z", the side called positive
inline constexpr const char* BuiltFrom = "resection.builtFrom";  ///< on a surface model: the handle positions it shows
} // namespace resection_attr

struct PlanParameters {
  std::string liverID, portalID, hepaticID, tumourID; // tumour optional
  SegmentMethod method = SegmentMethod::Territory;
  bool umbilicalFissure = true; ///< IV | II, III along the umbilical fissure (else the LHV)
  double spacingMM = 1.0;      ///< grid of a mesh liver
  double pointSpacingMM = 2.0; ///< between the paths' control points
};

struct PlanInput {
  PlanParameters parameters;
  std::string liverName;
  PlanSource liver, portal, hepatic;
};

struct PlanResult {
  HepatectomyPlan plan;
  nlohmann::json report;
  double seconds = 0;
};

struct PlanNodes {
  std::vector<std::string> curveIDs; ///< LHV ... RPV (those found)
  std::string segmentsID;
};

enum class ResectBy { Segments, Plane, Curves, Surface };

struct ResectionParameters {
  std::string segmentsID; ///< the functional segments (their union is the liver)
  ResectBy by = ResectBy::Segments;
  std::vector<int> removedSegments;    ///< 1-8
  std::string planeID;                 ///< a Plane markups node
  std::vector<std::string> curveIDs;   ///< curves (paths or drawn) the resection surface passes through
  std::string surfaceID;               ///< ResectBy::Surface: the handles (or the model) of a bendable surface
  ResectedSide side = ResectedSide::Smaller;
};

struct ResectionInput {
  ResectionParameters parameters;
  PlacedMask liver, segments;
  Mask tumour; ///< empty when the plan has no tumour
  TriMesh surface;                      ///< the liver's (for the parts' surfaces) when it was cached; may be empty
  PlanSource surfaceSource;             ///< otherwise the liver node's data: computeResection extracts the surface
  Plane plane;                          ///< ResectBy::Plane
  std::vector<Vec3> curvePoints;        ///< ResectBy::Curves: every point of the chosen curves; Surface: the handles
  Vec3 surfaceNormal{1, 0, 0};          ///< ResectBy::Surface: the side called positive
  std::vector<std::string> warnings;    ///< chosen curves off the liver surface (not snapped)
  ResectionChoice choice;
  nlohmann::json planReport;            ///< as stored with the segments
};

struct ResectionResult {
  VirtualResection resection;
  SegmentSplit split;
  std::array<vtkSmartPointer<vtkPolyData>, 2> surfaces; ///< remnant, resected
  nlohmann::json report; ///< the plan report with "virtual_resection"
};

struct ResectionNodes {
  std::string partsID, remnantModelID, resectedModelID;
};

/// A row of the volume table.
struct VolumeRow {
  std::string name;
  double totalML = 0, resectedML = 0, remnantML = 0;
};

struct DrawnCurveNodes {
  std::string pointsID, curveID;
};

struct SurfaceNodes {
  std::string handlesID, modelID;
};

class ResectionLogic {
public:
  explicit ResectionLogic(Scene* scene);
  ~ResectionLogic();
  Scene* scene() const { return scene_; }

  // --- paths and segments -----------------------------------------------------
  /// Throws std::invalid_argument: a missing input, a node that is neither a
  /// model nor a segmentation, an empty one.
  PlanInput gatherPlan(const PlanParameters& p) const;
  static PlanResult computePlan(const PlanInput& in, Progress& progress = noProgress());
  PlanNodes applyPlan(const PlanInput& in, const PlanResult& r);
  PlanNodes runPlan(const PlanParameters& p, PlanResult* result = nullptr, Progress& progress = noProgress());
  /// The path curves and the segments computed for a liver (empty IDs when none).
  PlanNodes planNodesOf(const std::string& liverID) const;

  // --- drawn curves and planes ------------------------------------------------
  /// A new empty curve on `liverID`'s surface: control points (a point list
  /// the user clicks and drags) and the curve that follows the surface.
  DrawnCurveNodes newDrawnCurve(const std::string& liverID);
  /// The control points of a drawn curve, given either of its two nodes.
  MarkupsNode* drawnPoints(Node* node) const;
  MarkupsNode* drawnCurve(Node* node) const;
  /// Edits (one undo step each) that retrace the curve; return the warnings
  /// (control points snapped onto the surface).
  std::vector<std::string> addDrawnPoint(MarkupsNode* points, const Vec3& lps);
  std::vector<std::string> moveDrawnPoint(MarkupsNode* points, int index, const Vec3& lps);
  std::vector<std::string> removeDrawnPoint(MarkupsNode* points, int index);
  std::vector<std::string> setDrawnClosed(MarkupsNode* points, bool closed);
  /// Retraces when the control points changed since the curve was traced
  /// (e.g. dragged in a slice view); the scene observer calls this.
  std::vector<std::string> retrace(MarkupsNode* points);
  /// A resection plane (3 control points) through the liver's centre, normal
  /// along the patient's left-right axis.
  std::string newResectionPlane(const std::string& liverID);
  /// Moves `planeID` (a new plane when empty or gone) so that it passes
  /// through `point` with `normal`; one undo step. Returns the plane's ID.
  std::string placeResectionPlane(const std::string& liverID, const std::string& planeID, const Vec3& point, Vec3 normal);

  // --- bendable resection surface ---------------------------------------------
  /// `n` x `n` handles on the plane `planeID` (the default plane of
  /// newResectionPlane when empty) over `liverID`, and the model of the
  /// spline through them, clipped to the liver's bounding box; one undo step.
  SurfaceNodes newResectionSurface(const std::string& liverID, const std::string& planeID = {}, int n = 3);
  /// The handles of a bendable surface, given the handles or the model.
  MarkupsNode* surfaceHandles(Node* node) const;
  /// Rebuilds the model from the handles (the scene observer calls this
  /// when they move: a drag in the views is one undo step with it). Throws
  /// std::invalid_argument when the handles fold the surface.
  void rebuildSurface(MarkupsNode* handles);
  /// For the views' drags (views::addPointMover): in a 3D view a handle
  /// picked onto its own surface stays where it is (the surface passes
  /// through it; following the pick would only slide it along itself);
  /// true when it did so, false to let the view place the point.
  bool holdHandleOnOwnSurface(MarkupsNode* node, int index, const Vec3& world, const std::string& view) const;

  // --- curves from elsewhere (e.g. a loaded .mrk.json) ------------------------
  /// A surgical path or a drawn curve: on the liver surface by construction,
  /// so neither checked nor snapped.
  bool madeOnSurface(Node* curve) const { return curve && (curve->hasAttribute(resection_attr::Path) || drawnCurve(curve)); }
  /// Warnings for the points of `curve` farther than the tolerance from
  /// `liverID`'s surface, naming the curve, the point and the distance.
  std::vector<std::string> checkCurveOnSurface(const MarkupsNode& curve, const std::string& liverID) const;
  /// Moves every control point of `curve` onto the surface (one undo step);
  /// returns the warnings for those moved farther than the tolerance.
  std::vector<std::string> snapCurve(MarkupsNode* curve, const std::string& liverID);

  /// Warnings of the last automatic retrace (slice-view drags).
  const std::vector<std::string>& lastWarnings() const { return lastWarnings_; }
  double snapToleranceMM() const { return snapTolerance_; }
  /// Livers whose surface mesh is cached; a removed node's entry goes with it.
  size_t cachedSurfaceCount() const { return surfaces_.size(); }
  /// Livers whose path graph and locator (built for drawing, checking and snapping curves) are cached.
  size_t cachedTracingCount() const;
  void setSnapToleranceMM(double mm) { snapTolerance_ = mm; }

  // --- virtual resection ------------------------------------------------------
  ResectionInput gatherResection(const ResectionParameters& p) const;
  static ResectionResult computeResection(const ResectionInput& in, Progress& progress = noProgress());
  ResectionNodes applyResection(const ResectionInput& in, const ResectionResult& r);
  ResectionNodes runResection(const ResectionParameters& p, ResectionResult* result = nullptr);
  static std::vector<VolumeRow> volumeRows(const ResectionResult& r);
  /// The JSON report (as `hepatica-cli resection --json`) of a segments node
  /// and, when it has been resected, its last virtual resection.
  nlohmann::json report(const std::string& segmentsID) const;
  void saveReport(const std::string& segmentsID, const std::string& path) const;

private:
  struct Surface;
  struct HandleFit;
  /// The liver's mesh and bounds, cached until the liver changes.
  const Surface& surfaceOf(Node* liver) const;
  /// The same, with the path graph and the locator built.
  const Surface& tracingOf(Node* liver) const;
  /// The spline through the handles, fitted once per handle positions.
  const ResectionSurface& handleSurface(const MarkupsNode& handles) const;
  /// Names the curve in each snapping warning; `action` ends each one.
  std::vector<std::string> curveSnap(const MarkupsNode& curve, const std::string& liverID, const std::string& action,
                                     std::vector<Vec3>* snapped) const;
  void onSceneEvent(unsigned long event, Node* node);
  /// One undo step `what`: `edit` changes the control points untraced, then one retrace.
  std::vector<std::string> editDrawn(MarkupsNode* points, const char* what, const std::function<void()>& edit);

  Scene* scene_;
  double snapTolerance_ = 2.0;
  mutable std::map<std::string, std::shared_ptr<Surface>> surfaces_;
  mutable std::map<std::string, std::shared_ptr<HandleFit>> handleFits_; // by handles ID
  std::vector<std::string> lastWarnings_;
  bool retracing_ = false;
  std::unique_ptr<SceneObserver> observer_;
};

/// The liver mesh of a model node, or the surface of a segmentation's union.
vtkSmartPointer<vtkPolyData> liverSurfacePolyData(Node* liver);

} // namespace hepatica
