#include "resection/VesselAnatomy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "scene/VectorMath.h"

namespace hepatica {

namespace {

int nearestNode(const VesselSkeleton& s, const Vec3& p) {
  int best = 0;
  for (int v = 1; v < s.size(); ++v)
    if (distance(s.points[v], p) < distance(s.points[best], p)) best = v;
  return best;
}

/// The lowest (sign = -1) or highest (sign = +1) node at least `fraction` as thick as the thickest.
int thickExtreme(const VesselSkeleton& s, double fraction, double sign) {
  const double rMax = *std::max_element(s.radius.begin(), s.radius.end());
  int best = -1;
  for (int v = 0; v < s.size(); ++v)
    if (s.radius[v] >= fraction * rMax && (best < 0 || sign * s.points[v][2] > sign * s.points[best][2])) best = v;
  return best;
}

template <class T>
void markSubtree(const std::vector<std::vector<int>>& children, int node, T value, std::vector<T>& out) {
  std::vector<int> stack{node};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    out[v] = value;
    for (int w : children[v]) stack.push_back(w);
  }
}

} // namespace

double angleAroundAxis(const Vec3& p, const Vec3& axis) {
  const double a = std::atan2(-(p[0] - axis[0]), p[1] - axis[1]);
  return a < 0 ? a + 2 * M_PI : a;
}

std::vector<SubtreeSummary> subtreeSummaries(const VesselSkeleton& s, const std::vector<uint8_t>* weight) {
  std::vector<SubtreeSummary> out(s.points.size());
  const std::vector<int> order = s.topologicalOrder();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int v = *it;
    SubtreeSummary& o = out[v];
    if (s.parent[v] >= 0) {
      const double len = distance(s.points[v], s.points[s.parent[v]]);
      const double m = (weight && !(*weight)[v]) ? 0.0 : M_PI * s.radius[v] * s.radius[v] * len;
      o.length += len;
      for (int a = 0; a < 3; ++a) o.centroid[a] = o.centroid[a] * o.mass + s.points[v][a] * m;
      o.mass += m;
      if (o.mass > 0)
        for (int a = 0; a < 3; ++a) o.centroid[a] /= o.mass;
    } else if (o.mass == 0) {
      o.centroid = s.points[v];
    }
    if (s.parent[v] < 0) continue;
    SubtreeSummary& p = out[s.parent[v]];
    const double total = p.mass + o.mass;
    for (int a = 0; a < 3; ++a) p.centroid[a] = total > 0 ? (p.centroid[a] * p.mass + o.centroid[a] * o.mass) / total : 0;
    p.mass = total;
    p.length += o.length;
  }
  return out;
}

std::vector<uint8_t> insideFlags(const VesselSkeleton& s, const PlacedMask& mask) {
  std::vector<uint8_t> out(s.points.size(), 0);
  for (int v = 0; v < s.size(); ++v) {
    const Vec3 ijk = mask.geometry.physicalToIndex(s.points[v]);
    const int i = int(std::lround(ijk[0])), j = int(std::lround(ijk[1])), k = int(std::lround(ijk[2]));
    out[v] = mask.mask.contains(i, j, k) && mask.mask.at(i, j, k) ? 1 : 0;
  }
  return out;
}

PortalBranches identifyPortalBranches(VesselSkeleton skeleton, const std::vector<uint8_t>& inside,
                                      const VesselRules& rules) {
  if (skeleton.size() < 3) throw std::invalid_argument("portal vein: the skeleton has no branches");
  skeleton.reroot(rules.portalRoot ? nearestNode(skeleton, *rules.portalRoot)
                                   : thickExtreme(skeleton, rules.thickLeafFraction, -1.0));
  const auto summary = subtreeSummaries(skeleton, inside.empty() ? nullptr : &inside);
  if (summary[skeleton.root].mass <= 0) throw std::invalid_argument("portal vein: no part of the tree lies inside the liver");
  const auto children = skeleton.children();
  const double total = summary[skeleton.root].mass;
  PortalBranches out;
  out.part.assign(skeleton.points.size(), PortalPart::Other);
  std::vector<PortalPart>& part = out.part;
  int v = skeleton.root;
  std::vector<int> main;
  std::vector<int> trunk;
  while (true) {
    trunk.push_back(v);
    main.clear();
    for (int c : children[v])
      if (summary[c].mass >= rules.mainBranchFraction * total) main.push_back(c);
    if (main.size() >= 2) break;
    if (main.empty())
      throw std::invalid_argument("portal vein: no bifurcation into a left and a right branch (missing branches: "
                                  "the trunk ends after " + std::to_string(int(summary[skeleton.root].length -
                                  summary[v].length)) + " mm without two main branches)");
    v = main[0];
  }
  out.bifurcation = v;
  std::sort(main.begin(), main.end(), [&](int a, int b) { return summary[a].centroid[0] > summary[b].centroid[0]; });
  markSubtree(children, main[0], PortalPart::Left, part);
  for (size_t i = 1; i < main.size(); ++i) markSubtree(children, main[i], PortalPart::Right, part);
  for (int t : trunk) part[t] = PortalPart::Trunk;
  out.skeleton = std::move(skeleton);
  return out;
}

