#include "mapping/MapQuality.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mapping/MappingGeometry.h"

namespace hepatica {

Eigen::VectorXd cornerAngles(const Matrix3Xr& V, const Faces& F) {
  Eigen::VectorXd a(3 * F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = V.row(F(f, k)), q = V.row(F(f, (k + 1) % 3)), r = V.row(F(f, (k + 2) % 3));
      const Eigen::Vector3d u = q - p, w = r - p;
      // atan2 of |cross| and dot stays accurate for angles near 0 and pi.
      a[3 * f + k] = std::atan2(u.cross(w).norm(), u.dot(w));
    }
  return a;
}

MapQuality evaluateMap(const TriMesh& mesh, const Matrix3Xr& sphere, const MapQualityOptions& options) {
  if (sphere.rows() != mesh.V.rows()) throw std::invalid_argument("sphere and mesh have different vertex counts");
  MapQuality q;
  const double toDeg = 180.0 / M_PI;
  q.angleDifference = (cornerAngles(sphere, mesh.F) - cornerAngles(mesh.V, mesh.F)) * toDeg;
  const Eigen::ArrayXd absDiff = q.angleDifference.array().abs();
  const Eigen::Index n = absDiff.size();
  q.angleDistortionMean = n ? absDiff.mean() : 0.0;
  q.angleDistortionSd = n > 1 ? std::sqrt((absDiff - q.angleDistortionMean).square().sum() / double(n - 1)) : 0.0;
  q.angleDistortionMax = n ? absDiff.maxCoeff() : 0.0;
  const int bins = std::max(options.histogramBins, 1);
  const double lo = -options.histogramRange, width = 2.0 * options.histogramRange / bins;
  for (int b = 0; b <= bins; ++b) q.histogramEdges.push_back(lo + b * width);
  q.histogramCounts.assign(size_t(bins), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int b = std::clamp(int(std::floor((q.angleDifference[i] - lo) / width)), 0, bins - 1);
    ++q.histogramCounts[size_t(b)];
  }
  const Eigen::VectorXd as = faceAreas(sphere, mesh.F), am = faceAreas(mesh.V, mesh.F);
  const double ts = as.sum(), tm = am.sum();
  q.areaLogRatio.resize(mesh.F.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    q.areaLogRatio[f] = std::log(std::max(as[f] / ts, 1e-300) / std::max(am[f] / tm, 1e-300));
  q.areaDistortionMean = mesh.F.rows() ? q.areaLogRatio.array().abs().mean() : 0.0;
  q.flippedTriangles = countFlipped(sphere, mesh.F, surfaceOrientationSign(mesh.V, mesh.F));
  return q;
}

LandmarkMismatch landmarkMismatch(const Matrix3Xr& sphere, const Faces& F, const std::vector<int>& landmarks,
                                  const Matrix3Xr& targets) {
  if (Eigen::Index(landmarks.size()) != targets.rows()) throw std::invalid_argument("one target per landmark expected");
  LandmarkMismatch m;
  for (size_t i = 0; i < landmarks.size(); ++i) {
    const double d = (sphere.row(landmarks[i]) - targets.row(Eigen::Index(i))).norm();
    m.mean += d;
    m.max = std::max(m.max, d);
  }
  if (!landmarks.empty()) m.mean /= double(landmarks.size());
  m.meanEdgeLength = meanEdgeLength(sphere, F);
  return m;
}

} // namespace hepatica
