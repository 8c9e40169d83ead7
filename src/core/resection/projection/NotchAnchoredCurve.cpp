#include "resection/projection/NotchAnchoredCurve.h"

#include <functional>
#include <stdexcept>

#include <vtkPolyData.h>

#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "landmarks/RidgeNotch.h"
#include "mesh/SurfaceLocator.h"
#include "resection/projection/CurveProjection.h"
#include "scene/VectorMath.h"

namespace hepatica {

namespace {

int nearestVertex(const TriMesh& m, const Vec3& p) {
  Eigen::Index best = 0;
  (m.V.rowwise() - Eigen::RowVector3d(p[0], p[1], p[2])).rowwise().squaredNorm().minCoeff(&best);
  return int(best);
}

/// Arc length from the curve's first point to each of its points.
std::vector<double> arcFromFirst(const std::vector<Vec3>& curve) {
  std::vector<double> arc{0};
  for (size_t k = 1; k < curve.size(); ++k) arc.push_back(arc.back() + distance(curve[k - 1], curve[k]));
  return arc;
}

/// Each point moved by shift(k) and put on its closest surface point.
std::vector<Vec3> shiftedOntoSurface(const TriMesh& mesh, const std::vector<Vec3>& curve,
                                     const std::function<Vec3(size_t)>& shift) {
  const SurfaceLocator surface(toPolyData(mesh));
  std::vector<Vec3> out;
  out.reserve(curve.size());
  for (size_t k = 0; k < curve.size(); ++k) out.push_back(surface.closest(add(curve[k], shift(k))).position);
  return out;
}

/// One landmark of a built-in template proposed on the mesh (only that rule is run).
Vec3 proposedPoint(const TriMesh& mesh, const std::string& templateId, const std::string& label,
                   const std::string& liverName) {
  LandmarkTemplate t = *builtInLandmarkTemplate(templateId);
  const int k = t.indexOf(label);
  if (k < 0) throw std::logic_error(templateId + " has no landmark " + label);
  t.landmarks = {t.landmarks[size_t(k)]};
  const LandmarkProposal p = proposeLandmarks(toPolyData(mesh), t).front();
  if (!p.valid())
    throw std::invalid_argument(liverName + ": no " + p.name + " proposed (" + templateId + " " + label +
                                (p.note.empty() ? "" : ": " + p.note) + ")");
  return vertexPosition(mesh, p.vertex);
}

} // namespace

LigamentEnds proposedLigamentEnds(const TriMesh& mesh, const std::string& liverName) {
  return {proposedPoint(mesh, "shape-model-11", "3", liverName), proposedPoint(mesh, "hepatectomy-11", "1", liverName)};
}

AnchoredProjection anchorOnLigamentEnds(const TriMesh& source, const LigamentEnds& sourceEnds,
                                        const LigamentEnds& targetEnds, const std::vector<Vec3>& targetCurve,
                                        const std::vector<Vec3>& projected, bool superior) {
  if (targetCurve.size() < 2 || projected.size() < 2)
    throw std::invalid_argument("anchored projection: the curves need at least two points");
  // The projection keeps the point order, so the target's notch end is the projected one's too.
  const int notchEnd =
      distance(targetCurve.back(), targetEnds.notch) <= distance(targetCurve.front(), targetEnds.notch) ? 1 : 0;
  AnchoredProjection out;
  if (!superior) {
    out.curve = anchoredCurve(source, projected, notchEnd, sourceEnds.notch, true);
    out.anchoredEnd = notchEnd;
  } else {
    out.curve = notchEnd == 1 ? bothEndsAnchoredCurve(source, projected, sourceEnds.superior, sourceEnds.notch)
                              : bothEndsAnchoredCurve(source, projected, sourceEnds.notch, sourceEnds.superior);
    out.anchoredEnd = 2;
  }
  return out;
}

NotchAnchor notchOnRidge(const TriMesh& mesh, const std::vector<Vec3>& ridge, const Vec3& near,
                         const NotchAnchorOptions& o) {
  if (ridge.size() < 2) throw std::invalid_argument("notch on the ridge: the ridge needs at least two points");
  if (!(o.searchRadius > 0) || !(o.window > 0))
    throw std::invalid_argument("notch on the ridge: the search radius and the window must be > 0");
  std::vector<int> path; // the ridge as mesh vertices, consecutive repeats dropped
  for (const Vec3& q : ridge) {
    const int v = nearestVertex(mesh, q);
    if (path.empty() || path.back() != v) path.push_back(v);
  }
  std::vector<double> arc{0};
  for (size_t k = 1; k < path.size(); ++k)
    arc.push_back(arc.back() + distance(vertexPosition(mesh, path[k - 1]), vertexPosition(mesh, path[k])));
  const vtkSmartPointer<vtkPolyData> surface = toPolyData(mesh);
  const std::vector<double> depth = ridgeIndentation(surface, outwardVertexNormals(surface), path, arc, o.window);
  NotchAnchor best;
  for (size_t k = 0; k < path.size(); ++k) {
    if (distance(vertexPosition(mesh, path[k]), near) > o.searchRadius) continue;
    ++best.candidates;
    if (best.vertex < 0 || depth[k] > best.indentation) best.vertex = path[k], best.indentation = depth[k];
  }
  if (best.vertex < 0)
    throw std::invalid_argument("notch on the ridge: no ridge point within " + std::to_string(o.searchRadius) +
                                " mm of the curve's end");
  best.position = vertexPosition(mesh, best.vertex);
  return best;
}

std::vector<Vec3> anchoredCurve(const TriMesh& mesh, const std::vector<Vec3>& curve, int end, const Vec3& anchor,
                                bool fade) {
  if (curve.empty()) throw std::invalid_argument("anchored curve: the curve is empty");
  if (end != 0 && end != 1) throw std::invalid_argument("anchored curve: the end must be 0 (first) or 1 (last)");
  const Vec3 t = sub(anchor, end == 0 ? curve.front() : curve.back());
  const std::vector<double> arc = arcFromFirst(curve);
  std::vector<Vec3> out = shiftedOntoSurface(mesh, curve, [&](size_t k) {
    const double fromAnchor = arc.back() > 0 ? (end == 0 ? arc[k] : arc.back() - arc[k]) / arc.back() : 0.0;
    const double w = fade ? 1.0 - fromAnchor : 1.0;
    return Vec3{w * t[0], w * t[1], w * t[2]};
  });
  if (end == 0) out.front() = anchor; // exactly there, not the closest point of the anchor's own translation
  else out.back() = anchor;
  return out;
}

std::vector<Vec3> bothEndsAnchoredCurve(const TriMesh& mesh, const std::vector<Vec3>& curve, const Vec3& first,
                                        const Vec3& last) {
  if (curve.size() < 2) throw std::invalid_argument("anchored curve: both ends anchored needs at least two points");
  const Vec3 t0 = sub(first, curve.front()), t1 = sub(last, curve.back());
  const std::vector<double> arc = arcFromFirst(curve);
  std::vector<Vec3> out = shiftedOntoSurface(mesh, curve, [&](size_t k) {
    const double f = arc.back() > 0 ? arc[k] / arc.back() : double(k) / double(curve.size() - 1);
    return Vec3{(1 - f) * t0[0] + f * t1[0], (1 - f) * t0[1] + f * t1[1], (1 - f) * t0[2] + f * t1[2]};
  });
  out.front() = first, out.back() = last;
  return out;
}

} // namespace hepatica
