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

double pointToPolyline(const Vec3& p, const std::vector<Vec3>& c) {
  if (c.size() == 1) return pointToSegment(p, c[0], c[0]);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < c.size(); ++i) best = std::min(best, pointToSegment(p, c[i], c[i + 1]));
  return best;
}

Matrix3Xr rows(const std::vector<Vec3>& pts) {
  Matrix3Xr m(Eigen::Index(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.row(Eigen::Index(i)) << pts[i][0], pts[i][1], pts[i][2];
  return m;
}

} // namespace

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

LiverCorrespondence correspondLivers(const TriMesh& source, const std::vector<int>& sourceLandmarks,
                                     const TriMesh& target, const std::vector<int>& targetLandmarks, double gamma,
                                     Progress& progress) {
  if (sourceLandmarks.size() != targetLandmarks.size() || sourceLandmarks.empty())
    throw std::invalid_argument("projection: the two livers need the same number of landmarks (at least one)");
  requireGenusZero(source, "source liver");
  requireGenusZero(target, "target liver");
  LiverCorrespondence c;
  c.source = source;
  c.target = target;
  Progress p1 = progress.sub(0.0, 0.35), p2 = progress.sub(0.35, 0.7), p3 = progress.sub(0.7, 1.0);
  const SphericalConformalResult s1 = sphericalConformalMap(source, {}, p1);
  const SphericalConformalResult s2 = sphericalConformalMap(target, {}, p2);
  Matrix3Xr anchors(Eigen::Index(targetLandmarks.size()), 3);
  for (size_t i = 0; i < targetLandmarks.size(); ++i) anchors.row(Eigen::Index(i)) = s2.sphere.row(targetLandmarks[i]);
  FlashOptions fo;
  fo.gamma = gamma;
  const FlashResult f = flashMap(source, s1.sphere, sourceLandmarks, anchors, fo, p3);
  c.sourceSphere = f.sphere;
  c.targetSphere = s2.sphere;
  c.landmarkMismatchAfter = f.after.mean;
  return c;
}

std::vector<Vec3> projectTargetCurve(const LiverCorrespondence& c, const std::vector<Vec3>& targetCurve) {
  if (targetCurve.empty()) return {};
  const SphericalCorrespondence onSource(c.source, c.sourceSphere);
  const Matrix3Xr moved = transferPoints(rows(targetCurve), c.target, c.targetSphere, onSource);
  std::vector<Vec3> out(size_t(moved.rows()));
  for (Eigen::Index i = 0; i < moved.rows(); ++i) out[size_t(i)] = {moved(i, 0), moved(i, 1), moved(i, 2)};
  return out;
}

} // namespace hepatica
