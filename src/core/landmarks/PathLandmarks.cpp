#include "landmarks/PathLandmarks.h"

#include <algorithm>
#include <stdexcept>

#include <vtkCell.h>
#include <vtkPolyData.h>

#include "mesh/SurfaceLocator.h"
#include "resection/projection/CurveProjection.h"
#include "scene/VectorMath.h"

namespace hepatica {

namespace {

const SurfaceCurve* longestNamed(const std::vector<SurfaceCurve>& paths, const std::string& name) {
  const SurfaceCurve* best = nullptr;
  for (const auto& c : paths)
    if (c.name == name && !c.points.empty() && (!best || c.length() > best->length())) best = &c;
  return best;
}

Vec3 toVec3(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

// A side's direction in the frame (columns L, P, S): anterior is -P, right -L.
Vec3 sideDirection(const SurfaceFrame& frame, const std::string& side) {
  const Eigen::Vector3d L = frame.axes.col(0), P = frame.axes.col(1), S = frame.axes.col(2);
  if (side == "superior") return toVec3(S);
  if (side == "inferior") return toVec3(-S);
  if (side == "anterior") return toVec3(-P);
  if (side == "posterior") return toVec3(P);
  if (side == "left") return toVec3(L);
  return toVec3(-L); // right (the template loader admits no other side)
}

const Vec3& farthestAlong(const std::vector<Vec3>& points, const Vec3& direction) {
  return *std::max_element(points.begin(), points.end(),
                           [&](const Vec3& p, const Vec3& q) { return dot(p, direction) < dot(q, direction); });
}

// The curve point farthest along `direction`: for an open curve only its two
// ends compete (an open boundary ends where it meets another path).
Vec3 extremeEnd(const SurfaceCurve& c, const Vec3& direction) {
  if (c.closed) return farthestAlong(c.points, direction);
  const Vec3& a = c.points.front();
  const Vec3& b = c.points.back();
  return dot(a, direction) >= dot(b, direction) ? a : b;
}

// The corner of the snapped point's triangle with the largest weight.
int nearestCorner(vtkPolyData* surface, const SurfacePoint& p) {
  const int k = int(std::max_element(p.bary.begin(), p.bary.end()) - p.bary.begin());
  return int(surface->GetCell(p.cell)->GetPointId(k));
}

Vec3 mostConcave(const SurfaceCurve& c, vtkPolyData* surface, const SurfaceLocator& locator,
                 const Eigen::VectorXd& concavity) {
  Vec3 best = c.points.front();
  double bestScore = -1e300;
  for (const Vec3& p : c.points) {
    const double score = concavity[nearestCorner(surface, locator.closest(p))];
    if (score > bestScore) bestScore = score, best = p;
  }
  return best;
}

double meanSpacing(const SurfaceCurve& c) {
  return c.points.size() < 2 ? 0.0 : c.length() / double(c.points.size() - (c.closed ? 0 : 1));
}

// Where the path crosses the outline of the anterior view: the outward
// normal's anterior component changes sign between consecutive points. The
// component is averaged over 5 points (~10 mm at the plan's 2 mm spacing) so
// that the facets of a voxel surface do not make crossings of their own.
std::vector<Vec3> outlineCrossings(const SurfaceCurve& c, vtkPolyData* surface, const SurfaceLocator& locator,
                                   const Eigen::MatrixX3d& normals, const Vec3& anterior) {
  const int n = int(c.points.size());
  std::vector<double> facing(static_cast<size_t>(n)), smooth(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int v = nearestCorner(surface, locator.closest(c.points[size_t(i)]));
    facing[size_t(i)] = dot(toVec3(normals.row(v).transpose()), anterior);
  }
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    int count = 0;
    for (int k = std::max(0, i - 2); k <= std::min(n - 1, i + 2); ++k) sum += facing[size_t(k)], ++count;
    smooth[size_t(i)] = sum / count;
  }
  std::vector<Vec3> crossings;
  for (int i = 0; i + 1 < n; ++i)
    if ((smooth[size_t(i)] > 0) != (smooth[size_t(i + 1)] > 0))
      crossings.push_back(std::abs(smooth[size_t(i)]) <= std::abs(smooth[size_t(i + 1)]) ? c.points[size_t(i)]
                                                                                         : c.points[size_t(i + 1)]);
  return crossings;
}

Vec3 centroid(const std::vector<Vec3>& points) {
  Vec3 sum{0, 0, 0};
  for (const Vec3& p : points) sum = add(sum, p);
  return scale(sum, 1.0 / double(points.size()));
}

struct PathPlacement {
  Vec3 target;
  std::string note;
};

// The "crossing" rule: the meeting farthest along side, if it lies on that
// side of the path's centroid (a path met once is not met on both sides).
PathPlacement atCrossing(const SurfaceCurve& path, const std::vector<SurfaceCurve>& paths, const nlohmann::json& rule,
                         const Vec3& direction, const PathLandmarkOptions& options) {
  const std::string with = rule.value("with", ""), side = rule.value("side", "");
  const SurfaceCurve* other = longestNamed(paths, with);
  const std::string fallback = ", so at the path's point farthest " + side;
  if (!other) return {farthestAlong(path.points, direction), "no " + with + " path given" + fallback};
  const double tolerance =
      options.crossingTolerance > 0 ? options.crossingTolerance : 2 * std::max(meanSpacing(path), meanSpacing(*other));
  const std::vector<Vec3> meetings = pathMeetings(path, *other, tolerance);
  if (meetings.empty()) return {farthestAlong(path.points, direction), "does not meet " + with + fallback};
  const Vec3& best = farthestAlong(meetings, direction);
  if (dot(sub(best, centroid(path.points)), direction) < 0)
    return {farthestAlong(path.points, direction), "meets " + with + " only on the other side" + fallback};
  return {best, "where it meets " + with + ", " + side};
}

PathPlacement atOutline(const SurfaceCurve& path, vtkPolyData* surface, const SurfaceLocator& locator,
                        const Eigen::MatrixX3d& normals, const SurfaceFrame& frame, const std::string& side) {
  const Vec3 direction = sideDirection(frame, side);
  const std::vector<Vec3> crossings = outlineCrossings(path, surface, locator, normals, sideDirection(frame, "anterior"));
  const std::string fallback = ", so at its point farthest " + side;
  if (crossings.empty()) return {farthestAlong(path.points, direction), "does not cross the anterior outline" + fallback};
  const Vec3& best = farthestAlong(crossings, direction);
  if (dot(sub(best, centroid(path.points)), direction) < 0)
    return {farthestAlong(path.points, direction), "crosses the anterior outline only on the other side" + fallback};
  return {best, "where it crosses the anterior outline, " + side};
}

} // namespace

std::vector<Vec3> pathMeetings(const SurfaceCurve& a, const SurfaceCurve& b, double tolerance) {
  std::vector<Vec3> meetings;
  std::vector<Vec3> line = b.points;
  if (b.closed && !line.empty()) line.push_back(line.front());
  double runBest = tolerance;
  bool inRun = false;
  for (const Vec3& p : a.points) {
    const double d = pointToPolyline(p, line);
    if (d > tolerance) {
      inRun = false;
      continue;
    }
    if (!inRun) meetings.push_back(p), runBest = d, inRun = true;
    else if (d < runBest) meetings.back() = p, runBest = d;
  }
  return meetings;
}

int placeOnResectionPaths(std::vector<LandmarkProposal>& proposals, vtkPolyData* surface, const LandmarkTemplate& t,
                          const std::vector<SurfaceCurve>& paths, const PathLandmarkOptions& options) {
  const SurfaceLocator locator(surface); // validates the surface
  if (proposals.empty())
    for (const auto& d : t.landmarks) proposals.push_back({d.label, d.name, {}, -1, {}});
  if (proposals.size() != t.landmarks.size())
    throw std::invalid_argument("landmarks from paths: " + std::to_string(proposals.size()) + " proposals for the " +
                                std::to_string(t.landmarks.size()) + " landmarks of template " + t.id);
  const SurfaceFrame frame = surfaceFrame(surface, options.frame);
  Eigen::VectorXd concavity;
  Eigen::MatrixX3d normals;
  int placed = 0;
  for (size_t i = 0; i < t.landmarks.size(); ++i) {
    const LandmarkDefinition& d = t.landmarks[i];
    if (d.fromPath.empty()) continue;
    const std::string name = d.fromPath.value("path", ""), at = d.fromPath.value("at", "");
    const SurfaceCurve* path = longestNamed(paths, name);
    LandmarkProposal& p = proposals[i];
    if (!path) {
      p.note += std::string(p.note.empty() ? "" : "; ") + "no " + name + " path given: " +
                (p.valid() ? "the surface rule's proposal kept" : "not placed");
      continue;
    }
    PathPlacement where;
    if (at == "concave") {
      if (concavity.size() == 0)
        concavity = surfaceConcavity(surface, options.curvatureRadius > 0 ? options.curvatureRadius
                                                                          : defaultCurvatureRadius(frame));
      where = {mostConcave(*path, surface, locator, concavity), "concave point"};
    } else if (at == "outline") {
      if (normals.rows() == 0) normals = outwardVertexNormals(surface);
      where = atOutline(*path, surface, locator, normals, frame, d.fromPath.value("side", ""));
    } else if (at == "crossing") {
      where = atCrossing(*path, paths, d.fromPath, sideDirection(frame, d.fromPath.value("side", "")), options);
    } else {
      where = {extremeEnd(*path, sideDirection(frame, at)), at + (path->closed ? " point of the closed path" : " end")};
    }
    p.point = locator.closest(where.target);
    p.vertex = nearestCorner(surface, p.point);
    p.note = "on the " + name + " path (" + where.note + ")";
    ++placed;
  }
  return placed;
}

} // namespace hepatica
