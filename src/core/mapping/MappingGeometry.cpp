#include "mapping/MappingGeometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hepatica {

namespace {

// Element entries from the three opposite-edge vectors (any dimension):
// (e_i . e_j) / (4 area), stored in ElementMatrices order.
template <class Vec> void stiffnessRow(const Vec e[3], double area, ElementMatrices& out, Eigen::Index f) {
  const double s = 1.0 / (4.0 * area);
  out(f, 0) = s * e[0].dot(e[0]);
  out(f, 1) = s * e[1].dot(e[1]);
  out(f, 2) = s * e[2].dot(e[2]);
  out(f, 3) = s * e[1].dot(e[0]);
  out(f, 4) = s * e[2].dot(e[1]);
  out(f, 5) = s * e[2].dot(e[0]);
}

// Floor for areas so that needle triangles give huge but finite weights.
double areaFloor(double area, double edgeScale2) { return std::max(area, 1e-12 * edgeScale2); }

double cross2(Complex a, Complex b) { return a.real() * b.imag() - a.imag() * b.real(); }

} // namespace

ElementMatrices cotangentElements(const Matrix3Xr& V, const Faces& F) {
  ElementMatrices out(F.rows(), 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const Eigen::Vector3d e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const double area = 0.5 * e[2].cross(-e[1]).norm();
    stiffnessRow(e, areaFloor(area, e[0].squaredNorm() + e[1].squaredNorm()), out, f);
  }
  return out;
}

ElementMatrices cotangentElements(const Eigen::VectorXcd& z, const Faces& F) {
  ElementMatrices out(F.rows(), 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Complex p[3] = {z[F(f, 0)], z[F(f, 1)], z[F(f, 2)]};
    const Complex c[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const Eigen::Vector2d e[3] = {{c[0].real(), c[0].imag()}, {c[1].real(), c[1].imag()}, {c[2].real(), c[2].imag()}};
    const double area = 0.5 * std::abs(cross2(c[2], -c[1]));
    stiffnessRow(e, areaFloor(area, std::norm(c[0]) + std::norm(c[1])), out, f);
  }
  return out;
}

ElementMatrices beltramiElements(const Eigen::VectorXcd& domain, const Faces& F, const Eigen::VectorXcd& mu,
                                 double muBound) {
  ElementMatrices out(F.rows(), 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Complex m = mu[f];
    if (!std::isfinite(m.real()) || !std::isfinite(m.imag())) m = 0.0;
    if (std::abs(m) > muBound) m *= muBound / std::abs(m);
    const double r = m.real(), t = m.imag(), d = 1.0 - std::norm(m);
    // Coefficient matrix A of div(A grad u) = 0 for a map with dilatation mu.
    const double a = (1.0 - 2.0 * r + std::norm(m)) / d, b = -2.0 * t / d, g = (1.0 + 2.0 * r + std::norm(m)) / d;
    const Complex p[3] = {domain[F(f, 0)], domain[F(f, 1)], domain[F(f, 2)]};
    Eigen::Vector2d u[3]; // opposite edges rotated by 90 degrees (area-scaled gradients)
    for (int k = 0; k < 3; ++k) {
      const Complex e = p[(k + 2) % 3] - p[(k + 1) % 3];
      u[k] = {-e.imag(), e.real()};
    }
    const double area = areaFloor(0.5 * std::abs(cross2(p[1] - p[0], p[2] - p[0])), std::norm(p[1] - p[0]) + std::norm(p[2] - p[0]));
    auto q = [&](const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
      return (a * x[0] * y[0] + b * (x[0] * y[1] + x[1] * y[0]) + g * x[1] * y[1]) / (4.0 * area);
    };
    out(f, 0) = q(u[0], u[0]);
    out(f, 1) = q(u[1], u[1]);
    out(f, 2) = q(u[2], u[2]);
    out(f, 3) = q(u[1], u[0]);
    out(f, 4) = q(u[2], u[1]);
    out(f, 5) = q(u[2], u[0]);
  }
  return out;
}

namespace {
// d/dx and d/dy of the linear interpolant on a planar triangle, as weights of
// the three corner values: grad phi_k = rot90(opposite edge) / (2 signed area).
struct PlanarGradient {
  double dx[3], dy[3];
  bool ok;
};

PlanarGradient planarGradient(const Complex p[3]) {
  PlanarGradient g{};
  const double area2 = cross2(p[1] - p[0], p[2] - p[0]);
  g.ok = std::abs(area2) > 0.0 && std::isfinite(area2);
  for (int k = 0; k < 3; ++k) {
    const Complex e = p[(k + 2) % 3] - p[(k + 1) % 3];
    g.dx[k] = g.ok ? -e.imag() / area2 : 0.0;
    g.dy[k] = g.ok ? e.real() / area2 : 0.0;
  }
  return g;
}
} // namespace

Eigen::VectorXcd beltramiCoefficient(const Eigen::VectorXcd& domain, const Faces& F, const Matrix3Xr& surface) {
  Eigen::VectorXcd mu(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Complex p[3] = {domain[F(f, 0)], domain[F(f, 1)], domain[F(f, 2)]};
    const PlanarGradient g = planarGradient(p);
    Eigen::Vector3d fx = Eigen::Vector3d::Zero(), fy = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      fx += g.dx[k] * surface.row(F(f, k)).transpose();
      fy += g.dy[k] * surface.row(F(f, k)).transpose();
    }
    const double E = fx.squaredNorm(), G = fy.squaredNorm(), Fm = fx.dot(fy);
    const double denom = E + G + 2.0 * std::sqrt(std::max(E * G - Fm * Fm, 0.0));
    mu[f] = g.ok && denom > 0.0 ? Complex(E - G, 2.0 * Fm) / denom : Complex(0.0);
  }
  return mu;
}

