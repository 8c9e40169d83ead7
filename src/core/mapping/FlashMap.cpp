#include "mapping/FlashMap.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

#include <Eigen/Geometry>

#include "mapping/LinearBeltramiSolver.h"
#include "mapping/MappingGeometry.h"
#include "mapping/MobiusFit.h"
#include "mapping/SphericalConformalMap.h"

namespace hepatica {

namespace {

using Clock = std::chrono::steady_clock;

void validate(const TriMesh& source, const Matrix3Xr& sphere, const std::vector<int>& lm, const Matrix3Xr& targets) {
  if (sphere.rows() != source.V.rows()) throw std::invalid_argument("source sphere and source mesh differ in vertex count");
  if (lm.size() < 3) throw std::invalid_argument("FLASH needs at least 3 landmarks, got " + std::to_string(lm.size()));
  if (Eigen::Index(lm.size()) != targets.rows())
    throw std::invalid_argument("mismatched landmark sets: " + std::to_string(lm.size()) + " source landmarks, " +
                                std::to_string(targets.rows()) + " targets");
  std::set<int> seen;
  for (int v : lm) {
    if (v < 0 || v >= source.vertexCount()) throw std::invalid_argument("landmark vertex " + std::to_string(v) + " is not on the mesh");
    if (!seen.insert(v).second)
      throw std::invalid_argument("two landmarks snap to the same vertex " + std::to_string(v) +
                                  "; they are closer than the mesh resolution");
  }
  if (!targets.allFinite()) throw std::invalid_argument("non-finite landmark targets");
}

// The direction farthest (in the worst case) from all given unit vectors,
// among the negated mean and a set of fixed candidates.
Eigen::Vector3d farthestDirection(const Matrix3Xr& points) {
  std::vector<Eigen::Vector3d> candidates;
  const Eigen::Vector3d mean = points.colwise().sum().transpose();
  if (mean.norm() > 1e-9) candidates.push_back(-mean.normalized());
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c)
        if (a || b || c) candidates.push_back(Eigen::Vector3d(a, b, c).normalized());
  Eigen::Vector3d best = candidates.front();
  double bestScore = -2.0;
  for (const auto& d : candidates) {
    const double score = -(points * d).maxCoeff(); // larger = farther from the nearest point
    if (score > bestScore) bestScore = score, best = d;
  }
  return best;
}

// Rows times R^T: the rotation taking `north` to (0, 0, 1).
Eigen::Matrix3d rotationToNorth(const Eigen::Vector3d& north) {
  return Eigen::Quaterniond::FromTwoVectors(north, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Matrix3Xr rotated(const Matrix3Xr& S, const Eigen::Matrix3d& R) { return S * R.transpose(); }

// The face whose spherical triangle contains the north pole.
int northFace(const Matrix3Xr& S, const Faces& F, double orientation) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  int best = 0;
  double bestZ = -2.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = S.row(F(f, 0)), b = S.row(F(f, 1)), c = S.row(F(f, 2));
    const double meanZ = (a.z() + b.z() + c.z()) / 3.0;
    if (meanZ <= 0) continue;
    if (orientation * a.cross(b).dot(n) >= 0 && orientation * b.cross(c).dot(n) >= 0 && orientation * c.cross(a).dot(n) >= 0)
      return int(f);
    if (meanZ > bestZ) bestZ = meanZ, best = int(f);
  }
  return best;
}

// Direction of the centre of the face's circumcircle on the sphere. With the
// pole there, the face's corners project onto one circle about the origin and
// hardly any neighbour falls outside their straight-edged planar triangle.
Eigen::Vector3d circumcenterDirection(const Matrix3Xr& S, const Faces& F, int f) {
  const Eigen::Vector3d a = S.row(F(f, 0)), b = S.row(F(f, 1)), c = S.row(F(f, 2));
  Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.dot(a + b + c) < 0) n = -n;
  return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d((a + b + c).normalized());
}

