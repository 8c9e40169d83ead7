#include "resection/FunctionalSegments.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "scene/VectorMath.h"

namespace hepatica {

const char* toString(SegmentMethod m) { return m == SegmentMethod::Planar ? "planar" : "territory"; }

const char* segmentName(int segment) {
  static const char* names[] = {"", "I", "II", "III", "IV", "V", "VI", "VII", "VIII"};
  return segment >= 1 && segment <= 8 ? names[segment] : "";
}

Plane fitPlane(const std::vector<Vec3>& points) {
  if (points.size() < 3) throw std::invalid_argument("a plane needs at least three points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Vec3& p : points) mean += Eigen::Vector3d(p[0], p[1], p[2]);
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0); // smallest eigenvalue first
  return {{mean[0], mean[1], mean[2]}, {n[0], n[1], n[2]}};
}

namespace {

Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 1};
}
void orient(Plane& p, const Vec3& positiveSide) {
  if (p.signedDistance(positiveSide) < 0) p.normal = {-p.normal[0], -p.normal[1], -p.normal[2]};
}
double wrap(double a) {
  while (a < 0) a += 2 * M_PI;
  while (a >= 2 * M_PI) a -= 2 * M_PI;
  return a;
}

Vec3 meanOf(const std::vector<Vec3>& pts) {
  Vec3 m{0, 0, 0};
  for (const Vec3& p : pts)
    for (int a = 0; a < 3; ++a) m[a] += p[a] / double(pts.size());
  return m;
}

/// Vein centre-line points with the IVC axis sampled over the vein's height.
std::vector<Vec3> veinWithAxis(const std::vector<Vec3>& vein, const HepaticVeins& h) {
  std::vector<Vec3> pts = vein;
  const double zTop = h.confluence()[2];
  double zLo = zTop;
  for (const Vec3& p : vein) zLo = std::min(zLo, p[2]);
  const size_t n = std::max<size_t>(vein.size() / 2, 8);
  for (size_t i = 0; i < n; ++i) pts.push_back(h.axisAt(zTop + (zLo - zTop) * double(i) / double(n - 1)));
  return pts;
}

/// Radius^2-weighted circular mean angle of the vein nodes in each height bin;
/// empty bins interpolated, the ends held constant.
std::vector<double> angleProfile(const HepaticVeins& h, int vein, double z0, double dz, int bins) {
  std::vector<double> sx(bins, 0), sy(bins, 0);
  for (int v = 0; v < h.skeleton.size(); ++v) {
    if (h.vein[v] != vein) continue;
    const Vec3& p = h.skeleton.points[v];
    const Vec3 c = h.axisAt(p[2]);
    if (std::hypot(p[0] - c[0], p[1] - c[1]) < 5.0) continue; // too close to the axis for a stable angle
    const int b = std::clamp(int((p[2] - z0) / dz), 0, bins - 1);
    const double a = angleAroundAxis(p, c), w = h.skeleton.radius[v] * h.skeleton.radius[v];
    sx[b] += w * std::cos(a), sy[b] += w * std::sin(a);
  }
  std::vector<double> angle(bins, std::numeric_limits<double>::quiet_NaN());
  for (int b = 0; b < bins; ++b)
    if (sx[b] != 0 || sy[b] != 0) angle[b] = wrap(std::atan2(sy[b], sx[b]));
  int first = -1;
  for (int b = 0; b < bins; ++b)
    if (!std::isnan(angle[b])) {
      if (first < 0)
        for (int e = 0; e < b; ++e) angle[e] = angle[b];
      else
        for (int e = first + 1; e < b; ++e) angle[e] = angle[first] + (angle[b] - angle[first]) * (e - first) / double(b - first);
      first = b;
    }
  if (first < 0) return {};
  for (int e = first + 1; e < bins; ++e) angle[e] = angle[first];
  return angle;
}

/// From the bifurcation along the heaviest child of the LPV or RPV, at most
/// `maxLength` mm, until `ends(child masses, heaviest first)` says the stem
/// divides there.
std::vector<Vec3> followStem(const PortalBranches& portal, PortalPart part, double maxLength,
                             const std::function<bool(const std::vector<double>&)>& ends) {
  const VesselSkeleton& s = portal.skeleton;
  const auto summary = subtreeSummaries(s);
  const auto children = s.children();
  int v = -1;
  for (int c : children[portal.bifurcation])
    if (portal.part[c] == part && (v < 0 || summary[c].mass > summary[v].mass)) v = c;
  std::vector<Vec3> out;
  double length = 0;
  while (v >= 0 && length <= maxLength) {
    out.push_back(s.points[v]);
    length += distance(s.points[v], s.points[s.parent[v]]);
    std::vector<int> c = children[v];
    if (c.empty()) break;
    std::sort(c.begin(), c.end(), [&](int a, int b) { return summary[a].mass > summary[b].mass; });
    std::vector<double> masses;
    for (int w : c) masses.push_back(summary[w].mass);
    if (ends(masses)) break;
    v = c[0];
  }
  return out;
}

