#include "mapping/MobiusNormalization.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hepatica {

Matrix3Xr mobiusBoost(const Matrix3Xr& S, const Eigen::Vector3d& c) {
  Matrix3Xr out(S.rows(), 3);
  const double k = 1.0 - c.squaredNorm();
  for (Eigen::Index i = 0; i < S.rows(); ++i) {
    const Eigen::Vector3d y = S.row(i).transpose() + c;
    const Eigen::Vector3d m = c + k * y / y.squaredNorm();
    out.row(i) = m.normalized().transpose(); // renormalise against rounding
  }
  return out;
}

namespace {

double cost(const Matrix3Xr& S, const Faces& F, const Eigen::VectorXd& surfaceShare) {
  const Eigen::VectorXd a = faceAreas(S, F);
  const double total = a.sum();
  double sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double ratio = std::max(a[f] / total, 1e-300) / std::max(surfaceShare[f], 1e-300);
    const double l = std::log(ratio);
    sum += surfaceShare[f] * l * l;
  }
  return sum;
}

Eigen::VectorXd shares(const TriMesh& mesh) {
  Eigen::VectorXd a = faceAreas(mesh.V, mesh.F);
  return a / a.sum();
}

// Unconstrained parameter -> point of the open unit ball.
Eigen::Vector3d ballPoint(const Eigen::Vector3d& y) {
  const double n = y.norm();
  return n > 0 ? Eigen::Vector3d(std::tanh(n) * y / n) : Eigen::Vector3d::Zero();
}

} // namespace

double areaDistortionCost(const Matrix3Xr& S, const TriMesh& mesh) { return cost(S, mesh.F, shares(mesh)); }

MobiusNormalizationResult normalizeAreaMobius(Matrix3Xr& sphere, const TriMesh& mesh, int maxEvaluations) {
  const Eigen::VectorXd share = shares(mesh);
  MobiusNormalizationResult r;
  auto eval = [&](const Eigen::Vector3d& y) {
    ++r.evaluations;
    return cost(mobiusBoost(sphere, ballPoint(y)), mesh.F, share);
  };
  // Nelder-Mead on R^3 (4 vertices), standard coefficients.
  std::array<Eigen::Vector3d, 4> x;
  std::array<double, 4> fx;
  x[0].setZero();
  for (int k = 0; k < 3; ++k) x[k + 1] = 0.2 * Eigen::Vector3d::Unit(k);
  for (int k = 0; k < 4; ++k) fx[k] = eval(x[k]);
  r.costBefore = fx[0];
  while (r.evaluations < maxEvaluations) {
    std::array<int, 4> o{0, 1, 2, 3};
    std::sort(o.begin(), o.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    if (std::abs(fx[o[3]] - fx[o[0]]) <= 1e-7 * (std::abs(fx[o[0]]) + 1e-12)) break;
    const Eigen::Vector3d centroid = (x[o[0]] + x[o[1]] + x[o[2]]) / 3.0;
    const int w = o[3];
    const Eigen::Vector3d xr = centroid + (centroid - x[w]);
    const double fr = eval(xr);
    if (fr < fx[o[0]]) {
      const Eigen::Vector3d xe = centroid + 2.0 * (centroid - x[w]);
      const double fe = eval(xe);
      if (fe < fr) x[w] = xe, fx[w] = fe;
      else x[w] = xr, fx[w] = fr;
    } else if (fr < fx[o[2]]) {
      x[w] = xr, fx[w] = fr;
    } else {
      const Eigen::Vector3d xc = centroid + 0.5 * (x[w] - centroid);
      const double fc = eval(xc);
      if (fc < fx[w]) {
        x[w] = xc, fx[w] = fc;
      } else {
        for (int k = 1; k < 4; ++k) {
          x[o[k]] = x[o[0]] + 0.5 * (x[o[k]] - x[o[0]]);
          fx[o[k]] = eval(x[o[k]]);
        }
      }
    }
  }
  const int best = int(std::min_element(fx.begin(), fx.end()) - fx.begin());
  r.costAfter = std::min(fx[best], r.costBefore);
  if (fx[best] < r.costBefore) {
    r.center = ballPoint(x[best]);
    sphere = mobiusBoost(sphere, r.center);
  }
  return r;
}

} // namespace hepatica