// The north triangle's corners, plus every vertex outside their planar
// triangle (stereographic projection bends the triangle's edges, so a few
// neighbours can stick out; pinning them keeps the planar domain valid).
std::vector<int> pinnedVertices(const Eigen::VectorXcd& z, const Faces& F, int north) {
  std::vector<int> pinned{F(north, 0), F(north, 1), F(north, 2)};
  const Complex a = z[pinned[0]], b = z[pinned[1]], c = z[pinned[2]];
  auto side = [](Complex p, Complex q, Complex x) { return (q - p).real() * (x - p).imag() - (q - p).imag() * (x - p).real(); };
  const double s = side(a, b, c) >= 0 ? 1.0 : -1.0;
  for (Eigen::Index v = 0; v < z.size(); ++v) {
    if (v == pinned[0] || v == pinned[1] || v == pinned[2]) continue;
    if (s * side(a, b, z[v]) < 0 || s * side(b, c, z[v]) < 0 || s * side(c, a, z[v]) < 0) pinned.push_back(int(v));
  }
  return pinned;
}

// The circumcentre direction when it lies inside the face, else the centroid's.
Eigen::Vector3d poleDirection(const Matrix3Xr& S, const Faces& F, int f, double orientation) {
  const Eigen::Vector3d c = circumcenterDirection(S, F, f);
  const Eigen::Vector3d a = S.row(F(f, 0)), b = S.row(F(f, 1)), d = S.row(F(f, 2));
  const bool inside = orientation * a.cross(b).dot(c) > 0 && orientation * b.cross(d).dot(c) > 0 && orientation * d.cross(a).dot(c) > 0;
  return inside ? c : Eigen::Vector3d((a + b + d).normalized());
}

// The source sphere moved by the Möbius (or similarity) transform that best
// aligns its landmarks with the targets; a Möbius that would squeeze part of
// the sphere by more than `maxScale` is refused in favour of the similarity.
Matrix3Xr alignLandmarks(const Matrix3Xr& S, const std::vector<int>& lm, const Matrix3Xr& targets, const FlashOptions& o,
                         std::vector<std::string>& notes) {
  const Eigen::VectorXcd z = projectFromNorth(S);
  const Eigen::VectorXcd zl = gather(z, lm);
  const MobiusTransform similarity = fitSimilarity(zl, projectFromNorth(targets));
  if (!o.mobiusAlignment) return similarity.sphere(z);
  const MobiusTransform mobius = fitMobius(zl, targets, similarity);
  const auto [lo, hi] = mobius.scaleRange(z);
  const double maxScale = 20.0;
  if (!(hi / lo < maxScale) || !(mobiusCost(mobius, zl, targets) < mobiusCost(similarity, zl, targets))) {
    notes.push_back("Möbius alignment refused (local scale range " + std::to_string(hi / lo) + "); similarity used");
    return similarity.sphere(z);
  }
  return mobius.sphere(z);
}

Faces withoutFace(const Faces& F, int face) {
  Faces out(F.rows() - 1, 3);
  out.topRows(face) = F.topRows(face);
  out.bottomRows(F.rows() - face - 1) = F.bottomRows(F.rows() - face - 1);
  return out;
}

int countOverlaps(const Eigen::VectorXcd& mu) {
  int n = 0;
  for (Eigen::Index i = 0; i < mu.size(); ++i)
    if (!(std::abs(mu[i]) < 1.0)) ++n;
  return n;
}

void clip(Eigen::VectorXcd& mu, double bound) {
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    if (!std::isfinite(std::abs(mu[i]))) mu[i] = 0.0;
    const double a = std::abs(mu[i]);
    if (a > bound) mu[i] *= bound / a;
  }
}

