#include "resection/projection/CurveProjection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mapping/FlashMap.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/SphericalRegistration.h"

namespace hepatica {

namespace {

double pointToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  double t = len2 > 0 ? ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1] + (p[2] - a[2]) * d[2]) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(a[0] + t * d[0] - p[0], a[1] + t * d[1] - p[1], a[2] + t * d[2] - p[2]);
}

Matrix3Xr rows(const std::vector<Vec3>& pts) {
  Matrix3Xr m(Eigen::Index(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.row(Eigen::Index(i)) << pts[i][0], pts[i][1], pts[i][2];
  return m;
}

bool sameOptions(const ShapeFeatureOptions& a, const ShapeFeatureOptions& b) {
  return a.hullDepth == b.hullDepth && a.concavityRadii == b.concavityRadii && a.smoothingPasses == b.smoothingPasses;
}

/// FNV-1a over the vertex coordinates and triangle indices.
size_t meshChecksum(const TriMesh& m) {
  size_t h = 1469598103934665603ull;
  auto add = [&h](const void* data, size_t bytes) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  add(m.V.data(), size_t(m.V.size()) * sizeof(double));
  add(m.F.data(), size_t(m.F.size()) * sizeof(m.F(0, 0)));
  return h;
}

const ShapeFeatures& featuresOf(const MappedLiver& l, const ShapeFeatureOptions& o,
                                std::shared_ptr<const ShapeFeatures>& keep) {
  keep = l.features ? l.features->get(l.mesh, o) : std::make_shared<const ShapeFeatures>(shapeFeatures(l.mesh, o));
  return *keep;
}

/// Points on (or near) a leg's target surface onto its source surface.
Matrix3Xr alongLeg(const LiverCorrespondence& leg, const Matrix3Xr& targetPoints) {
  const SphericalCorrespondence onSource(leg.source, leg.sourceSphere);
  return transferPoints(targetPoints, leg.target, leg.targetSphere, onSource);
}

} // namespace

std::shared_ptr<const ShapeFeatures> ShapeFeatureCache::get(const TriMesh& mesh, const ShapeFeatureOptions& options) {
  const size_t sum = meshChecksum(mesh);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Entry& e : entries_)
      if (e.meshChecksum == sum && sameOptions(e.options, options)) return e.features;
  }
  // Computed outside the lock (seconds); two threads asking at once both compute, one entry is kept.
  auto f = std::make_shared<const ShapeFeatures>(shapeFeatures(mesh, options));
  std::lock_guard<std::mutex> lock(mutex_);
  ++computed_;
  for (const Entry& e : entries_)
    if (e.meshChecksum == sum && sameOptions(e.options, options)) return e.features;
  entries_.push_back({options, sum, f});
  return f;
}

int ShapeFeatureCache::computed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return computed_;
}

double pointToPolyline(const Vec3& p, const std::vector<Vec3>& c) {
  if (c.size() == 1) return pointToSegment(p, c[0], c[0]);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < c.size(); ++i) best = std::min(best, pointToSegment(p, c[i], c[i + 1]));
  return best;
}

CurveDistance curveDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.empty() || b.empty()) throw std::invalid_argument("curve distance: a curve has no points");
  std::vector<double> d;
  for (const Vec3& p : a) d.push_back(pointToPolyline(p, b));
  for (const Vec3& p : b) d.push_back(pointToPolyline(p, a));
  CurveDistance out;
  out.max = *std::max_element(d.begin(), d.end());
  out.min = *std::min_element(d.begin(), d.end());
  double sum = 0, sum2 = 0;
  for (double x : d) sum += x, sum2 += x * x;
  out.mean = sum / double(d.size());
  out.rms = std::sqrt(sum2 / double(d.size()));
  return out;
}

CurveDistance averageDistance(const std::vector<CurveDistance>& perCurve) {
  CurveDistance out;
  if (perCurve.empty()) return out;
  for (const CurveDistance& c : perCurve) out.max += c.max, out.min += c.min, out.mean += c.mean, out.rms += c.rms;
  const double n = double(perCurve.size());
  out.max /= n, out.min /= n, out.mean /= n, out.rms /= n;
  return out;
}

