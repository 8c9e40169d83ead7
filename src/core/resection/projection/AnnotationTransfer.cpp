#include "resection/projection/AnnotationTransfer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hepatica {

namespace {

double distance(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

int closestVertex(const TriMesh& m, const Vec3& p) {
  Eigen::Index best = 0;
  (m.V.rowwise() - Eigen::RowVector3d(p[0], p[1], p[2])).rowwise().squaredNorm().minCoeff(&best);
  return int(best);
}

void checkAtlas(const std::vector<int>& alignmentLandmarks, const std::vector<AnnotatedLiver>& atlas) {
  for (const AnnotatedLiver& a : atlas) {
    if (!a.liver) throw std::invalid_argument("annotated liver " + a.name + ": no mapped liver");
    if (a.alignmentLandmarks.size() != alignmentLandmarks.size())
      throw std::invalid_argument("annotated liver " + a.name + ": " + std::to_string(a.alignmentLandmarks.size()) +
                                  " alignment landmarks, the new liver has " +
                                  std::to_string(alignmentLandmarks.size()));
    if (a.points.size() != atlas.front().points.size())
      throw std::invalid_argument("annotated liver " + a.name + ": " + std::to_string(a.points.size()) +
                                  " annotated points, " + atlas.front().name + " has " +
                                  std::to_string(atlas.front().points.size()));
  }
}

} // namespace

AnnotationTransfer transferAnnotations(const MappedLiver& liver, const std::vector<int>& alignmentLandmarks,
                                       const std::vector<AnnotatedLiver>& atlas, const AlignmentOptions& options,
                                       Progress& progress) {
  checkAtlas(alignmentLandmarks, atlas);
  AnnotationTransfer out;
  for (size_t i = 0; i < atlas.size(); ++i) {
    const AnnotatedLiver& a = atlas[i];
    progress.report(double(i) / double(atlas.size()), "annotations of " + a.name);
    Progress leg = progress.sub(double(i) / double(atlas.size()), double(i + 1) / double(atlas.size()));
    try {
      const ProjectionRoute route = directRoute(liver, alignmentLandmarks, *a.liver, a.alignmentLandmarks, options, leg);
      out.perAtlas.push_back(projectTargetCurves(route, {a.points}).front());
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      // One annotated liver whose map cannot be aligned leaves the others' votes.
      out.perAtlas.emplace_back();
      out.failures.push_back(a.name + ": " + e.what());
    }
  }
  progress.report(1.0, "annotations transferred");
  return out;
}

Vec3 geometricMedian(const std::vector<Vec3>& points) {
  if (points.empty()) throw std::invalid_argument("geometric median: no points");
  Vec3 m{0, 0, 0};
  for (const Vec3& p : points)
    for (int k = 0; k < 3; ++k) m[k] += p[k] / double(points.size());
  for (int iteration = 0; iteration < 100; ++iteration) {
    Vec3 next{0, 0, 0};
    double weight = 0;
    for (const Vec3& p : points) {
      // A point at the current estimate would get an infinite weight; 1e-9 mm keeps it finite and dominant.
      const double w = 1.0 / std::max(distance(p, m), 1e-9);
      for (int k = 0; k < 3; ++k) next[k] += w * p[k];
      weight += w;
    }
    for (double& x : next) x /= weight;
    const double moved = distance(next, m);
    m = next;
    if (moved < 1e-6) break;
  }
  return m;
}

std::vector<FusedPoint> fuseTransfers(const TriMesh& liver, const AnnotationTransfer& transfer,
                                      const std::vector<size_t>& use) {
  std::vector<size_t> entries = use;
  if (entries.empty())
    for (size_t i = 0; i < transfer.perAtlas.size(); ++i) entries.push_back(i);
  std::vector<const std::vector<Vec3>*> voters;
  for (size_t i : entries) {
    if (i >= transfer.perAtlas.size())
      throw std::invalid_argument("fuse transfers: atlas entry " + std::to_string(i) + " does not exist");
    if (!transfer.perAtlas[i].empty()) voters.push_back(&transfer.perAtlas[i]);
  }
  if (voters.empty()) throw std::invalid_argument("fuse transfers: none of the chosen annotated livers could be aligned");
  std::vector<FusedPoint> out(voters.front()->size());
  for (size_t k = 0; k < out.size(); ++k) {
    std::vector<Vec3> votes;
    for (const auto* v : voters) votes.push_back((*v)[k]);
    FusedPoint& f = out[k];
    f.position = geometricMedian(votes);
    f.vertex = closestVertex(liver, f.position);
    f.votes = int(votes.size());
    std::vector<double> d;
    for (const Vec3& p : votes) d.push_back(distance(p, f.position));
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    f.spread = d[d.size() / 2];
  }
  return out;
}

} // namespace hepatica