/// The stem of the LPV or RPV for the transverse plane: until the second
/// child holds a quarter of the volume.
std::vector<Vec3> portalStem(const PortalBranches& portal, PortalPart part, double maxLength) {
  return followStem(portal, part, maxLength, [](const std::vector<double>& m) {
    double total = 0;
    for (double x : m) total += x;
    return m.size() >= 2 && m[1] >= 0.25 * total;
  });
}

/// The main stem of the LPV (for its umbilical portion): while the heaviest
/// child holds at least 40 % of the subtree below (a split into comparable
/// branches ends it).
std::vector<Vec3> leftMainStem(const PortalBranches& portal, double maxLength) {
  return followStem(portal, PortalPart::Left, maxLength, [](const std::vector<double>& m) {
    double total = 0;
    for (double x : m) total += x;
    return m[0] < 0.4 * total;
  });
}

} // namespace

std::vector<Vec3> umbilicalPortion(const PortalBranches& portal, double minLength, double maxLength) {
  const std::vector<Vec3> stem = leftMainStem(portal, maxLength);
  if (stem.size() < 3) return {};
  // Direction over ~10 mm windows: anterior (-y) dominating the left-right run.
  auto anteriorAt = [&](size_t i) {
    size_t j = i;
    double l = 0;
    while (j + 1 < stem.size() && l < 10) {
      l += distance(stem[j + 1], stem[j]);
      ++j;
    }
    const Vec3 d = sub(stem[j], stem[i]);
    return j > i && -d[1] > std::abs(d[0]);
  };
  size_t start = 0;
  while (start + 1 < stem.size() && !anteriorAt(start)) ++start;
  if (start + 1 >= stem.size()) return {};
  // The portion ends where the stem stops running anteriorly (e.g. turns into a segment III branch).
  size_t end = start;
  while (end + 1 < stem.size() && anteriorAt(end + 1)) ++end;
  std::vector<Vec3> portion(stem.begin() + long(start), stem.begin() + long(std::min(end + 2, stem.size())));
  double length = 0;
  for (size_t i = 1; i < portion.size(); ++i) {
    length += distance(portion[i], portion[i - 1]);
  }
  return length >= minLength ? portion : std::vector<Vec3>{};
}