Vec3 HepaticVeins::axisAt(double z) const {
  const double t = std::abs(ivcDirection[2]) > 1e-6 ? (z - confluencePoint[2]) / ivcDirection[2] : 0.0;
  return {confluencePoint[0] + t * ivcDirection[0], confluencePoint[1] + t * ivcDirection[1], z};
}

namespace {

struct VeinCandidate {
  std::vector<int> starts;
  double mass = 0;
  Vec3 centroid{};
  double angle = 0;
};

/// The thickest part of the tree as a line (centre, unit direction pointing
/// superior, extent along it) when it is long and near vertical: the IVC.
struct IvcFit {
  bool found = false;
  Vec3 centre{}, direction{0, 0, 1};
  double lo = 0, hi = 0, radius = 0;
};

IvcFit fitIvc(const VesselSkeleton& s, int thickest, const VesselRules& rules) {
  IvcFit fit;
  const double rMax = s.radius[thickest];
  // Thick nodes near the thickest one (the IVC's skeleton radius dips where veins join, so no connectivity test).
  std::vector<int> thick;
  for (int v = 0; v < s.size(); ++v)
    if (s.radius[v] >= 0.65 * rMax && distance(s.points[v], s.points[thickest]) <= 8.0 * rMax) thick.push_back(v);
  if (thick.size() < 3) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int v : thick) mean += Eigen::Vector3d(s.points[v][0], s.points[v][1], s.points[v][2]);
  mean /= double(thick.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int v : thick) {
    const Eigen::Vector3d d = Eigen::Vector3d(s.points[v][0], s.points[v][1], s.points[v][2]) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d d = eig.eigenvectors().col(2);
  if (d[2] < 0) d = -d;
  fit.centre = {mean[0], mean[1], mean[2]};
  fit.direction = {d[0], d[1], d[2]};
  fit.lo = 1e300, fit.hi = -1e300;
  for (int v : thick) {
    const double t = (Eigen::Vector3d(s.points[v][0], s.points[v][1], s.points[v][2]) - mean).dot(d);
    fit.lo = std::min(fit.lo, t), fit.hi = std::max(fit.hi, t);
  }
  fit.radius = rMax;
  fit.found = fit.hi - fit.lo >= rules.ivcMinLengthRadii * rMax &&
              std::acos(std::min(1.0, d[2])) <= rules.ivcMaxTiltDegrees * M_PI / 180.0;
  return fit;
}

bool inIvc(const IvcFit& f, const Vec3& p) {
  const Vec3 q{p[0] - f.centre[0], p[1] - f.centre[1], p[2] - f.centre[2]};
  const double t = q[0] * f.direction[0] + q[1] * f.direction[1] + q[2] * f.direction[2];
  if (t < f.lo - f.radius || t > f.hi + f.radius) return false;
  const Vec3 r{q[0] - t * f.direction[0], q[1] - t * f.direction[1], q[2] - t * f.direction[2]};
  return std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) <= f.radius + 2.0;
}

/// Pieces of the tree left when the core (IVC and/or a ball around the
/// confluence) is removed, the lightest merged into their angular neighbours until three remain.
std::vector<VeinCandidate> veinsOutside(const HepaticVeins& h, const std::vector<uint8_t>& core, double minFraction,
                                        double minOffset) {
  const VesselSkeleton& s = h.skeleton;
  std::vector<double> mass(s.points.size(), 0.0);
  double total = 0;
  for (int v = 0; v < s.size(); ++v) {
    const int p = s.parent[v];
    if (p < 0 || core[v]) continue;
    mass[v] = M_PI * s.radius[v] * s.radius[v] * distance(s.points[v], s.points[p]);
    total += mass[v];
  }
  const auto children = s.children();
  std::vector<VeinCandidate> out;
  for (int v = 0; v < s.size(); ++v) {
    if (core[v] || s.parent[v] < 0 || !core[s.parent[v]]) continue;
    VeinCandidate c{{v}, 0, {0, 0, 0}, 0};
    std::vector<int> stack{v};
    while (!stack.empty()) {
      const int w = stack.back();
      stack.pop_back();
      c.mass += mass[w];
      for (int a = 0; a < 3; ++a) c.centroid[a] += mass[w] * s.points[w][a];
      for (int x : children[w])
        if (!core[x]) stack.push_back(x);
    }
    if (c.mass < minFraction * total || c.mass <= 0) continue;
    for (int a = 0; a < 3; ++a) c.centroid[a] /= c.mass;
    const Vec3 axis = h.axisAt(c.centroid[2]);
    if (std::hypot(c.centroid[0] - axis[0], c.centroid[1] - axis[1]) < minOffset) continue; // a piece of the IVC
    c.angle = angleAroundAxis(c.centroid, axis);
    out.push_back(c);
  }
  auto byAngle = [](auto& a, auto& b) { return a.angle < b.angle; };
  std::sort(out.begin(), out.end(), byAngle);
  while (out.size() > 3) {
    const size_t i = std::min_element(out.begin(), out.end(), [](auto& a, auto& b) { return a.mass < b.mass; }) - out.begin();
    size_t j;
    if (i == 0) j = 1;
    else if (i + 1 == out.size()) j = i - 1;
    else j = out[i].angle - out[i - 1].angle < out[i + 1].angle - out[i].angle ? i - 1 : i + 1;
    VeinCandidate& t = out[j];
    const double m = t.mass + out[i].mass;
    for (int a = 0; a < 3; ++a) t.centroid[a] = (t.centroid[a] * t.mass + out[i].centroid[a] * out[i].mass) / m;
    t.mass = m;
    t.starts.insert(t.starts.end(), out[i].starts.begin(), out[i].starts.end());
    t.angle = angleAroundAxis(t.centroid, h.axisAt(t.centroid[2]));
    out.erase(out.begin() + long(i));
    std::sort(out.begin(), out.end(), byAngle);
  }
  return out;
}

} // namespace

