#include "mapping/FeatureSphericalRegistration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "landmarks/LandmarkProposal.h"
#include "mapping/MappingGeometry.h"
#include "mapping/MeshAdjacency.h"
#include "mapping/SphereLocator.h"

namespace hepatica {

namespace {

/// Zero mean, unit standard deviation (a constant channel stays zero).
Eigen::VectorXd standardised(Eigen::VectorXd x) {
  x.array() -= x.mean();
  const double sd = std::sqrt(x.squaredNorm() / double(std::max<Eigen::Index>(1, x.size())));
  if (sd > 0) x /= sd;
  return x;
}

/// Passes of "each row becomes the mean of itself and its neighbours":
/// a Gaussian-like smoothing measured in mesh steps (surface, not sphere, scale).
/// For point rows (Matrix3Xr) and for one value per vertex (Eigen::VectorXd).
template <class Rows>
void smoothRows(Rows& u, const CompressedRows& a, int passes) {
  Rows next(u.rows(), u.cols());
  for (int pass = 0; pass < passes; ++pass) {
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      Eigen::Matrix<double, 1, Rows::ColsAtCompileTime> sum = u.row(i);
      for (int k = a.begin(int(i)); k < a.end(int(i)); ++k) sum += u.row(a.at(k));
      next.row(i) = sum / double(1 + a.size(int(i)));
    }
    u.swap(next);
  }
}

Eigen::VectorXd smoothedValues(Eigen::VectorXd x, const CompressedRows& a, int passes) {
  smoothRows(x, a, passes);
  return x;
}

/// Zeroes the rows of u at the corners of `faces` and `rings` rings around them.
void freezeAround(Matrix3Xr& u, const std::vector<int>& faces, const Faces& F, const CompressedRows& a, int rings) {
  std::vector<int> corners;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) corners.push_back(F(f, k));
  for (int v : ringsFrom(a, corners, rings).order) u.row(v).setZero();
}

/// Mean length of the edges at each vertex.
Eigen::VectorXd localEdgeLength(const Matrix3Xr& P, const CompressedRows& a) {
  Eigen::VectorXd len = Eigen::VectorXd::Zero(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const int begin = a.begin(int(i)), end = a.end(int(i));
    for (int k = begin; k < end; ++k) len[i] += (P.row(a.at(k)) - P.row(i)).norm();
    if (end > begin) len[i] /= double(end - begin);
  }
  return len;
}

/// Removes the radial component of each row of u at the unit rows of P.
void tangential(Matrix3Xr& u, const Matrix3Xr& P) {
  for (Eigen::Index i = 0; i < u.rows(); ++i) u.row(i) -= u.row(i).dot(P.row(i)) * P.row(i);
}

/// Gradient of the piecewise-linear feature on each flat triangle of the sphere.
Matrix3Xr faceGradients(const Matrix3Xr& S, const Faces& F, const Eigen::VectorXd& f) {
  Matrix3Xr g(F.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d A = S.row(F(t, 0)), B = S.row(F(t, 1)), C = S.row(F(t, 2));
    const Eigen::Vector3d n = (B - A).cross(C - A);
    const double n2 = n.squaredNorm();
    if (n2 <= 0) {
      g.row(t).setZero();
      continue;
    }
    // grad phi_a = n x (C - B) / |n|^2, and cyclically; independent of the face's orientation.
    const Eigen::Vector3d grad = (f[F(t, 0)] * n.cross(C - B) + f[F(t, 1)] * n.cross(A - C) + f[F(t, 2)] * n.cross(B - A)) / n2;
    g.row(t) = grad.transpose();
  }
  return g;
}

double meanChordToAnchors(const Matrix3Xr& P, const std::vector<int>& landmarks, const Matrix3Xr& anchors) {
  if (landmarks.empty()) return 0;
  double s = 0;
  for (size_t l = 0; l < landmarks.size(); ++l) s += (P.row(landmarks[l]) - anchors.row(Eigen::Index(l))).norm();
  return s / double(landmarks.size());
}

/// Moves the landmark vertices a share of the way to their anchors, carrying
/// their surroundings along by a Gaussian bump each (soft constraints).
void pullLandmarks(Matrix3Xr& P, const std::vector<int>& landmarks, const Matrix3Xr& anchors, double weight,
                   double radius) {
  if (landmarks.empty() || weight <= 0) return;
  Matrix3Xr shift = Matrix3Xr::Zero(P.rows(), 3);
  const double inv2s2 = 1.0 / (2.0 * radius * radius);
  // A bump reaches 3 radii; the acos is taken only where the dot product
  // says a vertex may be that close (cos(reach), less a rounding slack).
  const double reach = 3 * radius, mayReach = reach < M_PI ? std::cos(reach) - 1e-9 : -2.0;
  for (size_t l = 0; l < landmarks.size(); ++l) {
    const Eigen::RowVector3d at = P.row(landmarks[l]), miss = anchors.row(Eigen::Index(l)) - at;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const double dot = P.row(i).dot(at);
      if (dot <= mayReach) continue;
      const double angle = std::acos(std::clamp(dot, -1.0, 1.0));
      if (angle < reach) shift.row(i) += std::exp(-angle * angle * inv2s2) * miss;
    }
  }
  P += weight * shift;
  normalizeRows(P);
}