CouinaudFrame couinaudFrame(const PortalBranches& portal, const HepaticVeins& hepatic, const SegmentOptions& options) {
  CouinaudFrame f;
  f.confluence = hepatic.confluence();
  f.ivcDirection = hepatic.ivcDirection;
  f.bifurcation = portal.bifurcationPoint();
  f.caudateWidthFactor = options.caudateWidthFactor;
  std::array<std::vector<Vec3>, 3> veins;
  double zMin = f.confluence[2], zMax = f.confluence[2];
  for (int v = 0; v < hepatic.skeleton.size(); ++v)
    if (hepatic.vein[v] >= 0) {
      veins[hepatic.vein[v]].push_back(hepatic.skeleton.points[v]);
      zMin = std::min(zMin, hepatic.skeleton.points[v][2]);
      zMax = std::max(zMax, hepatic.skeleton.points[v][2]);
    }
  for (int k = 0; k < 3; ++k) {
    if (veins[k].size() < 3) throw std::invalid_argument("hepatic veins: a vein has fewer than three centre-line points");
    f.veinPlane[k] = fitPlane(veinWithAxis(veins[k], hepatic));
  }
  const Vec3 centre[3] = {meanOf(veins[0]), meanOf(veins[1]), meanOf(veins[2])};
  orient(f.veinPlane[RHV], centre[MHV]);
  f.veinPlane[MHV].normal = dot(f.veinPlane[MHV].normal, sub(centre[LHV], centre[RHV])) < 0
                                ? Vec3{-f.veinPlane[MHV].normal[0], -f.veinPlane[MHV].normal[1], -f.veinPlane[MHV].normal[2]}
                                : f.veinPlane[MHV].normal;
  orient(f.veinPlane[LHV], centre[LHV]);
  if (f.veinPlane[LHV].signedDistance(centre[MHV]) > 0) {
    // The LHV plane fit passes by the MHV's centre: orient by the left-lateral direction instead.
    Plane& l = f.veinPlane[LHV];
    if (l.normal[0] < 0) l.normal = {-l.normal[0], -l.normal[1], -l.normal[2]};
  }
  f.dz = options.veinBinMM;
  f.z0 = zMin;
  const int bins = std::max(1, int(std::ceil((zMax - zMin) / f.dz)) + 1);
  for (int k = 0; k < 3; ++k) {
    f.veinAngle[k] = angleProfile(hepatic, k, f.z0, f.dz, bins);
    if (f.veinAngle[k].empty()) f.veinAngle[k].assign(bins, angleAroundAxis(centre[k], f.axisAt(centre[k][2])));
  }
  // Keep RHV < MHV < LHV at every height (crossing surfaces would leave a sector empty).
  for (int b = 0; b < bins; ++b) {
    f.veinAngle[MHV][b] = std::max(f.veinAngle[MHV][b], f.veinAngle[RHV][b] + 0.05);
    f.veinAngle[LHV][b] = std::max(f.veinAngle[LHV][b], f.veinAngle[MHV][b] + 0.05);
  }
  // Transverse plane: through the bifurcation, containing the line from the RPV to the LPV, as horizontal as that allows.
  const std::vector<Vec3> left = portalStem(portal, PortalPart::Left, options.portalBranchLengthMM);
  const std::vector<Vec3> right = portalStem(portal, PortalPart::Right, options.portalBranchLengthMM);
  if (left.empty() || right.empty()) throw std::invalid_argument("portal vein: the left or right portal vein is missing");
  const Vec3 d = normalized(sub(meanOf(left), meanOf(right)));
  Vec3 n = {-d[2] * d[0], -d[2] * d[1], 1.0 - d[2] * d[2]};
  f.portalPlane = {f.bifurcation, normalized(n)};
  if (options.umbilicalFissure) {
    f.umbilicalPortion = umbilicalPortion(portal, options.umbilicalMinLengthMM);
    if (!f.umbilicalPortion.empty()) {
      // Vertical plane along the portion's main horizontal direction.
      const Vec3 c = meanOf(f.umbilicalPortion);
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (const Vec3& p : f.umbilicalPortion) {
        const Eigen::Vector2d d(p[0] - c[0], p[1] - c[1]);
        cov += d * d.transpose();
      }
      const Eigen::Vector2d along = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
      f.umbilicalPlane = {c, {-along[1], along[0], 0}};
      orient(f.umbilicalPlane, {f.umbilicalPlane.point[0] + 100, f.umbilicalPlane.point[1], f.umbilicalPlane.point[2]});
      f.umbilicalBoundary = true;
    }
  }
  return f;
}

Vec3 CouinaudFrame::axisAt(double z) const {
  const double t = std::abs(ivcDirection[2]) > 1e-6 ? (z - confluence[2]) / ivcDirection[2] : 0.0;
  return {confluence[0] + t * ivcDirection[0], confluence[1] + t * ivcDirection[1], z};
}

double CouinaudFrame::veinAngleAt(int vein, double z) const {
  const auto& a = veinAngle[vein];
  const int b = std::clamp(int(std::floor((z - z0) / dz)), 0, int(a.size()) - 1);
  return a[b];
}

bool CouinaudFrame::inCaudateRegion(const Vec3& p) const {
  const Vec3 ivc = axisAt(bifurcation[2]);
  const double ax = ivc[0] - bifurcation[0], ay = ivc[1] - bifurcation[1];
  const double len2 = ax * ax + ay * ay, len = std::sqrt(len2);
  if (len < 1e-6) return false;
  const double px = p[0] - bifurcation[0], py = p[1] - bifurcation[1];
  const double t = (px * ax + py * ay) / len2;
  if (t < 0.15 || t > 1.0) return false;
  const double lateral = std::abs(px * ay - py * ax) / len;
  return lateral <= caudateWidthFactor * len && p[2] <= confluence[2] && p[2] >= bifurcation[2] - 0.5 * len;
}

Sector CouinaudFrame::planarSector(const Vec3& p) const {
  if (inCaudateRegion(p)) return Sector::Caudate;
  if (veinPlane[MHV].signedDistance(p) >= 0)
    return leftLateral(p, veinPlane[LHV].signedDistance(p) >= 0) ? Sector::LeftLateral : Sector::LeftMedial;
  return veinPlane[RHV].signedDistance(p) >= 0 ? Sector::RightAnterior : Sector::RightPosterior;
}

