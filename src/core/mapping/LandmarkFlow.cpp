#include "mapping/LandmarkFlow.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "mapping/MappingGeometry.h"

namespace hepatica {

namespace {

// exp_x(v) for a tangent vector v at the unit vector x.
Eigen::Vector3d exponential(const Eigen::Vector3d& x, const Eigen::Vector3d& v) {
  const double a = v.norm();
  return a < 1e-300 ? x : Eigen::Vector3d(std::cos(a) * x + std::sin(a) / a * v);
}

// log_x(y): the tangent vector at x pointing along the geodesic to y, as long as it.
Eigen::Vector3d logarithm(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  const Eigen::Vector3d t = y - x.dot(y) * x;
  const double s = t.norm(), angle = std::atan2(s, x.dot(y));
  return s < 1e-300 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(angle / s * t);
}

// The field of one step: Gaussian bumps of width sigma_j around the
// landmarks, coefficients that make it equal w_i at landmark i.
struct Field {
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> sigma;
  Eigen::MatrixXd coefficients; // k x 3
  double lipschitz = 0.0;       // estimate: sum over bumps of |c_j| / sigma_j * e^(-1/2)

  Eigen::Vector3d at(const Eigen::Vector3d& x) const {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (size_t j = 0; j < centres.size(); ++j) {
      const double d2 = (x - centres[j]).squaredNorm(), s2 = sigma[j] * sigma[j];
      if (d2 > 36.0 * s2) continue; // below e^-18 of the bump
      v += std::exp(-0.5 * d2 / s2) * coefficients.row(Eigen::Index(j)).transpose();
    }
    return v - v.dot(x) * x; // tangent
  }
};

// Widths: `width` (radians on the unit sphere; wide bumps make a smooth
// field, narrow ones squeeze the triangles around a landmark that travels
// many widths into slivers no later step can move without turning them
// over), and at least twice the landmark's longest edge `minWidth`: a bump
// narrower than the triangles moves the landmark but not its neighbours.
// Close landmarks with different steps still make a steep field there; the
// interpolation system is solved exactly.
Field makeField(const std::vector<Eigen::Vector3d>& P, const std::vector<Eigen::Vector3d>& w, const std::vector<double>& minWidth,
                double width) {
  Field f;
  const size_t k = P.size();
  const Eigen::Index m = Eigen::Index(k);
  f.centres = P;
  f.sigma.resize(k);
  for (size_t i = 0; i < k; ++i) f.sigma[i] = std::max(width, minWidth[i]);
  Eigen::MatrixXd K(m, m), W(m, 3);
  for (size_t i = 0; i < k; ++i) {
    W.row(Eigen::Index(i)) = w[i].transpose();
    for (size_t j = 0; j < k; ++j)
      K(Eigen::Index(i), Eigen::Index(j)) = std::exp(-0.5 * (P[i] - P[j]).squaredNorm() / (f.sigma[j] * f.sigma[j]));
  }
  f.coefficients = K.partialPivLu().solve(W);
  // Tangent projection at P_i keeps w_i (tangent there); elsewhere it only shortens v.
  for (size_t j = 0; j < k; ++j) f.lipschitz += f.coefficients.row(Eigen::Index(j)).norm() / f.sigma[j] * std::exp(-0.5);
  return f;
}

// The active landmark a stalled flow is blocked at: the one nearest the
// faces its last rejected step turned over, else (the step was too small
// to try: a steep field) the one whose bump makes the field steepest.
size_t blockingLandmark(const Matrix3Xr& S, const std::vector<int>& landmarks, const std::vector<size_t>& active,
                        const Field& field, const std::vector<int>& turned) {
  size_t best = 0;
  double bestScore = -1.0;
  for (size_t a = 0; a < active.size(); ++a) {
    double score;
    if (!turned.empty()) {
      double nearest = 1e300;
      for (int v : turned) nearest = std::min(nearest, (S.row(v) - S.row(landmarks[active[a]])).norm());
      score = 1.0 / (nearest + 1e-300);
    } else {
      score = field.coefficients.row(Eigen::Index(a)).norm() / field.sigma[a];
    }
    if (score > bestScore) bestScore = score, best = a;
  }
  return best;
}

// The field's largest strain along the mesh's edges: max |V_a - V_b| / |S_a - S_b|
// over the edges (a, b), V the field at the vertices S. The bumps are far
// wider than the edges, so this samples the field's Lipschitz constant
// closely, where the analytic bound (Field::lipschitz) adds up coefficients
// that cancel: 300-500x too large where two landmarks pull apart
// (docs/mapping.md "Session 10").
double edgeStrain(const Matrix3Xr& S, const Matrix3Xr& V, const Faces& F) {
  double worst = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = F(t, c), b = F(t, (c + 1) % 3);
      const double length = (S.row(a) - S.row(b)).norm();
      if (length > 0) worst = std::max(worst, (V.row(a) - V.row(b)).norm() / length);
    }
  return worst;
}

std::vector<int> turnedCorners(const Matrix3Xr& S, const Faces& F, double orientation) {
  std::vector<int> out;
  const Eigen::VectorXd side = sphereOrientation(S, F);
  for (Eigen::Index t = 0; t < side.size(); ++t)
    if (!(side[t] * orientation > 0.0))
      for (int c = 0; c < 3; ++c) out.push_back(F(t, c));
  return out;
}

} // namespace