Eigen::VectorXcd gather(const Eigen::VectorXcd& z, const std::vector<int>& ids) {
  Eigen::VectorXcd out(Eigen::Index(ids.size()));
  for (size_t i = 0; i < ids.size(); ++i) out[Eigen::Index(i)] = z[ids[i]];
  return out;
}

// The state of steps 3 to 5 in the stereographic plane.
struct PlaneProblem {
  Eigen::VectorXcd domain;      // the aligned conformal map, projected
  Faces faces;                  // without the north triangle
  std::vector<int> boundary;    // pinned: the north triangle (and any vertex outside it)
  std::vector<int> landmarks;   // not pinned
  Eigen::VectorXcd lmTargets;   // in the plane
};

Eigen::VectorXcd harmonicWithLandmarks(const PlaneProblem& p, double gamma, SparseBackend backend) {
  const int n = int(p.domain.size());
  ConstrainedSystem system(n, p.faces, p.boundary, backend);
  ElementMatrices k = cotangentElements(p.domain, p.faces) / 4.0;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
  for (size_t i = 0; i < p.landmarks.size(); ++i) {
    diagonal[p.landmarks[i]] += gamma;
    rhs.row(p.landmarks[i]) << gamma * p.lmTargets[Eigen::Index(i)].real(), gamma * p.lmTargets[Eigen::Index(i)].imag();
  }
  if (!system.factorize(k, diagonal)) throw std::runtime_error("FLASH: the landmark-constrained harmonic system is singular");
  Eigen::MatrixXd values(Eigen::Index(system.constrained().size()), 2);
  for (size_t i = 0; i < system.constrained().size(); ++i) {
    const Complex z = p.domain[system.constrained()[i]];
    values.row(Eigen::Index(i)) << z.real(), z.imag();
  }
  const Eigen::MatrixXd x = system.solve(values, rhs);
  Eigen::VectorXcd z(n);
  for (int v = 0; v < n; ++v) z[v] = Complex(x(v, 0), x(v, 1));
  return z;
}

// Smooths a face coefficient: to vertices, (I + (alpha I + beta K / 8) / tau) s = v, back to faces.
class MuSmoother {
public:
  MuSmoother(const PlaneProblem& p, SparseBackend backend)
      : p_(p), system_(int(p.domain.size()), p.faces, {}, backend), k_(cotangentElements(p.domain, p.faces)) {}
  Eigen::VectorXcd smooth(const Eigen::VectorXcd& mu, double tau) {
    const int n = int(p_.domain.size());
    const double alpha = 1.0, beta = 1.0;
    if (!system_.factorize(k_ * (beta / (8.0 * tau)), Eigen::VectorXd::Constant(n, 1.0 + alpha / tau))) return mu;
    const Eigen::VectorXcd v = faceToVertex(p_.faces, n, mu);
    Eigen::MatrixXd rhs(n, 2);
    rhs.col(0) = v.real();
    rhs.col(1) = v.imag();
    const Eigen::MatrixXd s = system_.solve(Eigen::MatrixXd(0, 2), rhs);
    Eigen::VectorXcd sv(n);
    for (int i = 0; i < n; ++i) sv[i] = Complex(s(i, 0), s(i, 1));
    return vertexToFace(p_.faces, sv);
  }

private:
  const PlaneProblem& p_;
  ConstrainedSystem system_;
  ElementMatrices k_;
};

struct LoopOutcome {
  Eigen::VectorXcd map;
  int initialOverlaps = 0, iterations = 0, overlaps = 0;
  bool exact = false;
};