/// Where the source's sphere samples the target's feature, and the mismatch.
struct Sampled {
  Eigen::VectorXd residual; // source feature - target feature there
  Matrix3Xr gradient;       // of the target feature, tangential at the source vertex
  double rms = 0;
};

Sampled sample(const Matrix3Xr& P, const SphereLocator& locator, const Faces& targetFaces, const Eigen::VectorXd& ft,
               const Matrix3Xr& gradients, const Eigen::VectorXd& fs) {
  const std::vector<SphereSample> s = locator.locateAll(P);
  Sampled out;
  out.residual.resize(P.rows());
  out.gradient.resize(P.rows(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const SphereSample& x = s[size_t(i)];
    double value = 0;
    for (int k = 0; k < 3; ++k) value += x.bary[k] * ft[targetFaces(x.face, k)];
    out.residual[i] = fs[i] - value;
    out.gradient.row(i) = gradients.row(x.face);
  }
  tangential(out.gradient, P);
  out.rms = std::sqrt(out.residual.squaredNorm() / double(P.rows()));
  return out;
}

} // namespace

Eigen::VectorXd convexHullDepth(const Matrix3Xr& V, int directions) {
  if (V.rows() == 0) return {};
  Eigen::VectorXd depth = Eigen::VectorXd::Constant(V.rows(), std::numeric_limits<double>::infinity());
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < directions; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / directions, r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d d(r * std::cos(golden * k), r * std::sin(golden * k), z);
    const Eigen::VectorXd h = V * d;
    depth = depth.cwiseMin((h.maxCoeff() - h.array()).matrix());
  }
  return depth;
}

ShapeFeatures shapeFeatures(const TriMesh& mesh, const ShapeFeatureOptions& options) {
  if (mesh.F.rows() == 0) throw std::invalid_argument("shape features: the mesh has no faces");
  if (!options.hullDepth && options.concavityRadii.empty())
    throw std::invalid_argument("shape features: no channel chosen (hull depth off and no concavity radius)");
  std::vector<Eigen::VectorXd> raw;
  std::vector<std::string> rawNames;
  if (options.hullDepth) raw.push_back(convexHullDepth(mesh.V)), rawNames.push_back("depth");
  const double diagonal = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  const auto poly = toPolyData(mesh);
  for (double r : options.concavityRadii) {
    if (!(r > 0)) throw std::invalid_argument("shape features: concavity radius must be > 0, got " + std::to_string(r));
    raw.push_back(surfaceConcavity(poly, r * diagonal));
    char name[32];
    std::snprintf(name, sizeof name, "concavity@%g", r);
    rawNames.push_back(name);
  }
  std::vector<int> levels = options.smoothingPasses.empty() ? std::vector<int>{0} : options.smoothingPasses;
  const CompressedRows adjacency = vertexNeighbours(mesh.F, mesh.vertexCount());
  ShapeFeatures out;
  out.values.resize(mesh.V.rows(), Eigen::Index(levels.size() * raw.size()));
  Eigen::Index c = 0;
  for (int passes : levels) {
    if (passes < 0) throw std::invalid_argument("shape features: smoothing passes must be >= 0, got " + std::to_string(passes));
    for (size_t k = 0; k < raw.size(); ++k) {
      out.values.col(c++) = standardised(smoothedValues(raw[k], adjacency, passes));
      out.names.push_back(passes > 0 ? rawNames[k] + "~" + std::to_string(passes) : rawNames[k]);
    }
  }
  return out;
}

