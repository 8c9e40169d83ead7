#include "landmarks/PathLandmarks.h"

#include <algorithm>
#include <stdexcept>

#include <vtkCell.h>
#include <vtkPolyData.h>

#include "mesh/SurfaceLocator.h"

namespace hepatica {

namespace {

const SurfaceCurve* longestNamed(const std::vector<SurfaceCurve>& paths, const std::string& name) {
  const SurfaceCurve* best = nullptr;
  for (const auto& c : paths)
    if (c.name == name && !c.points.empty() && (!best || c.length() > best->length())) best = &c;
  return best;
}

// The curve point farthest along +S (sign 1) or -S (sign -1): for an open
// curve only its two ends compete.
Vec3 extremeAlongS(const SurfaceCurve& c, double sign) {
  if (!c.closed) {
    const Vec3& a = c.points.front();
    const Vec3& b = c.points.back();
    return sign * a[2] >= sign * b[2] ? a : b;
  }
  return *std::max_element(c.points.begin(), c.points.end(),
                           [sign](const Vec3& p, const Vec3& q) { return sign * p[2] < sign * q[2]; });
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

double defaultRadius(vtkPolyData* surface) {
  double b[6];
  surface->GetBounds(b);
  return 0.05 * std::hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]);
}

} // namespace

int placeOnResectionPaths(std::vector<LandmarkProposal>& proposals, vtkPolyData* surface, const LandmarkTemplate& t,
                          const std::vector<SurfaceCurve>& paths, const PathLandmarkOptions& options) {
  const SurfaceLocator locator(surface); // validates the surface
  if (proposals.empty())
    for (const auto& d : t.landmarks) proposals.push_back({d.label, d.name, {}, -1, {}});
  if (proposals.size() != t.landmarks.size())
    throw std::invalid_argument("landmarks from paths: " + std::to_string(proposals.size()) + " proposals for the " +
                                std::to_string(t.landmarks.size()) + " landmarks of template " + t.id);
  Eigen::VectorXd concavity;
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
    Vec3 target;
    if (at == "concave") {
      if (concavity.size() == 0)
        concavity = surfaceConcavity(surface, options.curvatureRadius > 0 ? options.curvatureRadius : defaultRadius(surface));
      target = mostConcave(*path, surface, locator, concavity);
    } else {
      target = extremeAlongS(*path, at == "superior" ? 1.0 : -1.0);
    }
    p.point = locator.closest(target);
    p.vertex = nearestCorner(surface, p.point);
    p.note = "on the " + name + " path (" + at + (at == "concave" ? " point" : (path->closed ? " point of the closed path" : " end")) + ")";
    ++placed;
  }
  return placed;
}

} // namespace hepatica