LoopOutcome bijectivityLoop(const PlaneProblem& p, Eigen::VectorXcd map, const FlashOptions& o, Progress& progress) {
  LoopOutcome out;
  std::vector<int> hardIds = p.boundary;
  hardIds.insert(hardIds.end(), p.landmarks.begin(), p.landmarks.end());
  const Eigen::VectorXcd bdyTargets = gather(p.domain, p.boundary);
  Eigen::VectorXcd hardTargets(bdyTargets.size() + p.lmTargets.size());
  hardTargets << bdyTargets, p.lmTargets;
  LinearBeltramiSolver hard(p.domain, p.faces, hardIds, o.backend), soft(p.domain, p.faces, p.boundary, o.backend);
  MuSmoother smoother(p, o.backend);
  Eigen::VectorXcd mu = beltramiCoefficient(p.domain, p.faces, map);
  out.initialOverlaps = out.overlaps = countOverlaps(mu);
  double tau = 0.01;
  const double blend = std::exp(-std::sqrt(o.gamma) / 4.0); // 1 at gamma = 0, 0 as gamma grows
  // Exact landmarks from a coefficient, if that folds nothing.
  auto tryExact = [&](Eigen::VectorXcd m) {
    if (!o.exactLandmarks) return false;
    clip(m, o.muBound);
    const Eigen::VectorXcd z = hard.map(m, hardTargets);
    if (z.size() == 0 || countOverlaps(beltramiCoefficient(p.domain, p.faces, z)) > 0) return false;
    out.map = z;
    out.exact = true;
    out.overlaps = 0;
    return true;
  };
  while (out.overlaps > 0 && out.iterations < o.maxIterations) {
    progress.report(0.4 + 0.4 * out.iterations / o.maxIterations, "restoring bijectivity");
    tau += 0.5;
    Eigen::VectorXcd smoothMu = smoother.smooth(mu, tau);
    clip(smoothMu, o.muBound);
    const Eigen::VectorXcd exactMap = hard.map(smoothMu, hardTargets);
    ++out.iterations;
    if (exactMap.size() == 0) break;
    const Eigen::VectorXcd exactMu = beltramiCoefficient(p.domain, p.faces, exactMap);
    if (o.exactLandmarks && countOverlaps(exactMu) == 0) {
      out.map = exactMap, out.exact = true, out.overlaps = 0;
      return out;
    }
    Eigen::VectorXcd combined = exactMu + blend * (smoothMu - exactMu);
    clip(combined, o.muBound);
    const Eigen::VectorXcd next = soft.map(combined, bdyTargets);
    if (next.size() == 0) break;
    map = next;
    mu = beltramiCoefficient(p.domain, p.faces, map);
    out.overlaps = countOverlaps(mu);
  }
  out.map = map;
  if (out.overlaps == 0) tryExact(mu);
  return out;
}

// Step 6: conformal to the surface north of the highest landmark (landmarks
// and everything south of them stay).
bool northPoleFix(const TriMesh& mesh, Matrix3Xr& S, const std::vector<int>& landmarks, double orientation,
                  SparseBackend backend) {
  double top = -1.0;
  for (int v : landmarks) top = std::max(top, S(v, 2));
  std::vector<int> fixed;
  for (Eigen::Index v = 0; v < S.rows(); ++v)
    if (S(v, 2) <= top) fixed.push_back(int(v));
  if (fixed.size() < 3 || fixed.size() == size_t(S.rows())) return false;
  Matrix3Xr fixedSphere = fixNorthDistortion(mesh, S, fixed, backend);
  if (fixedSphere.rows() == 0 || !fixedSphere.allFinite()) return false;
  normalizeRows(fixedSphere);
  if (countFlipped(fixedSphere, mesh.F, orientation) > 0) return false;
  S = std::move(fixedSphere);
  return true;
}

} // namespace