Eigen::VectorXcd beltramiCoefficient(const Eigen::VectorXcd& domain, const Faces& F, const Eigen::VectorXcd& map) {
  Eigen::VectorXcd mu(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Complex p[3] = {domain[F(f, 0)], domain[F(f, 1)], domain[F(f, 2)]};
    const PlanarGradient g = planarGradient(p);
    Complex fx = 0.0, fy = 0.0;
    for (int k = 0; k < 3; ++k) {
      fx += g.dx[k] * map[F(f, k)];
      fy += g.dy[k] * map[F(f, k)];
    }
    const Complex fz = 0.5 * (fx - Complex(0, 1) * fy), fzbar = 0.5 * (fx + Complex(0, 1) * fy);
    // A collapsed image triangle counts as folded (|mu| = inf > 1).
    mu[f] = std::abs(fz) > 0.0 ? fzbar / fz : Complex(std::numeric_limits<double>::infinity(), 0.0);
    if (!g.ok) mu[f] = 0.0;
  }
  return mu;
}

Eigen::VectorXcd projectFromNorth(const Matrix3Xr& S) {
  Eigen::VectorXcd z(S.rows());
  for (Eigen::Index i = 0; i < S.rows(); ++i) z[i] = Complex(S(i, 0), S(i, 1)) / (1.0 - S(i, 2));
  return z;
}

Matrix3Xr sphereFromNorthPlane(const Eigen::VectorXcd& z) {
  Matrix3Xr S(z.size(), 3);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double r2 = std::norm(z[i]);
    if (!std::isfinite(r2)) {
      S.row(i) << 0, 0, 1;
      continue;
    }
    S.row(i) << 2 * z[i].real() / (1 + r2), 2 * z[i].imag() / (1 + r2), (r2 - 1) / (1 + r2);
  }
  return S;
}

Eigen::VectorXcd projectFromSouth(const Matrix3Xr& S) {
  Eigen::VectorXcd z(S.rows());
  for (Eigen::Index i = 0; i < S.rows(); ++i) z[i] = Complex(S(i, 0), S(i, 1)) / (1.0 + S(i, 2));
  return z;
}

Matrix3Xr sphereFromSouthPlane(const Eigen::VectorXcd& z) {
  Matrix3Xr S = sphereFromNorthPlane(z);
  S.col(2) = -S.col(2);
  return S;
}

Eigen::VectorXcd faceToVertex(const Faces& F, int n, const Eigen::VectorXcd& faceValues) {
  Eigen::VectorXcd sum = Eigen::VectorXcd::Zero(n);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      sum[F(f, k)] += faceValues[f];
      count[F(f, k)] += 1.0;
    }
  for (int v = 0; v < n; ++v)
    if (count[v] > 0) sum[v] /= count[v];
  return sum;
}

Eigen::VectorXcd vertexToFace(const Faces& F, const Eigen::VectorXcd& vertexValues) {
  Eigen::VectorXcd out(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out[f] = (vertexValues[F(f, 0)] + vertexValues[F(f, 1)] + vertexValues[F(f, 2)]) / 3.0;
  return out;
}

Eigen::VectorXd sphereOrientation(const Matrix3Xr& S, const Faces& F) {
  Eigen::VectorXd o(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = S.row(F(f, 0)), b = S.row(F(f, 1)), c = S.row(F(f, 2));
    // det(a, b, c) = a . (b x c); for small triangles use the edge form, which
    // does not lose the tiny value to cancellation.
    o[f] = (b - a).cross(c - a).dot(a + b + c);
  }
  return o;
}

int countFlipped(const Matrix3Xr& S, const Faces& F, double sign) {
  const Eigen::VectorXd o = sphereOrientation(S, F);
  int n = 0;
  for (Eigen::Index f = 0; f < o.size(); ++f)
    if (!(o[f] * sign > 0.0)) ++n; // NaN counts as flipped
  return n;
}

double surfaceOrientationSign(const Matrix3Xr& V, const Faces& F) {
  // Relative to the centroid, so that a translated mesh gives the same answer.
  const Eigen::RowVector3d c = V.colwise().mean();
  Matrix3Xr W = V.rowwise() - c;
  return signedVolume(W, F) >= 0.0 ? 1.0 : -1.0;
}

void normalizeRows(Matrix3Xr& S) {
  for (Eigen::Index i = 0; i < S.rows(); ++i) {
    const double n = S.row(i).norm();
    if (n > 0) S.row(i) /= n;
  }
}

} // namespace hepatica