MappedLiver mapLiver(const TriMesh& mesh, Progress& progress, const std::string& what) {
  requireGenusZero(mesh, what);
  MappedLiver out;
  out.mesh = mesh;
  out.sphere = sphericalConformalMap(mesh, {}, progress).sphere;
  return out;
}

LiverCorrespondence alignLivers(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                                const MappedLiver& target, const std::vector<int>& targetLandmarks, double gamma,
                                Progress& progress) {
  AlignmentOptions o;
  o.gamma = gamma;
  return alignLivers(source, sourceLandmarks, target, targetLandmarks, o, progress);
}

LiverCorrespondence alignLivers(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                                const MappedLiver& target, const std::vector<int>& targetLandmarks,
                                const AlignmentOptions& options, Progress& progress) {
  if (sourceLandmarks.size() != targetLandmarks.size() || sourceLandmarks.empty())
    throw std::invalid_argument("projection: the two livers need the same number of landmarks (at least one), got " +
                                std::to_string(sourceLandmarks.size()) + " and " + std::to_string(targetLandmarks.size()));
  LiverCorrespondence c;
  c.source = source.mesh;
  c.target = target.mesh;
  Matrix3Xr anchors(Eigen::Index(targetLandmarks.size()), 3);
  for (size_t i = 0; i < targetLandmarks.size(); ++i) anchors.row(Eigen::Index(i)) = target.sphere.row(targetLandmarks[i]);
  FlashOptions fo;
  fo.gamma = options.gamma;
  Progress flash = progress.sub(0.0, options.refineByShape ? 0.5 : 1.0);
  const FlashResult f = flashMap(source.mesh, source.sphere, sourceLandmarks, anchors, fo, flash);
  c.sourceSphere = f.sphere;
  c.targetSphere = target.sphere;
  c.landmarkMismatchAfter = f.after.mean;
  c.warnings = f.warnings;
  if (options.refineByShape) {
    progress.report(0.5, "shape features");
    std::shared_ptr<const ShapeFeatures> keepS, keepT;
    const ShapeFeatures& fs = featuresOf(source, options.refinement.features, keepS);
    const ShapeFeatures& ft = featuresOf(target, options.refinement.features, keepT);
    Progress refine = progress.sub(0.6, 1.0);
    const FeatureRegistrationResult r = refineByFeatures(source.mesh, f.sphere, fs, target.mesh, target.sphere, ft,
                                                         sourceLandmarks, anchors, options.refinement, refine);
    c.sourceSphere = r.sphere;
    c.landmarkMismatchAfter = r.landmarkMismatchAfter;
    c.refinementStages = r.stages;
    c.refinementMeanDisplacement = r.meanDisplacement;
  }
  return c;
}

LiverCorrespondence correspondLivers(const TriMesh& source, const std::vector<int>& sourceLandmarks,
                                     const TriMesh& target, const std::vector<int>& targetLandmarks, double gamma,
                                     Progress& progress) {
  if (sourceLandmarks.size() != targetLandmarks.size() || sourceLandmarks.empty())
    throw std::invalid_argument("projection: the two livers need the same number of landmarks (at least one)");
  Progress p1 = progress.sub(0.0, 0.35), p2 = progress.sub(0.35, 0.7), p3 = progress.sub(0.7, 1.0);
  const MappedLiver s = mapLiver(source, p1, "source liver");
  const MappedLiver t = mapLiver(target, p2, "target liver");
  return alignLivers(s, sourceLandmarks, t, targetLandmarks, gamma, p3);
}

std::vector<Vec3> projectTargetCurve(const LiverCorrespondence& c, const std::vector<Vec3>& targetCurve) {
  if (targetCurve.empty()) return {};
  const Matrix3Xr moved = alongLeg(c, rows(targetCurve)); // no copy of the leg into a route
  std::vector<Vec3> out(targetCurve.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = {moved(Eigen::Index(i), 0), moved(Eigen::Index(i), 1), moved(Eigen::Index(i), 2)};
  return out;
}

double ProjectionRoute::landmarkMismatchAfter() const {
  double sum = 0;
  for (const LiverCorrespondence& leg : legs) sum += leg.landmarkMismatchAfter;
  return sum;
}

ProjectionRoute directRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks, const MappedLiver& target,
                            const std::vector<int>& targetLandmarks, double gamma, Progress& progress) {
  AlignmentOptions o;
  o.gamma = gamma;
  return directRoute(source, sourceLandmarks, target, targetLandmarks, o, progress);
}

