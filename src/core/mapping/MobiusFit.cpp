#include "mapping/MobiusFit.h"

#include <cmath>
#include <limits>

namespace hepatica {

Eigen::Vector3d MobiusTransform::sphere(Complex z) const {
  // Homogeneous coordinates (p : q) = (a z + b : c z + d); the sphere point is
  // (2 p conj(q), |p|^2 - |q|^2) / (|p|^2 + |q|^2), finite everywhere.
  Complex p = a * z + b, q = c * z + d;
  if (!std::isfinite(std::abs(z))) p = a, q = c;
  const double n = std::norm(p) + std::norm(q);
  if (!(n > 0)) return Eigen::Vector3d::UnitZ();
  const Complex x = 2.0 * p * std::conj(q);
  return Eigen::Vector3d(x.real() / n, x.imag() / n, (std::norm(p) - std::norm(q)) / n);
}

Matrix3Xr MobiusTransform::sphere(const Eigen::VectorXcd& z) const {
  Matrix3Xr S(z.size(), 3);
  for (Eigen::Index i = 0; i < z.size(); ++i) S.row(i) = sphere(z[i]).transpose();
  return S;
}

std::pair<double, double> MobiusTransform::scaleRange(const Eigen::VectorXcd& z) const {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  const Complex det = a * d - b * c;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    // Spherical metric scale |w'| (1 + |z|^2) / (1 + |w|^2), written homogeneously.
    const Complex p = a * z[i] + b, q = c * z[i] + d;
    const double s = std::abs(det) * (1.0 + std::norm(z[i])) / (std::norm(p) + std::norm(q));
    if (std::isfinite(s)) lo = std::min(lo, s), hi = std::max(hi, s);
  }
  return {lo, hi};
}

MobiusTransform fitSimilarity(const Eigen::VectorXcd& z, const Eigen::VectorXcd& w) {
  Eigen::Matrix2cd N = Eigen::Matrix2cd::Zero();
  Eigen::Vector2cd r = Eigen::Vector2cd::Zero();
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (!std::isfinite(std::abs(z[i])) || !std::isfinite(std::abs(w[i]))) continue;
    // Weight by the spherical metric so that far-out points do not dominate.
    const double g = 1.0 / std::pow(1.0 + std::norm(z[i]), 2);
    N(0, 0) += g * std::norm(z[i]);
    N(0, 1) += g * std::conj(z[i]);
    N(1, 0) += g * z[i];
    N(1, 1) += g;
    r[0] += g * std::conj(z[i]) * w[i];
    r[1] += g * w[i];
  }
  const Eigen::Vector2cd x = N.fullPivLu().solve(r);
  MobiusTransform m;
  if (std::isfinite(std::abs(x[0])) && std::isfinite(std::abs(x[1])) && std::abs(x[0]) > 0) m.a = x[0], m.b = x[1];
  return m;
}

double mobiusCost(const MobiusTransform& m, const Eigen::VectorXcd& z, const Matrix3Xr& targets) {
  double c = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) c += (m.sphere(z[i]) - targets.row(i).transpose()).squaredNorm();
  return c;
}

namespace {

using Params = Eigen::Matrix<double, 8, 1>;

MobiusTransform fromParams(const Params& p) {
  MobiusTransform m;
  m.a = {p[0], p[1]}, m.b = {p[2], p[3]}, m.c = {p[4], p[5]}, m.d = {p[6], p[7]};
  return m;
}

Params toParams(const MobiusTransform& m) {
  Params p;
  p << m.a.real(), m.a.imag(), m.b.real(), m.b.imag(), m.c.real(), m.c.imag(), m.d.real(), m.d.imag();
  return p / p.norm(); // the transform is defined up to scale
}

Eigen::VectorXd residuals(const Params& p, const Eigen::VectorXcd& z, const Matrix3Xr& t) {
  const MobiusTransform m = fromParams(p);
  Eigen::VectorXd r(3 * z.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) r.segment<3>(3 * i) = m.sphere(z[i]) - t.row(i).transpose();
  return r;
}

} // namespace

MobiusTransform fitMobius(const Eigen::VectorXcd& z, const Matrix3Xr& t, const MobiusTransform& start, int maxIterations) {
  Params p = toParams(start);
  Eigen::VectorXd r = residuals(p, z, t);
  double cost = r.squaredNorm(), lambda = 1e-3;
  for (int it = 0; it < maxIterations && cost > 1e-28; ++it) {
    Eigen::MatrixXd J(r.size(), 8);
    for (int k = 0; k < 8; ++k) {
      Params q = p;
      const double h = 1e-7;
      q[k] += h;
      J.col(k) = (residuals(q, z, t) - r) / h;
    }
    const Eigen::Matrix<double, 8, 8> H = J.transpose() * J;
    const Params g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, 8, 8> A = H;
      A.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
      const Params step = A.ldlt().solve(-g);
      Params q = p + step;
      q /= q.norm();
      const Eigen::VectorXd rq = residuals(q, z, t);
      if (rq.squaredNorm() < cost) {
        improved = true;
        const double gain = cost - rq.squaredNorm();
        p = q, r = rq, cost = rq.squaredNorm();
        lambda = std::max(lambda / 3.0, 1e-12);
        if (gain < 1e-12 * (cost + 1e-20)) it = maxIterations;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  return fromParams(p);
}

} // namespace hepatica