Sector CouinaudFrame::territorySector(const Vec3& p) const {
  if (inCaudateRegion(p)) return Sector::Caudate;
  const double a = angleAroundAxis(p, axisAt(p[2]));
  if (a < veinAngleAt(RHV, p[2])) return Sector::RightPosterior;
  if (a < veinAngleAt(MHV, p[2])) return Sector::RightAnterior;
  return leftLateral(p, a >= veinAngleAt(LHV, p[2])) ? Sector::LeftLateral : Sector::LeftMedial;
}

namespace {

int segmentOf(Sector s, bool superior) {
  switch (s) {
  case Sector::Caudate: return 1;
  case Sector::LeftLateral: return superior ? 2 : 3;
  case Sector::LeftMedial: return 4;
  case Sector::RightAnterior: return superior ? 8 : 5;
  case Sector::RightPosterior: return superior ? 7 : 6;
  }
  return 0;
}

Sector sectorOfSegment(int s) {
  switch (s) {
  case 1: return Sector::Caudate;
  case 2: case 3: return Sector::LeftLateral;
  case 4: return Sector::LeftMedial;
  case 5: case 8: return Sector::RightAnterior;
  default: return Sector::RightPosterior;
  }
}

/// Segment fed by each portal skeleton node (0 = none): every subtree whose
/// vessel volume lies mostly (coherence) in one segment feeds that segment.
std::vector<int> portalFeeds(const PortalBranches& portal, const CouinaudFrame& f, double coherence) {
  const VesselSkeleton& s = portal.skeleton;
  std::vector<std::array<double, 9>> hist(s.points.size());
  std::vector<int> own(s.points.size(), 0);
  for (int v = 0; v < s.size(); ++v) {
    hist[v].fill(0);
    own[v] = segmentOf(f.territorySector(s.points[v]), f.superior(s.points[v]));
  }
  const auto order = s.topologicalOrder();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int v = *it, p = s.parent[v];
    if (p < 0) continue;
    hist[v][own[v]] += M_PI * s.radius[v] * s.radius[v] * distance(s.points[v], s.points[p]);
    for (int k = 0; k < 9; ++k) hist[p][k] += hist[v][k];
  }
  const auto children = s.children();
  std::vector<int> feeds(s.points.size(), 0);
  std::vector<int> stack;
  for (int v = 0; v < s.size(); ++v)
    if (portal.part[v] == PortalPart::Trunk)
      for (int c : children[v])
        if (portal.part[c] != PortalPart::Trunk) stack.push_back(c);
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    double total = 0;
    for (double h : hist[v]) total += h;
    const int best = int(std::max_element(hist[v].begin() + 1, hist[v].end()) - hist[v].begin());
    if (total > 0 && hist[v][best] >= coherence * total) {
      std::vector<int> sub{v};
      while (!sub.empty()) {
        const int w = sub.back();
        sub.pop_back();
        feeds[w] = best;
        for (int c : children[w]) sub.push_back(c);
      }
      continue;
    }
    for (int c : children[v]) stack.push_back(c);
  }
  return feeds;
}

} // namespace

int CouinaudFrame::planarSegment(const Vec3& p) const { return segmentOf(planarSector(p), superior(p)); }