HepaticVeins identifyHepaticVeins(VesselSkeleton skeleton, const VesselRules& rules) {
  if (skeleton.size() < 3) throw std::invalid_argument("hepatic veins: the skeleton has no branches");
  const int thickest = int(std::max_element(skeleton.radius.begin(), skeleton.radius.end()) - skeleton.radius.begin());
  const IvcFit ivc = rules.hepaticRoot ? IvcFit{} : fitIvc(skeleton, thickest, rules);
  HepaticVeins out;
  int root;
  if (rules.hepaticRoot) root = nearestNode(skeleton, *rules.hepaticRoot);
  else root = ivc.found ? thickest : thickExtreme(skeleton, rules.thickLeafFraction, +1.0);
  skeleton.reroot(root);
  out.skeleton = std::move(skeleton);
  const VesselSkeleton& s = out.skeleton;
  out.ivcInTree = ivc.found;
  if (ivc.found) {
    const Vec3& p = s.points[root];
    const double t = (p[0] - ivc.centre[0]) * ivc.direction[0] + (p[1] - ivc.centre[1]) * ivc.direction[1] +
                     (p[2] - ivc.centre[2]) * ivc.direction[2];
    out.confluencePoint = {ivc.centre[0] + t * ivc.direction[0], ivc.centre[1] + t * ivc.direction[1],
                           ivc.centre[2] + t * ivc.direction[2]};
    out.ivcDirection = ivc.direction;
  } else {
    out.confluencePoint = s.points[root];
  }
  std::vector<VeinCandidate> veins;
  const double radii[3] = {ivc.found ? 0.0 : rules.confluenceRadiusMM, rules.confluenceRadiusMM * (ivc.found ? 1.0 : 1.5),
                           rules.confluenceRadiusMM * (ivc.found ? 1.5 : 2.25)};
  std::vector<uint8_t> core(s.points.size(), 0);
  for (double radius : radii) {
    for (int v = 0; v < s.size(); ++v)
      core[v] = v == root || distance(s.points[v], out.confluencePoint) < radius || (ivc.found && inIvc(ivc, s.points[v]));
    veins = veinsOutside(out, core, rules.minVeinFraction, ivc.found ? ivc.radius + 5.0 : 5.0);
    out.radiusUsedMM = radius;
    if (veins.size() == 3) break;
  }
  if (veins.size() != 3)
    throw std::invalid_argument("hepatic veins: found " + std::to_string(veins.size()) +
                                " main veins leaving the confluence instead of three (missing branches: right, "
                                "middle and left hepatic veins are needed)");
  if (ivc.found) {
    // The veins drain into the IVC at the top of their attachments (its thickest part may lie lower).
    double top = -1e300;
    for (const VeinCandidate& v : veins)
      for (int start : v.starts) top = std::max(top, s.points[s.parent[start]][2]);
    out.confluencePoint = out.axisAt(top);
  }
  out.vein.assign(s.points.size(), NoVein);
  const auto children = s.children();
  for (int k = 0; k < 3; ++k)
    for (int start : veins[k].starts) {
      std::vector<int> stack{start};
      while (!stack.empty()) {
        const int w = stack.back();
        stack.pop_back();
        out.vein[w] = int8_t(k);
        for (int x : children[w])
          if (!core[x]) stack.push_back(x);
      }
    }
  return out;
}

} // namespace hepatica
