#include "mapping/SphereLocator.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>

#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

namespace hepatica {

SphereLocator::SphereLocator(const Matrix3Xr& sphere, const Faces& faces, double orientation)
    : sphere_(sphere), faces_(faces), orientation_(orientation >= 0 ? 1.0 : -1.0) {
  const int n = int(sphere.rows()), nf = int(faces.rows());
  star_ = vertexFaces(faces, n);
  // Face neighbours from sorted undirected edges.
  std::vector<std::pair<std::uint64_t, int>> edges; // key, face * 3 + opposite corner
  edges.reserve(size_t(3) * nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = std::uint32_t(faces(f, (k + 1) % 3)), b = std::uint32_t(faces(f, (k + 2) % 3));
      edges.emplace_back(std::min(a, b) << 32 | std::max(a, b), 3 * f + k);
    }
  std::sort(edges.begin(), edges.end());
  neighbor_.assign(size_t(3) * nf, -1);
  for (size_t i = 0; i + 1 < edges.size(); ++i)
    if (edges[i].first == edges[i + 1].first) {
      neighbor_[size_t(edges[i].second)] = edges[i + 1].second / 3;
      neighbor_[size_t(edges[i + 1].second)] = edges[i].second / 3;
    }
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  for (int v = 0; v < n; ++v) pts->SetPoint(v, sphere(v, 0), sphere(v, 1), sphere(v, 2));
  points_ = vtkSmartPointer<vtkPolyData>::New();
  points_->SetPoints(pts);
  locator_ = vtkSmartPointer<vtkStaticPointLocator>::New();
  locator_->SetDataSet(points_);
  locator_->BuildLocator();
}

SphereLocator::~SphereLocator() = default;

// Signed volumes with p replacing each corner: all >= 0 inside the spherical
// triangle (their sum > 0 excludes the antipodal triangle).
bool SphereLocator::inside(int f, const Eigen::Vector3d& p, Eigen::Vector3d& bary, int& worstEdge) const {
  const Eigen::Vector3d a = sphere_.row(faces_(f, 0)), b = sphere_.row(faces_(f, 1)), c = sphere_.row(faces_(f, 2));
  const Eigen::Vector3d l(orientation_ * p.dot(b.cross(c)), orientation_ * a.dot(p.cross(c)), orientation_ * a.dot(b.cross(p)));
  const double sum = l.sum();
  Eigen::Index w;
  l.minCoeff(&w);
  worstEdge = int(w);
  if (!(sum > 0)) {
    bary.setConstant(1.0 / 3);
    return false;
  }
  bary = l / sum;
  const double tol = -1e-12;
  return bary.minCoeff() >= tol;
}

SphereSample SphereLocator::walk(int face, const Eigen::Vector3d& p) const {
  const int maxSteps = 4 * int(std::sqrt(double(faces_.rows()))) + 100;
  Eigen::Vector3d bary;
  int worst = 0, previous = -1;
  for (int step = 0; step < maxSteps && face >= 0; ++step) {
    if (inside(face, p, bary, worst)) return {face, bary.cwiseMax(0.0) / bary.cwiseMax(0.0).sum(), true};
    int next = neighbor_[size_t(3) * face + worst];
    if (next == previous) { // bouncing between two faces: try the other negative edge
      const Eigen::Vector3d a = sphere_.row(faces_(face, 0)), b = sphere_.row(faces_(face, 1)), c = sphere_.row(faces_(face, 2));
      const double l[3] = {p.dot(b.cross(c)) * orientation_, a.dot(p.cross(c)) * orientation_, a.dot(b.cross(p)) * orientation_};
      for (int k = 0; k < 3; ++k)
        if (k != worst && l[k] < 0) next = neighbor_[size_t(3) * face + k];
    }
    previous = face;
    face = next;
  }
  return scan(p);
}

SphereSample SphereLocator::scan(const Eigen::Vector3d& p) const {
  SphereSample best;
  double bestScore = -std::numeric_limits<double>::infinity();
  for (int f = 0; f < int(faces_.rows()); ++f) {
    Eigen::Vector3d bary;
    int worst;
    const bool in = inside(f, p, bary, worst);
    if (in) return {f, bary.cwiseMax(0.0) / bary.cwiseMax(0.0).sum(), true};
    const Eigen::Vector3d centroid = (sphere_.row(faces_(f, 0)) + sphere_.row(faces_(f, 1)) + sphere_.row(faces_(f, 2))).transpose();
    const double score = centroid.normalized().dot(p);
    if (score > bestScore) {
      bestScore = score;
      best.face = f;
      best.bary = bary.cwiseMax(0.0).sum() > 0 ? Eigen::Vector3d(bary.cwiseMax(0.0) / bary.cwiseMax(0.0).sum())
                                               : Eigen::Vector3d::Constant(1.0 / 3);
    }
  }
  best.exact = false;
  return best;
}

SphereSample SphereLocator::locate(const Eigen::Vector3d& q) const {
  const Eigen::Vector3d p = q.normalized();
  const vtkIdType v = locator_->FindClosestPoint(p.data());
  if (v < 0 || star_.size(int(v)) == 0) return scan(p);
  Eigen::Vector3d bary;
  int worst;
  for (int i = star_.begin(int(v)); i < star_.end(int(v)); ++i)
    if (inside(star_.at(i), p, bary, worst)) return {star_.at(i), bary.cwiseMax(0.0) / bary.cwiseMax(0.0).sum(), true};
  return walk(star_.at(star_.begin(int(v))), p);
}

std::vector<SphereSample> SphereLocator::locateAll(const Matrix3Xr& points) const {
  std::vector<SphereSample> out(size_t(points.rows()));
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < points.rows(); ++i) out[size_t(i)] = locate(points.row(i).transpose());
  return out;
}

} // namespace hepatica
