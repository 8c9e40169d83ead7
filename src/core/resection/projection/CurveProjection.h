#pragma once
// Projection of resection curves from one liver onto another through their
// landmark-aligned spherical maps (mapping/: conformal map of each surface,
// FLASH alignment of the source's sphere to the target's landmarks), and the
// Hausdorff statistics the paper reports for projected against correct
// paths (Tables 4 and 5: maximum, minimum, mean and RMS distance).
//
// Direction: curves always go from the TARGET liver (where they were drawn)
// to the SOURCE liver (the one registered onto it), as in the paper.
//
// Typical use, with vertex-index landmarks in the same label order on every
// liver (mapping/MappingLandmarks.h matchLandmarks + snapToVertices):
//
//   const MappedLiver s = mapLiver(sourceMesh), t = mapLiver(targetMesh);
//   // direct: target -> source
//   ProjectionRoute direct = directRoute(s, lmS, t, lmT);
//   // through a reference liver r: target -> reference -> source
//   const MappedLiver r = mapLiver(referenceMesh);
//   ProjectionRoute viaRef = referenceRoute(s, lmS, r, lmR, t, lmT);
//   std::vector<std::vector<Vec3>> onSource = projectTargetCurves(viaRef, curvesOnTarget);
//   CurveDistance d = curveDistance(onSource[0], sourcesOwnCurve);
//
// mapLiver is the expensive step (one conformal map); do it once per liver
// and reuse it for every landmark subset and route. The landmark alignment
// (FLASH) is redone per route and subset. Projection itself is cheap.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "mapping/FeatureSphericalRegistration.h"
#include "mapping/TriMesh.h"
#include "scene/ImageGeometry.h"
#include "util/Progress.h"

namespace hepatica {

/// Symmetric point-to-curve distances: every point of each curve to the
/// other polyline (segments, not only its points), pooled (mm).
struct CurveDistance {
  double max = 0, min = 0, mean = 0, rms = 0;
};
CurveDistance curveDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b);
/// Distance (mm) from p to the polyline c (its segments; a single point when c has one).
double pointToPolyline(const Vec3& p, const std::vector<Vec3>& c);
/// The mean of each statistic over curves (the tables' "Average" row).
CurveDistance averageDistance(const std::vector<CurveDistance>& perCurve);

