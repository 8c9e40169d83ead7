#include "resection/VirtualResection.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "resection/ResectionPaths.h"
#include "scene/VectorMath.h"

namespace hepatica {

namespace {

constexpr double kMaxSlope = 5; // between two interpolated points, across the fitted plane (79 degrees)

double tps(double r2) { return r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0; } // r^2 log r

Vec3 unit(const Vec3& a) {
  const double n = norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

VirtualResection finish(const PlacedMask& liver, Mask parts, const Mask* tumour, const std::string& what) {
  VirtualResection r;
  const double voxel = liver.voxelML();
  const bool useTumour = tumour && tumour->size() == parts.size();
  if (tumour && tumour->size() > 0 && !useTumour) throw std::invalid_argument("tumours: not on the liver's voxel grid");
  double tumourRemnant = 0;
  for (size_t v = 0; v < parts.size(); ++v) {
    if (!parts.data[v]) continue;
    const bool t = useTumour && tumour->data[v];
    r.volumes.liverML += voxel;
    if (t) r.volumes.tumourML += voxel;
    if (parts.data[v] == 2) r.volumes.resectedML += voxel;
    else r.volumes.remnantML += voxel, tumourRemnant += t ? voxel : 0;
  }
  if (r.volumes.resectedML <= 0 || r.volumes.remnantML <= 0)
    throw std::invalid_argument(what + " does not split the liver: " +
                                (r.volumes.resectedML <= 0 ? "nothing is resected" : "nothing remains"));
  r.volumes.flrvML = r.volumes.remnantML - tumourRemnant;
  const double functional = r.volumes.liverML - r.volumes.tumourML;
  r.volumes.flrvPercent = functional > 0 ? 100.0 * r.volumes.flrvML / functional : 0;
  r.parts.geometry = liver.geometry;
  r.parts.mask = std::move(parts);
  return r;
}

} // namespace

ResectionSurface ResectionSurface::fromPlane(const Plane& plane) {
  ResectionSurface s;
  s.plane_ = plane;
  s.setAxes();
  return s;
}

void ResectionSurface::setAxes() {
  const Vec3& n = plane_.normal;
  u_ = unit(cross(std::abs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}, n));
  v_ = cross(n, u_);
}

ResectionSurface ResectionSurface::fromPoints(const std::vector<Vec3>& all, double smoothing, int maxPoints) {
  if (all.size() < 3) throw std::invalid_argument("resection surface: needs at least three curve points");
  std::vector<Vec3> pts;
  const size_t step = std::max<size_t>(1, all.size() / size_t(std::max(maxPoints, 3)));
  for (size_t i = 0; i < all.size(); i += step) pts.push_back(all[i]);
  return fit(pts, smoothing, nullptr);
}

ResectionSurface ResectionSurface::throughPoints(const std::vector<Vec3>& points, const Vec3& orientation) {
  if (points.size() < 3) throw std::invalid_argument("resection surface: needs at least three handles");
  return fit(points, 0.0, &orientation);
}

ResectionSurface ResectionSurface::fit(const std::vector<Vec3>& pts, double smoothing, const Vec3* orientation) {
  ResectionSurface s;
  s.plane_ = fitPlane(pts);
  Vec3& n = s.plane_.normal;
  if (orientation && n[0] * (*orientation)[0] + n[1] * (*orientation)[1] + n[2] * (*orientation)[2] < 0)
    n = {-n[0], -n[1], -n[2]};
  s.setAxes();
  const int m = int(pts.size());
  Eigen::MatrixX2d c(m, 2);
  Eigen::VectorXd h(m);
  for (int i = 0; i < m; ++i) {
    const Vec3 d{pts[i][0] - s.plane_.point[0], pts[i][1] - s.plane_.point[1], pts[i][2] - s.plane_.point[2]};
    c(i, 0) = d[0] * s.u_[0] + d[1] * s.u_[1] + d[2] * s.u_[2];
    c(i, 1) = d[0] * s.v_[0] + d[1] * s.v_[1] + d[2] * s.v_[2];
    h[i] = s.plane_.signedDistance(pts[i]);
  }
  const Eigen::MatrixX2d centred = c.rowwise() - c.colwise().mean();
  const Eigen::Matrix2d cov = centred.transpose() * centred / m;
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues()[0] < 1e-6 * (cov.trace() + 1e-12))
    throw std::invalid_argument("resection surface: the points lie on a line");
  if (m < 6) return s; // the plane is all a handful of points can define
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m + 3, m + 3);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const double r2 = (c.row(i) - c.row(j)).squaredNorm(), dh = h[i] - h[j];
      // Interpolating two points nearly above one another needs a wall between them.
      if (j > i && smoothing == 0 && dh * dh > kMaxSlope * kMaxSlope * r2)
        throw std::invalid_argument("resection surface: points " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                                    " lie almost on one line across the surface (it would fold): move one of them sideways");
      A(i, j) = tps(r2);
    }
    A(i, i) += smoothing;
    A(i, m) = A(m, i) = 1;
    A(i, m + 1) = A(m + 1, i) = c(i, 0);
    A(i, m + 2) = A(m + 2, i) = c(i, 1);
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m + 3);
  b.head(m) = h;
  const Eigen::VectorXd x = A.fullPivLu().solve(b);
  s.centres_ = c;
  s.weights_ = x.head(m);
  s.affine_ = x.tail(3);
  return s;
}