FeatureRegistrationResult refineByFeatures(const TriMesh& source, const Matrix3Xr& sourceSphere,
                                           const ShapeFeatures& sourceFeatures, const TriMesh& target,
                                           const Matrix3Xr& targetSphere, const ShapeFeatures& targetFeatures,
                                           const std::vector<int>& landmarks, const Matrix3Xr& anchors,
                                           const FeatureRegistrationOptions& o, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (sourceSphere.rows() != source.V.rows() || targetSphere.rows() != target.V.rows())
    throw std::invalid_argument("feature registration: a sphere and its mesh differ in vertex count");
  if (sourceFeatures.values.rows() != source.V.rows() || targetFeatures.values.rows() != target.V.rows() ||
      sourceFeatures.names != targetFeatures.names)
    throw std::invalid_argument("feature registration: the two livers' features differ in vertices or channels");
  if (anchors.rows() != Eigen::Index(landmarks.size()))
    throw std::invalid_argument("feature registration: " + std::to_string(landmarks.size()) + " landmarks but " +
                                std::to_string(anchors.rows()) + " anchors");
  for (int l : landmarks)
    if (l < 0 || l >= source.vertexCount())
      throw std::invalid_argument("feature registration: landmark vertex " + std::to_string(l) + " out of range");
  const double sign = surfaceOrientationSign(source.V, source.F);
  FeatureRegistrationResult r;
  r.sphere = sourceSphere;
  normalizeRows(r.sphere);
  if (const int folded = countFlipped(r.sphere, source.F, sign); folded > 0)
    throw std::invalid_argument("feature registration: the input map folds " + std::to_string(folded) + " triangles");
  r.landmarkMismatchBefore = meanChordToAnchors(r.sphere, landmarks, anchors);

  const Matrix3Xr initial = r.sphere;
  // The landmarks are held where the input map put them: FLASH has already
  // balanced them against the map's smoothness (with a soft weight they may
  // sit far from contradictory anchors, and pulling them further folds).
  Matrix3Xr held(Eigen::Index(landmarks.size()), 3);
  for (size_t l = 0; l < landmarks.size(); ++l) held.row(Eigen::Index(l)) = initial.row(landmarks[l]);
  const CompressedRows adjacency = vertexNeighbours(source.F, source.vertexCount());
  const SphereLocator locator(targetSphere, target.F, surfaceOrientationSign(target.V, target.F));
  // |u_i| <= 1 / (2 alpha_i) = the step, in local sphere edge lengths: the
  // conformal map shrinks some regions tenfold, where a global step would fold.
  const Eigen::VectorXd step = o.maxStep * localEdgeLength(initial, adjacency);
  const Eigen::VectorXd alpha2 = (4.0 * step.array().square()).inverse().matrix();

  const Eigen::Index channels = sourceFeatures.values.cols();
  for (Eigen::Index c = 0; c < channels; ++c) {
    Progress stageProgress = progress.sub(double(c) / double(channels), double(c + 1) / double(channels));
    const Eigen::VectorXd fs = sourceFeatures.values.col(c), ft = targetFeatures.values.col(c);
    const Matrix3Xr gradients = faceGradients(targetSphere, target.F, ft);
    FeatureStage stage;
    stage.channel = sourceFeatures.names[size_t(c)];
    Matrix3Xr P = r.sphere, best = P;
    Sampled now = sample(P, locator, target.F, ft, gradients, fs);
    double bestRms = stage.residualBefore = now.rms;
    for (int it = 0; it < o.iterationsPerStage; ++it) {
      stageProgress.report(double(it) / o.iterationsPerStage, "shape features: " + stage.channel);
      Matrix3Xr u(P.rows(), 3);
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const double res = now.residual[i];
        u.row(i) = res * now.gradient.row(i) / (now.gradient.row(i).squaredNorm() + alpha2[i] * res * res + 1e-300);
      }
      smoothRows(u, adjacency, o.updateSmoothing);
      tangential(u, P);
      for (Eigen::Index i = 0; i < u.rows(); ++i)
        if (const double len = u.row(i).norm(); len > step[i]) u.row(i) *= step[i] / len;
      // A fold is first answered locally (the update is frozen around the
      // folded triangles: nearly degenerate triangles of the input map would
      // otherwise stall the whole sphere), every third attempt also globally
      // (the step halved).
      bool accepted = false;
      double share = 1.0;
      Matrix3Xr Q;
      for (int attempt = 0; attempt < 3 * (o.maxHalvings + 1) && !accepted; ++attempt) {
        if (attempt > 0 && attempt % 3 == 0) share *= 0.5;
        Q = P + share * u;
        normalizeRows(Q);
        Matrix3Xr field = Q - initial;
        smoothRows(field, adjacency, o.fieldSmoothing);
        Q = initial + field;
        normalizeRows(Q);
        pullLandmarks(Q, landmarks, held, o.landmarkWeight, o.landmarkRadius);
        const Eigen::VectorXd orientation = sphereOrientation(Q, source.F);
        std::vector<int> folded;
        for (Eigen::Index f = 0; f < source.F.rows(); ++f)
          if (orientation[f] * sign <= 0) folded.push_back(int(f));
        accepted = folded.empty();
        if (!accepted) freezeAround(u, folded, source.F, adjacency, 2);
      }
      ++stage.iterations;
      if (!accepted) {
        ++stage.rejectedSteps;
        break; // every shorter step folds too: this stage has gone as far as it can
      }
      P = Q;
      now = sample(P, locator, target.F, ft, gradients, fs);
      if (now.rms < bestRms) bestRms = now.rms, best = P;
    }
    stage.residualAfter = bestRms;
    r.sphere = best;
    r.stages.push_back(stage);
  }
  r.landmarkMismatchAfter = meanChordToAnchors(r.sphere, landmarks, anchors);
  double sum = 0;
  for (Eigen::Index i = 0; i < initial.rows(); ++i) {
    const double a = std::acos(std::clamp(initial.row(i).dot(r.sphere.row(i)), -1.0, 1.0));
    sum += a, r.maxDisplacement = std::max(r.maxDisplacement, a);
  }
  r.meanDisplacement = sum / double(initial.rows());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

} // namespace hepatica