/// Shape features of one liver, computed on first use per feature option set
/// and kept: a liver aligned to several others (landmark subsets, routes
/// through a reference, annotated livers) needs them once. Keyed by the
/// options and a checksum of the mesh, so a changed mesh is never served
/// stale features. Thread-safe.
class ShapeFeatureCache {
public:
  std::shared_ptr<const ShapeFeatures> get(const TriMesh& mesh, const ShapeFeatureOptions& options);
  int computed() const; ///< how many times features were computed (not served from the cache)

private:
  struct Entry {
    ShapeFeatureOptions options;
    size_t meshChecksum;
    std::shared_ptr<const ShapeFeatures> features;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  int computed_ = 0;
};

/// A closed genus-0 liver surface with its spherical conformal map.
struct MappedLiver {
  TriMesh mesh;
  Matrix3Xr sphere; ///< unit vectors, one per vertex
  /// Features for AlignmentOptions::refineByShape, shared by the copies of this liver.
  std::shared_ptr<ShapeFeatureCache> features = std::make_shared<ShapeFeatureCache>();
};
/// Throws std::invalid_argument naming `what` when the mesh is not genus 0.
MappedLiver mapLiver(const TriMesh& mesh, Progress& progress = noProgress(), const std::string& what = "liver");

/// One leg of a projection: the source's sphere aligned to the target's.
struct LiverCorrespondence {
  TriMesh source, target;
  Matrix3Xr sourceSphere; ///< FLASH map of the source, aligned to the target's landmarks
  Matrix3Xr targetSphere; ///< conformal map of the target
  double landmarkMismatchAfter = 0; ///< mean landmark distance on the sphere after alignment
  std::vector<std::string> warnings; ///< FLASH's: landmarks it could not meet (FlashResult::warnings)
  /// Filled when the alignment was refined by shape features (AlignmentOptions::refineByShape).
  std::vector<FeatureStage> refinementStages;
  double refinementMeanDisplacement = 0; ///< radians on the sphere, from the FLASH map
};

/// How a leg is aligned: FLASH at the landmarks, then optionally the
/// shape-feature refinement of the sphere (mapping/FeatureSphericalRegistration.h:
/// hull depth and concavity matched coarse to fine, landmarks soft, fold-free).
struct AlignmentOptions {
  double gamma = 10.0;
  bool refineByShape = false;
  FeatureRegistrationOptions refinement;
};

/// Aligns the source's sphere to the target's at the landmark vertices
/// (same count and order in both lists, at least one; std::invalid_argument otherwise).
LiverCorrespondence alignLivers(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                                const MappedLiver& target, const std::vector<int>& targetLandmarks,
                                double gamma = 10.0, Progress& progress = noProgress());
LiverCorrespondence alignLivers(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                                const MappedLiver& target, const std::vector<int>& targetLandmarks,
                                const AlignmentOptions& options, Progress& progress = noProgress());

/// mapLiver on both, then alignLivers.
LiverCorrespondence correspondLivers(const TriMesh& source, const std::vector<int>& sourceLandmarks,
                                     const TriMesh& target, const std::vector<int>& targetLandmarks,
                                     double gamma = 10.0, Progress& progress = noProgress());

/// A curve on (or near) the target surface onto the source surface (one leg).
std::vector<Vec3> projectTargetCurve(const LiverCorrespondence& c, const std::vector<Vec3>& targetCurve);

/// How target curves reach the source: legs applied in order, each leg's
/// target being the previous leg's source. Direct: one leg target -> source.
/// Through a reference: {reference aligned to target, source aligned to
/// reference}; the curve is carried onto the reference surface, then from
/// there onto the source (the composition g_RS o g_TR of the two maps).
struct ProjectionRoute {
  std::vector<LiverCorrespondence> legs;
  bool throughReference() const { return legs.size() == 2; }
  /// Mean landmark mismatch on the sphere after alignment, summed over the legs.
  double landmarkMismatchAfter() const;
};

ProjectionRoute directRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                            const MappedLiver& target, const std::vector<int>& targetLandmarks,
                            double gamma = 10.0, Progress& progress = noProgress());
ProjectionRoute directRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                            const MappedLiver& target, const std::vector<int>& targetLandmarks,
                            const AlignmentOptions& options, Progress& progress = noProgress());

/// Target -> reference -> source. The three landmark lists name the same
/// anatomical points in the same order (same count, at least one).
ProjectionRoute referenceRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                               const MappedLiver& reference, const std::vector<int>& referenceLandmarks,
                               const MappedLiver& target, const std::vector<int>& targetLandmarks,
                               double gamma = 10.0, Progress& progress = noProgress());
ProjectionRoute referenceRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                               const MappedLiver& reference, const std::vector<int>& referenceLandmarks,
                               const MappedLiver& target, const std::vector<int>& targetLandmarks,
                               const AlignmentOptions& options, Progress& progress = noProgress());

/// Every curve along the route, in one batch (each leg's locators are built
/// once for all curves). Empty curves stay empty.
std::vector<std::vector<Vec3>> projectTargetCurves(const ProjectionRoute& route,
                                                   const std::vector<std::vector<Vec3>>& targetCurves);
/// Arbitrary points (e.g. surface vertices) along the route, one row per point.
Matrix3Xr projectTargetPoints(const ProjectionRoute& route, const Matrix3Xr& targetPoints);
/// The inverse direction: points on (or near) the source surface to where
/// they correspond on the target (legs taken backwards), e.g. to read the
/// target's labels for each source vertex.
Matrix3Xr pullBackSourcePoints(const ProjectionRoute& route, const Matrix3Xr& sourcePoints);

} // namespace hepatica