FlashResult flashMap(const TriMesh& source, const Matrix3Xr& sourceSphere, const std::vector<int>& landmarks,
                     const Matrix3Xr& targetsIn, const FlashOptions& o, Progress& progress) {
  const auto start = Clock::now();
  validate(source, sourceSphere, landmarks, targetsIn);
  Matrix3Xr targets = targetsIn;
  normalizeRows(targets);
  FlashResult r;
  const double orientation = surfaceOrientationSign(source.V, source.F);
  r.before = landmarkMismatch(sourceSphere, source.F, landmarks, targets);

  // 1. a frame with the north pole away from the landmarks of both spheres
  Matrix3Xr both(2 * targets.rows(), 3);
  for (size_t i = 0; i < landmarks.size(); ++i) {
    both.row(Eigen::Index(i)) = targets.row(Eigen::Index(i));
    both.row(Eigen::Index(i + landmarks.size())) = sourceSphere.row(landmarks[i]);
  }
  Eigen::Matrix3d R = rotationToNorth(farthestDirection(both));
  Matrix3Xr targetsR = rotated(targets, R);

  // 2. least-squares Möbius (or similarity) alignment
  progress.report(0.05, "aligning landmarks");
  Matrix3Xr aligned = alignLandmarks(rotated(sourceSphere, R), landmarks, targetsR, o, r.notes);
  r.afterSimilarity = landmarkMismatch(aligned, source.F, landmarks, targetsR);

  // Re-centre the frame on the face that now holds the pole (see circumcenterDirection).
  const int north = northFace(aligned, source.F, orientation);
  const Eigen::Matrix3d R2 = rotationToNorth(poleDirection(aligned, source.F, north, orientation));
  aligned = rotated(aligned, R2);
  targetsR = rotated(targetsR, R2);
  R = R2 * R;
  const Eigen::VectorXcd z = projectFromNorth(aligned);
  const Eigen::VectorXcd w = projectFromNorth(targetsR);

  // 3. landmark-constrained harmonic map with the north triangle pinned
  progress.report(0.15, "landmark-constrained harmonic map");
  PlaneProblem p;
  p.domain = z;
  p.faces = withoutFace(source.F, north);
  p.boundary = pinnedVertices(z, source.F, north);
  for (size_t i = 0; i < landmarks.size(); ++i) {
    if (std::find(p.boundary.begin(), p.boundary.end(), landmarks[i]) != p.boundary.end())
      throw std::runtime_error("FLASH: landmark at vertex " + std::to_string(landmarks[i]) +
                               " lies at the pinned north triangle; choose other landmarks");
    p.landmarks.push_back(landmarks[i]);
  }
  p.lmTargets = w;
  const Eigen::VectorXcd harmonic = harmonicWithLandmarks(p, o.gamma, o.backend);
  // 4-5. restore bijectivity, match landmarks exactly
  const LoopOutcome loop = bijectivityLoop(p, harmonic, o, progress);
  r.initialOverlaps = loop.initialOverlaps;
  r.iterations = loop.iterations;
  r.exactLandmarks = loop.exact;
  if (loop.overlaps > 0)
    r.notes.push_back("bijectivity loop stopped after " + std::to_string(loop.iterations) + " iterations with " +
                      std::to_string(loop.overlaps) + " folded triangles");
  Matrix3Xr S = sphereFromNorthPlane(loop.map);
  normalizeRows(S);

  // 6. conformality north of the landmarks
  if (o.poleFix) {
    progress.report(0.85, "north pole fix");
    r.poleFixApplied = northPoleFix(source, S, landmarks, orientation, o.backend);
    if (!r.poleFixApplied) r.notes.push_back("north pole fix not applied (it would fold triangles or degenerated)");
  }
  r.sphere = S * R; // back to the target sphere's frame
  r.flippedTriangles = countFlipped(r.sphere, source.F, orientation);
  r.after = landmarkMismatch(r.sphere, source.F, landmarks, targets);
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  progress.report(1.0, "FLASH done");
  if (o.requireBijective && r.flippedTriangles > 0)
    throw std::runtime_error("FLASH could not make the map bijective: " + std::to_string(r.flippedTriangles) +
                             " triangles stay folded after " + std::to_string(r.iterations) +
                             " iterations; try fewer or more consistent landmarks, or a larger --gamma tolerance");
  return r;
}

} // namespace hepatica