ProjectionRoute directRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks, const MappedLiver& target,
                            const std::vector<int>& targetLandmarks, const AlignmentOptions& options,
                            Progress& progress) {
  ProjectionRoute r;
  r.legs.push_back(alignLivers(source, sourceLandmarks, target, targetLandmarks, options, progress));
  return r;
}

ProjectionRoute referenceRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                               const MappedLiver& reference, const std::vector<int>& referenceLandmarks,
                               const MappedLiver& target, const std::vector<int>& targetLandmarks, double gamma,
                               Progress& progress) {
  AlignmentOptions o;
  o.gamma = gamma;
  return referenceRoute(source, sourceLandmarks, reference, referenceLandmarks, target, targetLandmarks, o, progress);
}

ProjectionRoute referenceRoute(const MappedLiver& source, const std::vector<int>& sourceLandmarks,
                               const MappedLiver& reference, const std::vector<int>& referenceLandmarks,
                               const MappedLiver& target, const std::vector<int>& targetLandmarks,
                               const AlignmentOptions& options, Progress& progress) {
  if (referenceLandmarks.size() != targetLandmarks.size() || sourceLandmarks.size() != targetLandmarks.size())
    throw std::invalid_argument("projection through a reference: the three livers need the same number of landmarks, got " +
                                std::to_string(sourceLandmarks.size()) + " (source), " +
                                std::to_string(referenceLandmarks.size()) + " (reference), " +
                                std::to_string(targetLandmarks.size()) + " (target)");
  Progress first = progress.sub(0.0, 0.5), second = progress.sub(0.5, 1.0);
  ProjectionRoute r;
  r.legs.push_back(alignLivers(reference, referenceLandmarks, target, targetLandmarks, options, first));
  r.legs.push_back(alignLivers(source, sourceLandmarks, reference, referenceLandmarks, options, second));
  return r;
}

Matrix3Xr projectTargetPoints(const ProjectionRoute& route, const Matrix3Xr& targetPoints) {
  if (route.legs.empty()) throw std::invalid_argument("projection: the route has no correspondence");
  Matrix3Xr pts = targetPoints;
  for (const LiverCorrespondence& leg : route.legs) {
    if (pts.rows() == 0) break;
    pts = alongLeg(leg, pts);
  }
  return pts;
}

Matrix3Xr pullBackSourcePoints(const ProjectionRoute& route, const Matrix3Xr& sourcePoints) {
  if (route.legs.empty()) throw std::invalid_argument("projection: the route has no correspondence");
  Matrix3Xr pts = sourcePoints;
  for (auto leg = route.legs.rbegin(); leg != route.legs.rend(); ++leg) {
    if (pts.rows() == 0) break;
    const SphericalCorrespondence onTarget(leg->target, leg->targetSphere);
    pts = transferPoints(pts, leg->source, leg->sourceSphere, onTarget);
  }
  return pts;
}

std::vector<std::vector<Vec3>> projectTargetCurves(const ProjectionRoute& route,
                                                   const std::vector<std::vector<Vec3>>& targetCurves) {
  std::vector<Vec3> all;
  for (const auto& curve : targetCurves) all.insert(all.end(), curve.begin(), curve.end());
  const Matrix3Xr moved = projectTargetPoints(route, rows(all));
  std::vector<std::vector<Vec3>> out;
  Eigen::Index next = 0;
  for (const auto& curve : targetCurves) {
    std::vector<Vec3> c(curve.size());
    for (Vec3& p : c) p = {moved(next, 0), moved(next, 1), moved(next, 2)}, ++next;
    out.push_back(std::move(c));
  }
  return out;
}

} // namespace hepatica