double ResectionSurface::offset(double a, double b) const {
  if (weights_.size() == 0) return 0;
  double f = affine_[0] + affine_[1] * a + affine_[2] * b;
  for (int i = 0; i < centres_.rows(); ++i)
    f += weights_[i] * tps((centres_(i, 0) - a) * (centres_(i, 0) - a) + (centres_(i, 1) - b) * (centres_(i, 1) - b));
  return f;
}

double ResectionSurface::height(const Vec3& p) const {
  const double w = plane_.signedDistance(p);
  if (weights_.size() == 0) return w;
  const Vec3 d{p[0] - plane_.point[0], p[1] - plane_.point[1], p[2] - plane_.point[2]};
  return w - offset(d[0] * u_[0] + d[1] * u_[1] + d[2] * u_[2], d[0] * v_[0] + d[1] * v_[1] + d[2] * v_[2]);
}

Vec3 ResectionSurface::pointAt(double a, double b) const {
  const double w = offset(a, b);
  Vec3 p;
  for (int k = 0; k < 3; ++k) p[k] = plane_.point[k] + a * u_[k] + b * v_[k] + w * plane_.normal[k];
  return p;
}

std::vector<int> parseSegmentList(const std::string& text) {
  static const char* roman[] = {"I", "II", "III", "IV", "V", "VI", "VII", "VIII"};
  std::vector<int> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    part.erase(std::remove_if(part.begin(), part.end(), ::isspace), part.end());
    std::string upper = part;
    for (char& ch : upper) ch = char(std::toupper(ch));
    int found = 0;
    for (int s = 0; s < 8; ++s)
      if (upper == roman[s] || upper == std::to_string(s + 1)) found = s + 1;
    if (!found) throw std::invalid_argument("segment list: '" + part + "' is not a segment (I-VIII or 1-8)");
    out.push_back(found);
  }
  if (out.empty()) throw std::invalid_argument("segment list: empty ('" + text + "')");
  return out;
}

VirtualResection resectSegments(const PlacedMask& liver, const PlacedMask& segments, const std::vector<int>& removed,
                                const Mask* tumour) {
  if (!segments.mask.sameGrid(liver.mask)) throw std::invalid_argument("segments: not on the liver's voxel grid");
  Mask parts(liver.mask.nx, liver.mask.ny, liver.mask.nz, liver.mask.spacing, 0);
  bool present = false;
  for (size_t v = 0; v < parts.size(); ++v) {
    if (!liver.mask.data[v]) continue;
    const bool out = std::find(removed.begin(), removed.end(), int(segments.mask.data[v])) != removed.end();
    present |= out;
    parts.data[v] = out ? 2 : 1;
  }
  if (!present) throw std::invalid_argument("virtual resection: none of the selected segments has a voxel");
  return finish(liver, std::move(parts), tumour, "the segment selection");
}

VirtualResection resectBySurface(const PlacedMask& liver, const ResectionSurface& surface, ResectedSide side,
                                 const Mask* tumour) {
  const Mask& m = liver.mask;
  Mask parts(m.nx, m.ny, m.nz, m.spacing, 0);
  size_t positive = 0, total = 0;
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i) {
        const size_t v = m.index(i, j, k);
        if (!m.data[v]) continue;
        const bool pos = surface.height(liver.position(i, j, k)) >= 0;
        parts.data[v] = pos ? 2 : 1;
        positive += pos, ++total;
      }
  const bool removePositive = side == ResectedSide::Positive || (side == ResectedSide::Smaller && 2 * positive <= total);
  if (!removePositive)
    for (uint8_t& p : parts.data)
      if (p) p = uint8_t(3 - p);
  return finish(liver, std::move(parts), tumour, "the resection surface");
}

SegmentSplit splitBySegment(const VirtualResection& r, const PlacedMask& segments) {
  if (!segments.mask.sameGrid(r.parts.mask)) throw std::invalid_argument("segments: not on the liver's voxel grid");
  SegmentSplit out;
  const double voxel = r.parts.voxelML();
  for (size_t v = 0; v < r.parts.mask.size(); ++v) {
    const int s = segments.mask.data[v], part = r.parts.mask.data[v];
    if (s < 1 || s > 8 || part == 0) continue;
    (part == 2 ? out.resectedML : out.remnantML)[size_t(s)] += voxel;
  }
  return out;
}

std::array<vtkSmartPointer<vtkPolyData>, 2> partSurfaces(const TriMesh& surface, const VirtualResection& r) {
  const std::vector<int> part = vertexSegments(surface, r.parts);
  std::array<std::vector<int>, 2> faces;
  for (int f = 0; f < surface.faceCount(); ++f) {
    int resected = 0, labelled = 0;
    for (int c = 0; c < 3; ++c) {
      const int p = part[size_t(surface.F(f, c))];
      if (p) ++labelled, resected += p == 2 ? 1 : 0;
    }
    if (labelled == 0) continue;
    faces[2 * resected > labelled ? 1 : 0].push_back(f);
  }
  std::array<vtkSmartPointer<vtkPolyData>, 2> out;
  for (int k = 0; k < 2; ++k) {
    Faces F(Eigen::Index(faces[k].size()), 3);
    for (size_t i = 0; i < faces[k].size(); ++i) F.row(Eigen::Index(i)) = surface.F.row(faces[k][i]);
    out[k] = toPolyData(surface.V, F);
  }
  return out;
}

} // namespace hepatica