FunctionalSegments computeFunctionalSegments(const PlacedMask& liver, const PortalBranches& portal,
                                             const HepaticVeins& hepatic, const SegmentOptions& options,
                                             Progress& progress) {
  const Box box = nonzeroBox(liver.mask, 1);
  if (box.empty()) throw std::invalid_argument("liver: the mask is empty");
  progress.report(0.0, "functional segments");
  FunctionalSegments out;
  out.method = options.method;
  out.frame = couinaudFrame(portal, hepatic, options);
  const CouinaudFrame& f = out.frame;
  const PlacedMask in = cropPlaced(liver, box);
  const Mask& m = in.mask;
  Mask label(m.nx, m.ny, m.nz, m.spacing, 0);
  std::vector<uint8_t> sector(m.size(), 255);
  for (int k = 0; k < m.nz; ++k) {
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i) {
        const size_t v = m.index(i, j, k);
        if (!m.data[v]) continue;
        const Vec3 p = in.position(i, j, k);
        const Sector s = options.method == SegmentMethod::Planar ? f.planarSector(p) : f.territorySector(p);
        sector[v] = uint8_t(s);
        label.data[v] = uint8_t(segmentOf(s, f.superior(p)));
      }
    if (k % 16 == 0) progress.report(0.3 * k / m.nz);
  }
  if (options.method == SegmentMethod::Territory) {
    // Multi-source shortest paths from the feeding portal branches, inside the liver and each source's sector.
    const std::vector<int> feeds = portalFeeds(portal, f, options.coherentSubtreeFraction);
    std::vector<float> dist(m.size(), std::numeric_limits<float>::infinity());
    Mask reached(m.nx, m.ny, m.nz, m.spacing, 0);
    // Dial's bucket queue (bucket width = the shortest step): settles voxels in
    // distance order up to one step, several times faster than a binary heap.
    const float width = float(std::min({m.spacing[0], m.spacing[1], m.spacing[2]}));
    const size_t nb = size_t(std::ceil(std::sqrt(m.spacing[0] * m.spacing[0] + m.spacing[1] * m.spacing[1] +
                                                 m.spacing[2] * m.spacing[2]) / width)) + 2;
    std::vector<std::vector<size_t>> buckets(nb);
    size_t queued = 0;
    auto push = [&](float d, size_t w) { buckets[size_t(d / width) % nb].push_back(w), ++queued; };
    // A sector whose two segments are not both fed keeps the planar split there
    // (one branch would otherwise flood the whole sector).
    std::array<int, 9> fed{};
    for (int f : feeds) ++fed[f];
    auto usable = [&](int segment) {
      switch (segment) {
      case 5: case 8: return fed[5] > 0 && fed[8] > 0;
      case 6: case 7: return fed[6] > 0 && fed[7] > 0;
      case 2: case 3: return fed[2] > 0 && fed[3] > 0;
      default: return true;
      }
    };
    for (int v = 0; v < portal.skeleton.size(); ++v) {
      if (!feeds[v] || !usable(feeds[v])) continue;
      const Vec3 ijk = in.geometry.physicalToIndex(portal.skeleton.points[v]);
      const int i = int(std::lround(ijk[0])), j = int(std::lround(ijk[1])), k = int(std::lround(ijk[2]));
      if (!m.contains(i, j, k)) continue;
      const size_t w = m.index(i, j, k);
      if (!m.data[w] || sector[w] != uint8_t(sectorOfSegment(feeds[v]))) continue;
      if (dist[w] > 0) dist[w] = 0, label.data[w] = uint8_t(feeds[v]), push(0.f, w);
    }
    struct Step { long off; int dx, dy, dz; float len; };
    std::vector<Step> steps;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx || dy || dz)
            steps.push_back({(long(dz) * m.ny + dy) * m.nx + dx, dx, dy, dz,
                             float(std::sqrt(std::pow(dx * m.spacing[0], 2) + std::pow(dy * m.spacing[1], 2) +
                                             std::pow(dz * m.spacing[2], 2)))});
    size_t settled = 0, current = 0;
    while (queued > 0) {
      std::vector<size_t>& bucket = buckets[current % nb];
      if (bucket.empty()) {
        ++current;
        continue;
      }
      const size_t v = bucket.back();
      bucket.pop_back();
      --queued;
      const float d = dist[v];
      if (reached.data[v]) continue;
      reached.data[v] = 1;
      if (++settled % 262144 == 0) progress.report(0.3 + 0.6 * double(settled) / double(m.size()));
      const int x = int(v % m.nx), y = int((v / m.nx) % m.ny), z = int(v / m.sliceSize());
      for (const Step& s : steps) {
        if (!m.contains(x + s.dx, y + s.dy, z + s.dz)) continue;
        const size_t w = size_t(long(v) + s.off);
        if (!m.data[w] || reached.data[w] || sector[w] != sector[v]) continue;
        const float nd = d + s.len;
        if (nd < dist[w]) dist[w] = nd, label.data[w] = label.data[v], push(nd, w);
      }
    }
    for (size_t v = 0; v < m.size(); ++v)
      if (m.data[v] && !reached.data[v] && sector[v] != uint8_t(Sector::Caudate) &&
          sector[v] != uint8_t(Sector::LeftMedial))
        ++out.unreachedVoxels; // keeps its planar-in-sector label
  }
  out.labels.geometry = liver.geometry;
  out.labels.mask = Mask(liver.mask.nx, liver.mask.ny, liver.mask.nz, liver.mask.spacing, 0);
  paste(label, box, out.labels.mask);
  const double voxel = liver.voxelML();
  for (uint8_t l : label.data)
    if (l) out.volumeML[l] += voxel, out.liverVolumeML += voxel;
  progress.report(1.0);
  return out;
}

} // namespace hepatica