LandmarkFlowResult flowLandmarks(const Faces& F, double orientation, Matrix3Xr S, const std::vector<int>& landmarks,
                                 const Matrix3Xr& targets, const LandmarkFlowOptions& o, Progress& progress) {
  LandmarkFlowResult r;
  const size_t k = landmarks.size();
  std::vector<size_t> active(k); // the landmarks still pulled to their targets
  for (size_t i = 0; i < k; ++i) active[i] = i;
  auto angleOf = [&](const Matrix3Xr& X, size_t i) {
    const Eigen::Vector3d p = X.row(landmarks[i]).transpose(), t = targets.row(Eigen::Index(i)).transpose().normalized();
    return logarithm(p, t);
  };
  auto remaining = [&](const Matrix3Xr& X, std::vector<Eigen::Vector3d>* P, std::vector<Eigen::Vector3d>* u) {
    double worst = 0.0;
    for (size_t i : active) {
      const Eigen::Vector3d l = angleOf(X, i);
      worst = std::max(worst, l.norm());
      if (P) P->push_back(X.row(landmarks[i]).transpose()), u->push_back(l);
    }
    return worst;
  };
  std::vector<std::vector<int>> ring(k); // the landmarks' neighbours
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      for (size_t i = 0; i < k; ++i)
        if (F(t, c) == landmarks[i]) ring[i].push_back(F(t, (c + 1) % 3)), ring[i].push_back(F(t, (c + 2) % 3));
  auto widths = [&] {
    std::vector<double> w(active.size(), 0.0);
    for (size_t a = 0; a < active.size(); ++a)
      for (int u : ring[active[a]]) w[a] = std::max(w[a], 2.0 * (S.row(u) - S.row(landmarks[active[a]])).norm());
    return w;
  };
  const double start = std::max(remaining(S, nullptr, nullptr), 1e-300);
  double step = 1.0;
  int phaseSteps = 0;
  std::vector<int> turned; // corners of the faces the last rejected step turned over
  // Releases the landmark the flow is blocked at; false: the flow stops.
  auto release = [&](const Field& field) {
    if (!o.releaseBlocked || active.empty()) return false;
    const size_t a = blockingLandmark(S, landmarks, active, field, turned);
    r.released.push_back(int(active[a]));
    active.erase(active.begin() + std::ptrdiff_t(a));
    step = 1.0, phaseSteps = 0, turned.clear();
    return !active.empty();
  };
  while (true) {
    std::vector<Eigen::Vector3d> P, u;
    r.remaining = remaining(S, &P, &u);
    if (r.remaining < 1e-14) break;
    progress.report(std::clamp(1.0 - r.remaining / start, 0.0, 1.0), "moving the landmarks along the sphere");
    const Field unit = makeField(P, u, widths(), o.width); // the field is linear in the step
    Matrix3Xr V; // the unit field at every vertex, when the bound needs it
    if (o.sampledLipschitz) {
      V.resize(S.rows(), 3);
      for (Eigen::Index v = 0; v < S.rows(); ++v) V.row(v) = unit.at(S.row(v).transpose()).transpose();
    }
    const double lipschitz = o.sampledLipschitz ? edgeStrain(S, V, F) : unit.lipschitz;
    const double h = std::min(step, o.maxStrain / std::max(lipschitz, 1e-300));
    if (h < o.minStep || phaseSteps >= o.maxSteps) {
      if (release(unit)) continue;
      break;
    }
    Matrix3Xr next(S.rows(), 3);
    for (Eigen::Index v = 0; v < S.rows(); ++v) {
      const Eigen::Vector3d x = S.row(v).transpose();
      const Eigen::Vector3d w = o.sampledLipschitz ? Eigen::Vector3d(V.row(v).transpose()) : unit.at(x);
      next.row(v) = exponential(x, h * w).normalized().transpose();
    }
    ++r.steps, ++phaseSteps;
    if (countFlipped(next, F, orientation) == 0) {
      S = std::move(next);
      step = std::min(1.0, 2.0 * h);
    } else {
      ++r.rejected;
      step = 0.5 * h;
      if (o.releaseBlocked) turned = turnedCorners(next, F, orientation);
    }
  }
  if (remaining(S, nullptr, nullptr) < 1e-9) { // round-off of the last steps: put the landmarks on their targets
    Matrix3Xr snapped = S;
    for (size_t i : active) snapped.row(landmarks[i]) = targets.row(Eigen::Index(i)).normalized();
    if (countFlipped(snapped, F, orientation) == 0) S = std::move(snapped);
  }
  r.remainingPerLandmark.resize(k);
  for (size_t i = 0; i < k; ++i) r.remainingPerLandmark[i] = angleOf(S, i).norm();
  r.remaining = k > 0 ? *std::max_element(r.remainingPerLandmark.begin(), r.remainingPerLandmark.end()) : 0.0;
  r.reached = r.remaining < 1e-9 && countFlipped(S, F, orientation) == 0;
  r.sphere = std::move(S);
  return r;
}

} // namespace hepatica
