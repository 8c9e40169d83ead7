#include "mapping/FlashMap.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>

#include "mapping/BeltramiRelaxation.h"
#include "mapping/CoarseSphereMesh.h"
#include "mapping/LandmarkFlow.h"
#include "mapping/MeshAdjacency.h"
#include "mapping/LinearBeltramiSolver.h"
#include "mapping/MappingGeometry.h"
#include "mapping/MobiusFit.h"
#include "mapping/SphereLocator.h"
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
  std::map<int, size_t> firstAt; // vertex -> the first landmark on it
  for (size_t i = 0; i < lm.size(); ++i) {
    const int v = lm[i];
    if (v < 0 || v >= source.vertexCount()) throw std::invalid_argument("landmark vertex " + std::to_string(v) + " is not on the mesh");
    const auto [at, added] = firstAt.emplace(v, i);
    if (!added)
      throw std::invalid_argument("landmarks " + std::to_string(at->second + 1) + " and " + std::to_string(i + 1) +
                                  " (in the order given) snap to the same vertex " + std::to_string(v) +
                                  ": they are closer than the mesh resolution; move one or leave it out");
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

Matrix3Xr rowsOf(const Matrix3Xr& S, const std::vector<int>& ids) {
  Matrix3Xr out(Eigen::Index(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) out.row(Eigen::Index(i)) = S.row(ids[i]);
  return out;
}

Matrix3Xr withRows(const Matrix3Xr& a, const Matrix3Xr& b) {
  Matrix3Xr out(a.rows() + b.rows(), 3);
  out << a, b;
  return out;
}

Eigen::VectorXcd gather(const Eigen::VectorXcd& z, const std::vector<int>& ids) {
  Eigen::VectorXcd out(Eigen::Index(ids.size()));
  for (size_t i = 0; i < ids.size(); ++i) out[Eigen::Index(i)] = z[ids[i]];
  return out;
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

// Vertices held in place in the plane: the north triangle's corners, a cap
// around the pole, and the corners of any face the projection turns over.
// Stereographic projection bends edges into arcs; near the pole, where the
// faces are large in the plane, a face's straight-edged image can overlap
// its neighbours. Free vertices keep only correctly oriented faces around
// them, which the harmonic and Beltrami solves need.
std::vector<int> pinnedVertices(const Matrix3Xr& S, const Eigen::VectorXcd& z, const Faces& F, int north) {
  const Eigen::Vector3d pole = Eigen::Vector3d::UnitZ();
  double edge = 0.0;
  for (int k = 0; k < 3; ++k) edge += (S.row(F(north, k)) - S.row(F(north, (k + 1) % 3))).norm() / 3.0;
  std::vector<char> pin(size_t(z.size()), 0);
  for (Eigen::Index v = 0; v < S.rows(); ++v)
    if ((S.row(v).transpose() - pole).norm() < 3.0 * edge) pin[size_t(v)] = 1;
  for (int k = 0; k < 3; ++k) pin[size_t(F(north, k))] = 1;
  auto side = [&](Eigen::Index f) {
    const Complex a = z[F(f, 0)], b = z[F(f, 1)], c = z[F(f, 2)];
    return (b - a).real() * (c - a).imag() - (b - a).imag() * (c - a).real();
  };
  int positive = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) positive += f != north && side(f) > 0;
  const double expected = 2 * positive > int(F.rows()) - 1 ? 1.0 : -1.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (f != north && !(expected * side(f) > 0))
      for (int k = 0; k < 3; ++k) pin[size_t(F(f, k))] = 1;
  std::vector<int> pinned;
  for (Eigen::Index v = 0; v < z.size(); ++v)
    if (pin[size_t(v)]) pinned.push_back(int(v));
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

// The stereographic frame of steps 3-5: the pole re-centred on the face that
// holds it (see circumcenterDirection), and the vertices held there.
struct PlaneFrame {
  Eigen::Matrix3d rotation; // applied after the alignment
  int north = 0;
  Eigen::VectorXcd z, w;    // aligned source and targets, projected
  std::vector<int> pinned;
};

PlaneFrame planeFrame(const Matrix3Xr& aligned, const Matrix3Xr& targets, const Faces& F, double orientation) {
  PlaneFrame f;
  f.north = northFace(aligned, F, orientation);
  f.rotation = rotationToNorth(poleDirection(aligned, F, f.north, orientation));
  const Matrix3Xr sphere = rotated(aligned, f.rotation);
  f.z = projectFromNorth(sphere);
  f.w = projectFromNorth(rotated(targets, f.rotation));
  f.pinned = pinnedVertices(sphere, f.z, F, f.north);
  return f;
}

int firstPinnedLandmark(const PlaneFrame& f, const std::vector<int>& landmarks) {
  for (int v : landmarks)
    if (std::find(f.pinned.begin(), f.pinned.end(), v) != f.pinned.end()) return v;
  return -1;
}

// Pole directions by how far they are from the nearest of `points`, farthest
// first: the centres of the circles through three of the points (where the
// largest empty cap is centred) and farthestDirection's candidates, with
// directions within 1 degree of a better one dropped.
std::vector<Eigen::Vector3d> emptyCapDirections(const Matrix3Xr& points, size_t count) {
  std::vector<std::pair<double, Eigen::Vector3d>> scored;
  auto consider = [&](const Eigen::Vector3d& d) { scored.emplace_back((points * d).maxCoeff(), d); };
  consider(farthestDirection(points));
  const Eigen::Index k = points.rows();
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = a + 1; b < k; ++b)
      for (Eigen::Index c = b + 1; c < k; ++c) {
        const Eigen::Vector3d n = (points.row(b) - points.row(a)).cross(points.row(c) - points.row(a)).transpose();
        if (n.norm() < 1e-12) continue;
        consider(n.normalized()), consider(-n.normalized());
      }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<Eigen::Vector3d> out;
  for (const auto& [score, d] : scored) {
    if (out.size() == count) break;
    if (std::none_of(out.begin(), out.end(), [&](const Eigen::Vector3d& e) { return e.dot(d) > std::cos(M_PI / 180.0); }))
      out.push_back(d);
  }
  return out;
}

// A frame whose pole is away from the landmarks of `aligned` and the targets
// and holds none of them (pinnedVertices' cap grows with the north face, so
// the emptiest direction is not always the one that works); `rotation` maps
// from the frame of `aligned`. Nothing when none of the candidates does.
std::optional<PlaneFrame> frameAwayFromLandmarks(const Matrix3Xr& aligned, const Matrix3Xr& targets,
                                                 const std::vector<int>& landmarks, const Faces& F, double orientation) {
  for (const Eigen::Vector3d& d : emptyCapDirections(withRows(rowsOf(aligned, landmarks), targets), 8)) {
    const Eigen::Matrix3d Rd = rotationToNorth(d);
    PlaneFrame f = planeFrame(rotated(aligned, Rd), rotated(targets, Rd), F, orientation);
    if (firstPinnedLandmark(f, landmarks) >= 0) continue;
    f.rotation = f.rotation * Rd;
    return f;
  }
  return std::nullopt;
}

// The rotation of the sphere that best brings the landmarks onto their
// targets (least squares, no scaling): an isometry, so it cannot crowd the
// sphere the way a Möbius or similarity alignment with a large scale does.
Eigen::Matrix3d bestRotation(const Matrix3Xr& from, const Matrix3Xr& to) {
  const Eigen::Matrix3d h = from.transpose() * to;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * d * svd.matrixU().transpose(); // rows times its transpose
}

// The state of steps 3 to 5 in the stereographic plane.
struct PlaneProblem {
  Eigen::VectorXcd domain;      // the aligned conformal map, projected
  Faces faces;                  // without the north triangle
  std::vector<int> boundary;    // pinned: the north triangle (and any vertex outside it)
  Eigen::VectorXcd boundaryValues; // their images (the domain's positions, or a patch's surroundings)
  std::vector<int> landmarks;   // not pinned
  Eigen::VectorXcd lmTargets;   // in the plane
  Faces sphereFaces;            // all faces, the north triangle included
  double orientation = 1.0;     // of the surface (sign of its volume)
};

// Folded triangles of a planar map: |mu| >= 1 in the plane, or, when none,
// turned over once the map is lifted back onto the sphere. A face with |mu|
// just below 1 is a sliver in the plane; the inverse stereographic
// projection is not affine, so its image on the sphere can still turn over
// (a coarse liver, 1,002 vertices, kept one such face at |mu| = 0.9991).
// `mu`: the map's Beltrami coefficient, when the caller has it already.
int folds(const PlaneProblem& p, const Eigen::VectorXcd& z, const Eigen::VectorXcd& mu) {
  const int planar = countOverlaps(mu);
  if (planar > 0) return planar;
  Matrix3Xr S = sphereFromNorthPlane(z);
  normalizeRows(S);
  return countFlipped(S, p.sphereFaces, p.orientation);
}

int folds(const PlaneProblem& p, const Eigen::VectorXcd& z) { return folds(p, z, beltramiCoefficient(p.domain, p.faces, z)); }

void add(SolveStats& sum, const SolveStats& s) {
  sum.factorizations += s.factorizations;
  sum.directSolves += s.directSolves;
  sum.iterativeSolves += s.iterativeSolves;
  sum.iterations += s.iterations;
  sum.maxRelativeResidual = std::max(sum.maxRelativeResidual, s.maxRelativeResidual);
  sum.factorSeconds += s.factorSeconds;
  sum.solveSeconds += s.solveSeconds;
}

Eigen::VectorXcd harmonicWithLandmarks(const PlaneProblem& p, double gamma, SparseBackend backend, SolveStats& solves) {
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
  add(solves, system.stats());
  Eigen::VectorXcd z(n);
  for (int v = 0; v < n; ++v) z[v] = Complex(x(v, 0), x(v, 1));
  return z;
}

// Smooths a face coefficient: to vertices, approximately solve
// (I + (alpha I + beta K / 8) / tau) s = v, back to faces. A few Jacobi sweeps
// stand in for the exact solve: the smoothing only has to damp the
// coefficient's oscillations, and a sparse factorisation per iteration (tau
// changes every time) would cost as much as the Beltrami solves themselves.
class MuSmoother {
public:
  MuSmoother(const PlaneProblem& p, SparseBackend) : p_(p), n_(int(p.domain.size())) {
    const ElementMatrices k = cotangentElements(p.domain, p.faces);
    // Off-diagonal weights w_ij = -K_ij (as triplets) and the diagonal K_ii.
    diagonal_ = Eigen::VectorXd::Zero(n_);
    const int row[3] = {1, 2, 2}, col[3] = {0, 1, 0};
    for (Eigen::Index f = 0; f < p.faces.rows(); ++f) {
      for (int c = 0; c < 3; ++c) diagonal_[p.faces(f, c)] += k(f, c);
      for (int e = 0; e < 3; ++e) {
        edges_.push_back({p.faces(f, row[e]), p.faces(f, col[e]), -k(f, 3 + e)});
      }
    }
  }
  Eigen::VectorXcd smooth(const Eigen::VectorXcd& mu, double tau) const {
    const double alpha = 1.0, beta = 1.0, c = 1.0 + alpha / tau, d = beta / (8.0 * tau);
    const Eigen::VectorXcd v = faceToVertex(p_.faces, n_, mu);
    Eigen::VectorXcd s = v, neighbours(n_);
    for (int sweep = 0; sweep < 8; ++sweep) {
      neighbours.setZero();
      for (const Edge& e : edges_) {
        neighbours[e.a] += e.w * s[e.b];
        neighbours[e.b] += e.w * s[e.a];
      }
      for (int i = 0; i < n_; ++i) s[i] = (v[i] + d * neighbours[i]) / (c + d * diagonal_[i]);
    }
    return vertexToFace(p_.faces, s);
  }

private:
  struct Edge {
    int a, b;
    double w;
  };
  const PlaneProblem& p_;
  int n_;
  Eigen::VectorXd diagonal_;
  std::vector<Edge> edges_;
};

struct LoopOutcome {
  Eigen::VectorXcd map;
  int initialOverlaps = 0, iterations = 0, overlaps = 0;
  bool exact = false, continuation = false;
};


/// Whether `solves` more continuation steps could reach 1 from `reached`
/// even if every one succeeds (each success doubles the step, up to 1).
bool canStillArrive(double reached, double step, int solves) {
  for (int i = 0; i < solves && reached < 1.0; ++i, step = std::min(1.0, 2.0 * step)) reached += step;
  return reached >= 1.0;
}

// Where the continuation shortcut before the loop starts: the domain (mu = 0;
// the whole plane, whose boundary values are the domain's), or the mu = 0 map
// with the problem's boundary values and the landmarks free (a patch).
enum class Shortcut { FromDomain, FromRelaxed };

LoopOutcome bijectivityLoop(const PlaneProblem& p, Eigen::VectorXcd map, const FlashOptions& o, Progress& progress,
                            SolveStats& solves, Shortcut shortcut = Shortcut::FromDomain, int stallLimit = 0) {
  LoopOutcome out;
  std::vector<int> hardIds = p.boundary;
  hardIds.insert(hardIds.end(), p.landmarks.begin(), p.landmarks.end());
  const Eigen::VectorXcd& bdyTargets = p.boundaryValues;
  Eigen::VectorXcd hardTargets(bdyTargets.size() + p.lmTargets.size());
  hardTargets << bdyTargets, p.lmTargets;
  LinearBeltramiSolver hard(p.domain, p.faces, hardIds, o.backend), soft(p.domain, p.faces, p.boundary, o.backend);
  hard.setFactorReuse(o.factorReuse);
  soft.setFactorReuse(o.factorReuse);
  struct Tally { // the solvers' costs on every return
    SolveStats& sum;
    const LinearBeltramiSolver &a, &b;
    ~Tally() { add(sum, a.stats()), add(sum, b.stats()); }
  } tally{solves, hard, soft};
  MuSmoother smoother(p, o.backend);
  Eigen::VectorXcd mu = beltramiCoefficient(p.domain, p.faces, map);
  out.initialOverlaps = out.overlaps = folds(p, map, mu);
  double tau = 0.01;
  const double blend = std::exp(-std::sqrt(o.gamma) / 4.0); // 1 at gamma = 0, 0 as gamma grows
  // Exact landmarks by continuation: move the landmarks towards their targets
  // in steps, each a hard-constrained Beltrami solve with the coefficient of
  // the current map, halving the step whenever it would fold a triangle.
  auto tryExact = [&](Eigen::VectorXcd current, int budget) {
    if (!o.exactLandmarks) return false;
    const Eigen::VectorXcd from = gather(current, p.landmarks);
    Eigen::VectorXcd targets = hardTargets;
    double reached = 0.0, step = 1.0;
    for (int solves = 0; reached < 1.0 && solves < budget && step > 1.0 / 128; ++solves) {
      if (!canStillArrive(reached, step, budget - solves)) break; // each solve is a factorisation
      const double next = std::min(1.0, reached + step);
      Eigen::VectorXcd m = beltramiCoefficient(p.domain, p.faces, current);
      clip(m, o.muBound);
      targets.tail(from.size()) = from + next * (p.lmTargets - from);
      const Eigen::VectorXcd z = hard.map(m, targets);
      if (z.size() > 0 && folds(p, z) == 0) {
        current = z, reached = next, step = std::min(1.0, 2.0 * step);
      } else {
        step /= 2.0;
      }
    }
    if (reached < 1.0) return false;
    out.map = current;
    out.exact = true;
    out.overlaps = 0;
    return true;
  };
  // Shortcut before the loop: continuation from the aligned conformal map
  // (bijective, mu = 0) to the hard landmarks, the gamma -> infinity limit
  // of eq. 13; usually a handful of solves instead of the loop's two per
  // iteration. The loop remains the fallback.
  if (out.overlaps > 0 && o.exactLandmarks) {
    const Eigen::VectorXcd start =
        shortcut == Shortcut::FromDomain ? p.domain : soft.map(Eigen::VectorXcd::Zero(p.faces.rows()), bdyTargets);
    if (start.size() > 0 && folds(p, start) == 0 && tryExact(start, shortcut == Shortcut::FromDomain ? 6 : 24)) {
      out.continuation = true;
      return out;
    }
  }
  int fewest = out.overlaps, fewestAt = 0; // for stallLimit
  while (out.overlaps > 0 && out.iterations < o.maxIterations) {
    if (stallLimit > 0 && out.iterations - fewestAt >= stallLimit) break;
    progress.report(0.4 + 0.4 * out.iterations / o.maxIterations, "restoring bijectivity");
    tau += 0.5;
    Eigen::VectorXcd smoothMu = smoother.smooth(mu, tau);
    clip(smoothMu, o.muBound);
    const Eigen::VectorXcd exactMap = hard.map(smoothMu, hardTargets);
    ++out.iterations;
    if (exactMap.size() == 0) break;
    const Eigen::VectorXcd exactMu = beltramiCoefficient(p.domain, p.faces, exactMap);
    if (o.exactLandmarks && folds(p, exactMap, exactMu) == 0) {
      out.map = exactMap, out.exact = true, out.overlaps = 0;
      return out;
    }
    Eigen::VectorXcd combined = exactMu + blend * (smoothMu - exactMu);
    clip(combined, o.muBound);
    const Eigen::VectorXcd next = soft.map(combined, bdyTargets);
    if (next.size() == 0) break;
    map = next;
    mu = beltramiCoefficient(p.domain, p.faces, map);
    out.overlaps = folds(p, map, mu);
    if (out.overlaps < fewest) fewest = out.overlaps, fewestAt = out.iterations;
  }
  out.map = map;
  if (out.overlaps == 0) tryExact(map, 24);
  return out;
}

// The seeds and every vertex within `rings` edges of one, in the order the
// faces reach them. Not MeshAdjacency's ringsFrom: it visits each level in
// sorted-neighbour order, and the visiting order numbers the patch's
// unknowns, which changes the factorisation's round-off: with it the maps of
// 12 generated cases (5.8k-50k vertices, twist 0.004-0.012) moved by up to
// 1.2e-12 (same patches and decisions), so it would not keep them identical.
std::vector<int> rings(const Faces& F, const CompressedRows& vf, const std::vector<int>& seeds, int count) {
  std::vector<char> seen(size_t(vf.rows()), 0);
  std::vector<int> all, frontier, next;
  for (int v : seeds)
    if (!seen[size_t(v)]) seen[size_t(v)] = 1, all.push_back(v), frontier.push_back(v);
  for (int r = 0; r < count && !frontier.empty(); ++r, frontier.swap(next)) {
    next.clear();
    for (int v : frontier)
      for (int i = vf.begin(v); i < vf.end(v); ++i)
        for (int k = 0; k < 3; ++k) {
          const int u = F(vf.at(i), k);
          if (!seen[size_t(u)]) seen[size_t(u)] = 1, all.push_back(u), next.push_back(u);
        }
  }
  return all;
}

// Corners of the faces a planar map folds: |mu| >= 1 in the plane or turned
// over on the sphere (see folds()).
std::vector<int> foldedVertices(const PlaneProblem& p, const Eigen::VectorXcd& z) {
  std::vector<int> out;
  const Eigen::VectorXcd mu = beltramiCoefficient(p.domain, p.faces, z);
  for (Eigen::Index f = 0; f < mu.size(); ++f)
    if (!(std::abs(mu[f]) < 1.0))
      for (int k = 0; k < 3; ++k) out.push_back(p.faces(f, k));
  Matrix3Xr S = sphereFromNorthPlane(z);
  normalizeRows(S);
  const Eigen::VectorXd side = sphereOrientation(S, p.sphereFaces);
  for (Eigen::Index f = 0; f < side.size(); ++f)
    if (!(side[f] * p.orientation > 0.0))
      for (int k = 0; k < 3; ++k) out.push_back(p.sphereFaces(f, k));
  return out;
}

// A sub-problem of the plane: the `moving` vertices (pinned ones excepted)
// are free, the other corners of their faces hold the current map.
struct Patch {
  PlaneProblem problem;
  std::vector<int> global; // local vertex -> plane vertex; the first `freeCount` are free
  int freeCount = 0;
};

Patch makePatch(const PlaneProblem& p, const CompressedRows& vf, const std::vector<char>& pinned,
                const std::vector<int>& moving, const Eigen::VectorXcd& current) {
  Patch patch;
  std::vector<int> local(pinned.size(), -1);
  for (int v : moving)
    if (!pinned[size_t(v)] && local[size_t(v)] < 0) local[size_t(v)] = int(patch.global.size()), patch.global.push_back(v);
  patch.freeCount = int(patch.global.size());
  std::vector<int> faces;
  for (int i = 0; i < patch.freeCount; ++i) {
    const int v = patch.global[size_t(i)];
    for (int j = vf.begin(v); j < vf.end(v); ++j) faces.push_back(vf.at(j));
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  PlaneProblem& q = patch.problem;
  q.faces.resize(Eigen::Index(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int u = p.faces(faces[i], k);
      if (local[size_t(u)] < 0) local[size_t(u)] = int(patch.global.size()), patch.global.push_back(u);
      q.faces(Eigen::Index(i), k) = local[size_t(u)];
    }
  const Eigen::Index m = Eigen::Index(patch.global.size());
  q.domain.resize(m);
  for (Eigen::Index l = 0; l < m; ++l) q.domain[l] = p.domain[patch.global[size_t(l)]];
  for (Eigen::Index l = patch.freeCount; l < m; ++l) q.boundary.push_back(int(l));
  q.boundaryValues.resize(m - patch.freeCount);
  for (Eigen::Index l = patch.freeCount; l < m; ++l) q.boundaryValues[l - patch.freeCount] = current[patch.global[size_t(l)]];
  std::vector<Complex> targets;
  for (size_t i = 0; i < p.landmarks.size(); ++i) {
    const int l = local[size_t(p.landmarks[i])];
    if (l >= 0 && l < patch.freeCount) q.landmarks.push_back(l), targets.push_back(p.lmTargets[Eigen::Index(i)]);
  }
  q.lmTargets = Eigen::Map<Eigen::VectorXcd>(targets.data(), Eigen::Index(targets.size()));
  q.sphereFaces = q.faces;
  q.orientation = p.orientation;
  return patch;
}

struct LocalOutcome {
  Eigen::VectorXcd map;
  bool done = false; // fold-free, and the landmarks exact when asked for
  bool overLimit = false; // stopped because the next patch would exceed the limit it was given
  int initialOverlaps = 0, patches = 0, iterations = 0, largestPatch = 0;
};

// Steps 4-5 on patches instead of the whole plane: the harmonic map folds
// only near the landmarks, so the loop runs on the faces within a few rings
// of the folds (growing when it does not succeed there), with everything
// else held; then the continuation to the hard landmarks on a disk around
// each landmark whose radius grows with the distance it still has to move.
// Each solve is a small system instead of the whole sphere's.
LocalOutcome localRepair(const PlaneProblem& p, Eigen::VectorXcd current, const FlashOptions& o, Progress& progress,
                         SolveStats& solves, size_t patchLimit = 0) {
  LocalOutcome out;
  const int n = int(p.domain.size());
  const CompressedRows vf = vertexFaces(p.faces, n);
  std::vector<char> pinned(size_t(n), 0);
  for (int v : p.boundary) pinned[size_t(v)] = 1;
  const size_t maxPatch = size_t(n) / 2; // beyond that the global loop is as cheap
  out.initialOverlaps = folds(p, current);
  auto run = [&](const std::vector<int>& moving, LoopOutcome& lo) {
    const Patch patch = makePatch(p, vf, pinned, moving, current);
    if (patch.freeCount == 0) return false;
    Eigen::VectorXcd start(Eigen::Index(patch.global.size()));
    for (size_t l = 0; l < patch.global.size(); ++l) start[Eigen::Index(l)] = current[patch.global[l]];
    lo = bijectivityLoop(patch.problem, start, o, progress, solves, Shortcut::FromRelaxed, o.patchStallIterations);
    ++out.patches;
    out.iterations += lo.iterations;
    out.largestPatch = std::max(out.largestPatch, patch.freeCount);
    if (lo.overlaps > 0) return false;
    for (int l = 0; l < patch.freeCount; ++l) current[patch.global[size_t(l)]] = lo.map[l];
    return true;
  };
  int ringCount = std::max(1, o.patchRings), failures = 0;
  for (std::vector<int> seeds = foldedVertices(p, current); !seeds.empty(); seeds = foldedVertices(p, current)) {
    const std::vector<int> moving = rings(p.faces, vf, seeds, ringCount);
    if (patchLimit > 0 && moving.size() > patchLimit) return out.overLimit = true, out;
    if (moving.size() > maxPatch || out.patches == 30 || failures == 3) return out; // (folds between pinned vertices never go)
    LoopOutcome lo;
    if (!run(moving, lo)) ringCount *= 2, ++failures;
  }
  if (o.exactLandmarks) {
    double scale = 1.0;
    for (int attempt = 0;; ++attempt) {
      std::vector<int> moving;
      for (size_t i = 0; i < p.landmarks.size(); ++i) {
        const int v = p.landmarks[i];
        const double offset = std::abs(current[v] - p.lmTargets[Eigen::Index(i)]);
        if (offset == 0.0) continue;
        double edge = 0.0;
        int count = 0;
        for (int j = vf.begin(v); j < vf.end(v); ++j)
          for (int k = 0; k < 3; ++k) edge += std::abs(current[p.faces(vf.at(j), k)] - current[v]), ++count;
        edge = count > 0 ? edge * 1.5 / count : offset; // each neighbour is counted twice, v itself once per face
        const int r = ringCount + int(std::ceil(scale * o.landmarkPatchRadius * offset / edge));
        const std::vector<int> disk = rings(p.faces, vf, {v}, r);
        moving.insert(moving.end(), disk.begin(), disk.end());
      }
      if (moving.empty()) break;
      if (patchLimit > 0 && moving.size() > patchLimit) return out.overLimit = true, out;
      if (moving.size() > maxPatch || attempt == 4) return out;
      LoopOutcome lo;
      if (!run(moving, lo) || !lo.exact) scale *= 2.0;
    }
  }
  out.map = std::move(current);
  out.done = true;
  return out;
}

// Where the projection turns a face of the plane over (its straight-edged
// image has the minority orientation): near the pole, where a face's edges
// are long arcs. Their corners are held, as pinnedVertices does.
std::vector<int> turnedOverCorners(const Eigen::VectorXcd& z, const Faces& F) {
  auto side = [&](Eigen::Index f) {
    const Complex a = z[F(f, 0)], b = z[F(f, 1)], c = z[F(f, 2)];
    return (b - a).real() * (c - a).imag() - (b - a).imag() * (c - a).real();
  };
  int positive = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) positive += side(f) > 0;
  const double expected = 2 * positive > int(F.rows()) ? 1.0 : -1.0;
  std::vector<int> out;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!(expected * side(f) > 0))
      for (int k = 0; k < 3; ++k) out.push_back(F(f, k));
  return out;
}

// The coarse problem of coarseToFine: the plane problem on `ids` (landmarks
// and pinned vertices among them) triangulated by their spherical Delaunay
// triangulation, the face holding the pole left out and held like the fine
// north triangle. `north` gets that face (a row of q.sphereFaces).
std::optional<PlaneProblem> coarseProblem(const PlaneProblem& p, const std::vector<int>& ids, const Matrix3Xr& coarseSphere,
                                          int& north, std::string& why) {
  PlaneProblem q;
  try {
    q.sphereFaces = sphericalDelaunay(coarseSphere, p.orientation);
  } catch (const std::runtime_error& e) {
    why = e.what();
    return std::nullopt;
  }
  std::vector<int> local(size_t(p.domain.size()), -1);
  for (size_t i = 0; i < ids.size(); ++i) local[size_t(ids[i])] = int(i);
  q.domain = gather(p.domain, ids);
  q.orientation = p.orientation;
  north = northFace(coarseSphere, q.sphereFaces, p.orientation);
  q.faces = withoutFace(q.sphereFaces, north);
  std::vector<char> held(ids.size(), 0);
  for (int v : p.boundary) held[size_t(local[size_t(v)])] = 1;
  for (int k = 0; k < 3; ++k) held[size_t(q.sphereFaces(north, k))] = 1;
  for (int v : turnedOverCorners(q.domain, q.faces)) held[size_t(v)] = 1;
  for (size_t i = 0; i < p.landmarks.size(); ++i) {
    const int l = local[size_t(p.landmarks[i])];
    if (held[size_t(l)]) {
      why = "landmark " + std::to_string(i + 1) + " next to the coarse mesh's pole";
      return std::nullopt;
    }
    q.landmarks.push_back(l);
  }
  q.lmTargets = p.lmTargets;
  for (size_t v = 0; v < ids.size(); ++v)
    if (held[v]) q.boundary.push_back(int(v));
  q.boundaryValues = gather(q.domain, q.boundary);
  return q;
}

// The coarse map at every fine vertex: a coarse vertex's own image, else the
// affine map of the coarse face whose spherical triangle holds the vertex
// (planar barycentric coordinates of its domain position); identity in the
// coarse north face, whose corners are held.
Eigen::VectorXcd interpolateCoarse(const PlaneProblem& p, const PlaneProblem& q, const std::vector<int>& ids, int north,
                                   const Matrix3Xr& coarseSphere, const Eigen::VectorXcd& coarseMap) {
  const Eigen::Index n = p.domain.size();
  Matrix3Xr fineSphere = sphereFromNorthPlane(p.domain);
  normalizeRows(fineSphere);
  const std::vector<SphereSample> at = SphereLocator(coarseSphere, q.sphereFaces, p.orientation).locateAll(fineSphere);
  Eigen::VectorXcd out(n);
  for (Eigen::Index v = 0; v < n; ++v) {
    const int f = at[size_t(v)].face;
    if (f == north) {
      out[v] = p.domain[v];
      continue;
    }
    const Complex a = q.domain[q.sphereFaces(f, 0)], b = q.domain[q.sphereFaces(f, 1)], c = q.domain[q.sphereFaces(f, 2)];
    const Complex z = p.domain[v];
    const double area = ((b - a) * std::conj(c - a)).imag();
    const double beta = ((z - a) * std::conj(c - a)).imag() / area, gamma = ((b - a) * std::conj(z - a)).imag() / area;
    out[v] = (1.0 - beta - gamma) * coarseMap[q.sphereFaces(f, 0)] + beta * coarseMap[q.sphereFaces(f, 1)] +
             gamma * coarseMap[q.sphereFaces(f, 2)];
  }
  for (size_t i = 0; i < ids.size(); ++i) out[ids[i]] = coarseMap[Eigen::Index(i)];
  return out;
}

struct CoarseOutcome {
  LocalOutcome fine;     // done: fold-free with exact landmarks
  int coarseVertices = 0, rings = 0;
  bool coarseLoop = false; // the coarse problem needed the whole-sphere loop
  std::string why;       // when not done
};

// Steps 4-5 when the local repair does not succeed on a fine mesh: the
// soft landmarks of the fine harmonic map are sharp spikes (a point load's
// reach in rings hardly grows with the resolution, its displacement in
// edges does), which a patch with its ring held cannot unfold. On a coarser
// triangulation of the same sphere (an even spread of the vertices, the
// landmarks and pinned vertices among them) the same problem is a 10k-50k
// one that the local repair or the loop solves; its map, interpolated at
// every vertex, is bijective up to a few folds where fine faces straddle a
// strongly bent coarse face, which the local repair then removes with the
// rest held. The landmarks are coarse vertices, so they arrive exactly.
CoarseOutcome coarseToFine(const PlaneProblem& p, const FlashOptions& o, Progress& progress, SolveStats& solves) {
  CoarseOutcome out;
  const int n = int(p.domain.size());
  std::vector<int> required = p.landmarks;
  required.insert(required.end(), p.boundary.begin(), p.boundary.end());
  const std::vector<int> ids = spreadVertices(p.sphereFaces, n, required, o.coarseVertices, &out.rings);
  out.coarseVertices = int(ids.size());
  Matrix3Xr sphere = sphereFromNorthPlane(p.domain);
  normalizeRows(sphere);
  const Matrix3Xr coarseSphere = rowsOf(sphere, ids);
  int north = -1;
  const std::optional<PlaneProblem> q = coarseProblem(p, ids, coarseSphere, north, out.why);
  if (!q) return out;
  progress.report(0.45, "coarse-to-fine repair");
  const Eigen::VectorXcd harmonic = harmonicWithLandmarks(*q, o.gamma, o.backend, solves);
  Eigen::VectorXcd coarseMap;
  if (LocalOutcome local = localRepair(*q, harmonic, o, progress, solves); local.done) {
    coarseMap = std::move(local.map);
  } else {
    LoopOutcome loop = bijectivityLoop(*q, harmonic, o, progress, solves);
    out.coarseLoop = true;
    if (loop.overlaps > 0 || !loop.exact) {
      out.why = "the coarse map (" + std::to_string(ids.size()) + " vertices) stays folded or misses landmarks";
      return out;
    }
    coarseMap = std::move(loop.map);
  }
  const Eigen::VectorXcd fine = interpolateCoarse(p, *q, ids, north, coarseSphere, coarseMap);
  if (folds(p, fine) == 0) {
    out.fine.map = fine;
    out.fine.done = true;
    return out;
  }
  out.fine = localRepair(p, fine, o, progress, solves);
  if (!out.fine.done) out.why = "the interpolated map's folds could not be repaired locally";
  return out;
}

// Triples of landmarks in opposite order on the two spheres: faces of the
// convex hull of the (aligned) source landmarks - their spherical Delaunay
// triangles, which a Möbius transform keeps with their orientation - that
// the targets turn over (seen from outside). A bijective map then has to
// turn that triangle of landmarks inside out, dragging one landmark past
// the edge between the other two: the maps FLASH makes fold there or
// distort without bound (the landmark flow manages some such cases, not
// most; docs/mapping.md). It usually means mislabelled or misplaced
// landmarks, and the error message says which. Positions are 1-based.
std::vector<std::array<int, 3>> crossedLandmarks(const Matrix3Xr& source, const Matrix3Xr& targets) {
  const int k = int(source.rows());
  std::vector<std::array<int, 3>> out;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b)
      for (int c = b + 1; c < k; ++c) {
        const Eigen::Vector3d pa = source.row(a), pb = source.row(b), pc = source.row(c);
        const Eigen::Vector3d n = (pb - pa).cross(pc - pa);
        int above = 0, below = 0;
        for (int q = 0; q < k; ++q)
          if (q != a && q != b && q != c) (n.dot(source.row(q).transpose() - pa) > 0 ? above : below)++;
        if (above > 0 && below > 0) continue; // not a hull face
        const Eigen::Vector3d ta = targets.row(a), tb = targets.row(b), tc = targets.row(c);
        if (n.dot(pa + pb + pc) * (tb - ta).cross(tc - ta).dot(ta + tb + tc) < 0) out.push_back({a + 1, b + 1, c + 1});
      }
  return out;
}

std::string crossedMessage(const std::vector<std::array<int, 3>>& crossed) {
  if (crossed.empty()) return "";
  std::string list;
  for (size_t i = 0; i < crossed.size() && i < 4; ++i)
    list += (i ? ", (" : "(") + std::to_string(crossed[i][0]) + ", " + std::to_string(crossed[i][1]) + ", " +
            std::to_string(crossed[i][2]) + ")";
  if (crossed.size() > 4) list += " and " + std::to_string(crossed.size() - 4) + " more";
  return "; the landmarks do not lie in the same order on the two surfaces: the triangle" +
         std::string(crossed.size() > 1 ? "s of landmarks " : " of landmarks ") + list +
         (crossed.size() > 1 ? " are" : " is") + " turned over on the target (landmark numbers in the order given; check "
                                                 "their labels, or leave one of each triangle out)";
}

// The landmarks to leave out so that no landmark triangle lies in opposite
// order on the two spheres (positions, 0-based): the smallest such set (up
// to 4 landmarks, exhaustively; beyond, greedily the landmark in most such
// triangles), of equal sets the one farthest from its targets after the
// alignment - the landmarks most at odds with the rest. Empty when fewer
// than 3 would be left.
std::vector<int> consistentLeaveOut(const Matrix3Xr& source, const Matrix3Xr& targets) {
  const int k = int(source.rows());
  auto kept = [&](const std::vector<int>& out, const Matrix3Xr& m) {
    std::vector<int> rows;
    for (int i = 0; i < k; ++i)
      if (std::find(out.begin(), out.end(), i) == out.end()) rows.push_back(i);
    return rowsOf(m, rows);
  };
  auto consistent = [&](const std::vector<int>& out) { return crossedLandmarks(kept(out, source), kept(out, targets)).empty(); };
  Eigen::VectorXd miss(k);
  for (int i = 0; i < k; ++i) miss[i] = (source.row(i) - targets.row(i)).norm();
  for (int size = 1; size <= std::min(4, k - 3); ++size) {
    std::vector<int> out(size), best;
    double bestMiss = -1.0;
    std::function<void(int, int)> choose = [&](int from, int depth) {
      if (depth == size) {
        double m = 0.0;
        for (int i : out) m += miss[i];
        if (m > bestMiss && consistent(out)) bestMiss = m, best = out;
        return;
      }
      for (int i = from; i <= k - (size - depth); ++i) out[size_t(depth)] = i, choose(i + 1, depth + 1);
    };
    choose(0, 0);
    if (!best.empty()) return best;
  }
  std::vector<int> out;
  while (k - int(out.size()) > 3) {
    std::vector<int> rows; // kept position -> landmark position
    for (int i = 0; i < k; ++i)
      if (std::find(out.begin(), out.end(), i) == out.end()) rows.push_back(i);
    const auto crossed = crossedLandmarks(rowsOf(source, rows), rowsOf(targets, rows));
    if (crossed.empty()) return out;
    std::vector<int> count(size_t(k), 0);
    for (const auto& t : crossed)
      for (int q : t) ++count[size_t(rows[size_t(q - 1)])];
    int worst = rows.front();
    for (int i : rows)
      if (count[size_t(i)] > count[size_t(worst)] || (count[size_t(i)] == count[size_t(worst)] && miss[i] > miss[worst])) worst = i;
    out.push_back(worst);
  }
  return consistent(out) ? out : std::vector<int>{};
}

// Step 6: conformal to the surface north of the highest landmark (landmarks
// and everything south of them stay).
bool northPoleFix(const TriMesh& mesh, Matrix3Xr& S, const std::vector<int>& landmarks, double orientation,
                  SparseBackend backend, SolveStats& solves) {
  double top = -1.0;
  for (int v : landmarks) top = std::max(top, S(v, 2));
  std::vector<int> fixed;
  for (Eigen::Index v = 0; v < S.rows(); ++v)
    if (S(v, 2) <= top) fixed.push_back(int(v));
  if (fixed.size() < 3 || fixed.size() == size_t(S.rows())) return false;
  Matrix3Xr fixedSphere = fixNorthDistortion(mesh, S, fixed, backend);
  ++solves.factorizations; // one system, factorised once
  if (fixedSphere.rows() == 0 || !fixedSphere.allFinite()) return false;
  normalizeRows(fixedSphere);
  if (countFlipped(fixedSphere, mesh.F, orientation) > 0) return false;
  // Kept only where it clearly helps: when steps 3-5 left the north nearly
  // conformal already, the fix would only move vertices by discretisation
  // noise (and break exact correspondences such as a copy onto itself).
  const double before = evaluateMap(mesh, S).angleDistortionMean, after = evaluateMap(mesh, fixedSphere).angleDistortionMean;
  if (!(after < 0.99 * before)) return false;
  S = std::move(fixedSphere);
  return true;
}


// The landmark term of eq. 13 (without gamma) for a flow's end: squared
// chord distances to the targets.
double landmarkCost(const LandmarkFlowResult& f) {
  double sum = 0.0;
  for (double angle : f.remainingPerLandmark) sum += std::pow(2.0 * std::sin(0.5 * angle), 2);
  return sum;
}

// After the landmark flow: its map is bijective, but its distortion comes
// from the shape of the flow's bumps; Beltrami relaxation in the plane with
// the landmarks and the pinned vertices held spreads it. The flow moved the
// sphere near the pole too, so the plane is re-centred on the north face
// (a rotation: conformal, no change in distortion). Kept only when fold-free
// and lower in mean angle distortion.
void relaxAfterFlow(const TriMesh& mesh, const PlaneProblem& p, int north, Matrix3Xr& S, const FlashOptions& o,
                    FlashResult& r) {
  const Eigen::Matrix3d Q = rotationToNorth(poleDirection(S, mesh.F, north, p.orientation));
  const Eigen::VectorXcd z = projectFromNorth(rotated(S, Q));
  // Folds are judged on the sphere only: the flow leaves slivers thinner
  // than the bend of their edges' images in the plane (great circles project
  // to circles), which the plane shows turned over though they are not.
  auto foldedFaces = [&](const Eigen::VectorXcd& c) { // p.faces skips the north face
    std::vector<int> out;
    Matrix3Xr T = sphereFromNorthPlane(c);
    normalizeRows(T);
    const Eigen::VectorXd side = sphereOrientation(T, p.sphereFaces);
    for (Eigen::Index f = 0; f < side.size(); ++f)
      if (!(side[f] * p.orientation > 0.0)) out.push_back(int(f == north ? 0 : f < north ? f : f - 1));
    return out;
  };
  if (!foldedFaces(z).empty()) {
    r.notes.push_back("no relaxation after the flow: its map, re-centred, turns faces over");
    return;
  }
  std::vector<int> heldIds = p.boundary;
  heldIds.insert(heldIds.end(), p.landmarks.begin(), p.landmarks.end());
  BeltramiRelaxationOptions ro;
  ro.backend = o.backend, ro.factorReuse = o.factorReuse, ro.muBound = o.muBound;
  const BeltramiRelaxationResult rel = relaxBeltrami(p.domain, p.faces, heldIds, z, foldedFaces, ro);
  add(r.solves, rel.stats);
  if (rel.kept == 0) {
    r.notes.push_back("relaxation after the flow: no fold-free gain (" + std::to_string(rel.solves) + " solves)");
    return;
  }
  Matrix3Xr relaxed = rotated(sphereFromNorthPlane(rel.map), Q.transpose());
  normalizeRows(relaxed);
  r.relaxedAngleBefore = evaluateMap(mesh, S).angleDistortionMean;
  const double after = evaluateMap(mesh, relaxed).angleDistortionMean;
  const bool keep = after < r.relaxedAngleBefore && countFlipped(relaxed, mesh.F, p.orientation) == 0;
  r.relaxedAngleAfter = keep ? after : r.relaxedAngleBefore;
  r.notes.push_back("relaxation after the flow: mean angle distortion " + std::to_string(r.relaxedAngleBefore) + " -> " +
                    std::to_string(after) + " deg (" + std::to_string(rel.kept) + " of " + std::to_string(rel.solves) +
                    " solves kept)" + (keep ? "" : ", not kept"));
  if (keep) S = std::move(relaxed);
}

// The landmarks the map does not meet (beyond 1 % of the mean edge), how far
// they are, and why they could not be met, for FlashResult::warnings.
std::string unmetWarning(const FlashResult& r, double gamma) {
  std::string list;
  for (size_t i = 0; i < r.unmetLandmarks.size(); ++i) {
    const double chord = r.unmetLandmarks[i].distance;
    char item[160];
    std::snprintf(item, sizeof item, "%s%d (%.1f deg from its target, %.1f mean edges)", i ? ", " : "",
                  r.unmetLandmarks[i].index + 1, 2.0 * std::asin(std::min(1.0, 0.5 * chord)) * 180.0 / M_PI,
                  chord / r.after.meanEdgeLength);
    list += item;
  }
  std::string why = r.closestFoldFree ? "they cannot all be met without folding the map; the closest fold-free map is returned"
                                      : "soft landmarks at gamma = " + std::to_string(gamma).substr(0, 6);
  if (!r.leftOutLandmarks.empty()) {
    std::string out;
    for (int i : r.leftOutLandmarks) out += (out.empty() ? "" : ", ") + std::to_string(i + 1);
    why = "they cannot all be met without folding the map; the closest fold-free map is returned, with " +
          std::string(r.leftOutLandmarks.size() > 1 ? "landmarks " : "landmark ") + out +
          " left out (the fewest that make the others lie in the same order on the two surfaces) and the others met";
  }
  return "landmarks not met (" + why + "): " + list + " (landmark numbers in the order given)" +
         crossedMessage(r.crossedTriangles);
}
} // namespace

FlashResult flashMapWith(const TriMesh& source, const Matrix3Xr& sourceSphere, const std::vector<int>& landmarks,
                         const Matrix3Xr& targetsIn, const FlashOptions& o, Progress& progress, bool mayLeaveOut);

// FLASH on the landmarks that lie in the same order on both spheres, the
// others left out; as a map of every landmark (their mismatch, unmet list,
// warning). Nothing when no such subset exists or its map is not fold-free
// with the kept landmarks met.
std::optional<FlashResult> leaveOutFlash(const TriMesh& source, const Matrix3Xr& sourceSphere, const std::vector<int>& landmarks,
                                         const Matrix3Xr& targets, const std::vector<int>& out, const FlashOptions& o,
                                         Progress& progress) {
  std::vector<int> keptLandmarks, keptRows;
  for (int i = 0; i < int(landmarks.size()); ++i)
    if (std::find(out.begin(), out.end(), i) == out.end()) keptLandmarks.push_back(landmarks[size_t(i)]), keptRows.push_back(i);
  FlashResult sub;
  try {
    sub = flashMapWith(source, sourceSphere, keptLandmarks, rowsOf(targets, keptRows), o, progress, false);
  } catch (const std::exception&) { // e.g. a kept landmark next to the pole: no candidate
    return std::nullopt;
  }
  if (sub.flippedTriangles > 0 || !sub.unmetLandmarks.empty()) return std::nullopt;
  sub.leftOutLandmarks = out;
  return sub;
}

FlashResult flashMap(const TriMesh& source, const Matrix3Xr& sourceSphere, const std::vector<int>& landmarks,
                     const Matrix3Xr& targetsIn, const FlashOptions& o, Progress& progress) {
  return flashMapWith(source, sourceSphere, landmarks, targetsIn, o, progress, true);
}

FlashResult flashMapWith(const TriMesh& source, const Matrix3Xr& sourceSphere, const std::vector<int>& landmarks,
                         const Matrix3Xr& targetsIn, const FlashOptions& o, Progress& progress, bool mayLeaveOut) {
  const auto start = Clock::now();
  validate(source, sourceSphere, landmarks, targetsIn);
  Matrix3Xr targets = targetsIn;
  normalizeRows(targets);
  FlashResult r;
  double last = threadCpuSeconds();
  auto stage = [&](const char* name) {
    const double now = threadCpuSeconds();
    r.stageCpuSeconds.emplace_back(name, now - last);
    last = now;
  };
  const double orientation = surfaceOrientationSign(source.V, source.F);
  r.before = landmarkMismatch(sourceSphere, source.F, landmarks, targets);

  // 1. a frame with the north pole away from the landmarks of both spheres
  Eigen::Matrix3d R = rotationToNorth(farthestDirection(withRows(targets, rowsOf(sourceSphere, landmarks))));
  Matrix3Xr targetsR = rotated(targets, R);

  // 2. least-squares Möbius (or similarity) alignment
  progress.report(0.05, "aligning landmarks");
  Matrix3Xr aligned = alignLandmarks(rotated(sourceSphere, R), landmarks, targetsR, o, r.notes);
  r.afterSimilarity = landmarkMismatch(aligned, source.F, landmarks, targetsR);

  PlaneFrame frame = planeFrame(aligned, targetsR, source.F, orientation);
  if (firstPinnedLandmark(frame, landmarks) >= 0) {
    // The alignment moved a landmark next to the pole of step 1 (a large
    // Möbius part, inconsistent landmarks): choose the pole again, away from
    // the aligned landmarks and the targets.
    const Eigen::Matrix3d R1 = rotationToNorth(farthestDirection(withRows(rowsOf(aligned, landmarks), targetsR)));
    frame = planeFrame(rotated(aligned, R1), rotated(targetsR, R1), source.F, orientation);
    frame.rotation = frame.rotation * R1;
    r.notes.push_back("pole moved away from the aligned landmarks");
  }
  if (const int v = firstPinnedLandmark(frame, landmarks); v >= 0) {
    // The alignment crowded the sphere (its scale is large: the north face,
    // and the cap held around it, cover the landmarks), or they surround the
    // pole. Poles farther from them first, then the alignment by a rotation
    // only (an isometry), which leaves the rest to steps 3-5 and, where they
    // cannot meet the landmarks, the closest fold-free map.
    std::optional<PlaneFrame> away = frameAwayFromLandmarks(aligned, targetsR, landmarks, source.F, orientation);
    if (!away) {
      const Matrix3Xr start = rotated(sourceSphere, R);
      const Matrix3Xr rigid = rotated(start, bestRotation(rowsOf(start, landmarks), targetsR));
      away = frameAwayFromLandmarks(rigid, targetsR, landmarks, source.F, orientation);
      if (away) {
        aligned = rigid;
        r.afterSimilarity = landmarkMismatch(aligned, source.F, landmarks, targetsR);
        r.notes.push_back("landmarks aligned by a rotation only: the Möbius/similarity alignment put landmark at vertex " +
                          std::to_string(v) + " in the region held fixed around the pole");
      }
    } else {
      r.notes.push_back("pole moved to the largest cap free of landmarks and targets");
    }
    if (!away)
      throw std::invalid_argument("FLASH: landmark at vertex " + std::to_string(v) +
                                  " lies next to the pole of the aligned map, where the map is held fixed, in every frame "
                                  "tried; the landmarks surround the whole sphere or do not correspond (check their labels)");
    frame = std::move(*away);
  }
  R = frame.rotation * R;
  // Landmark triangles in opposite order on the two spheres: a Beltrami
  // solve with the landmarks held cannot turn them over, only the flow can.
  const std::vector<std::array<int, 3>> crossed = crossedLandmarks(rowsOf(aligned, landmarks), targetsR);
  stage("alignment");

  // 3. landmark-constrained harmonic map with the north triangle pinned
  progress.report(0.15, "landmark-constrained harmonic map");
  PlaneProblem p;
  p.domain = frame.z;
  p.faces = withoutFace(source.F, frame.north);
  p.boundary = frame.pinned;
  p.boundaryValues = gather(p.domain, p.boundary);
  p.landmarks = landmarks;
  p.lmTargets = frame.w;
  p.sphereFaces = source.F;
  p.orientation = orientation;
  const Eigen::VectorXcd harmonic = harmonicWithLandmarks(p, o.gamma, o.backend, r.solves);
  stage("harmonic");
  // 4-5. restore bijectivity, match landmarks exactly
  LoopOutcome loop;
  const bool coarseToo = o.localRepair && o.coarseToFine && o.exactLandmarks && source.vertexCount() > 2 * o.coarseVertices;
  const LocalOutcome local =
      o.localRepair && !(coarseToo && o.coarseFirst)
          ? localRepair(p, harmonic, o, progress, r.solves, coarseToo ? size_t(std::max(0, o.coarsePatchLimit)) : 0)
          : LocalOutcome{};
  if (local.done) {
    loop.map = local.map;
    loop.initialOverlaps = local.initialOverlaps;
    loop.iterations = local.iterations;
    loop.exact = o.exactLandmarks;
    r.patches = local.patches;
    r.largestPatch = local.largestPatch;
    r.repair = "local repair";
  } else {
    std::optional<CoarseOutcome> coarse;
    if (coarseToo) {
      stage("local repair");
      coarse = coarseToFine(p, o, progress, r.solves);
      r.coarseVertices = coarse->coarseVertices;
      stage("coarse-to-fine");
    }
    if (coarse && coarse->fine.done) {
      loop.map = std::move(coarse->fine.map);
      loop.initialOverlaps = o.coarseFirst ? folds(p, harmonic) : local.initialOverlaps;
      loop.iterations = local.iterations + coarse->fine.iterations;
      loop.exact = true;
      r.patches = local.patches + coarse->fine.patches;
      r.largestPatch = std::max(local.largestPatch, coarse->fine.largestPatch);
      r.repair = "coarse-to-fine";
      r.notes.push_back(std::string(o.coarseFirst        ? ""
                                    : local.overLimit ? "local repair would need a patch over " + std::to_string(o.coarsePatchLimit) + " vertices; "
                                                      : "local repair did not succeed; ") +
                        "coarse-to-fine repair on " +
                        std::to_string(coarse->coarseVertices) + " vertices (" + std::to_string(coarse->rings) + " rings apart" +
                        (coarse->coarseLoop ? ", its whole-sphere loop" : "") + "), " +
                        std::to_string(coarse->fine.patches) + " fine patches after it");
    } else {
      if (coarse) r.notes.push_back("coarse-to-fine repair did not succeed: " + coarse->why);
      // Where only the patch limit stopped it, the local repair without the
      // limit still beats the whole-sphere loop.
      const LocalOutcome unlimited = local.overLimit ? localRepair(p, harmonic, o, progress, r.solves) : LocalOutcome{};
      if (local.overLimit) stage("local repair without the limit");
      if (unlimited.done) {
        loop.map = unlimited.map;
        loop.initialOverlaps = unlimited.initialOverlaps;
        loop.iterations = local.iterations + unlimited.iterations;
        loop.exact = true;
        r.patches = local.patches + unlimited.patches;
        r.largestPatch = std::max(local.largestPatch, unlimited.largestPatch);
        r.repair = "local repair over the patch limit";
        r.notes.push_back("local repair with patches over the limit of " + std::to_string(o.coarsePatchLimit) + " vertices");
      } else if (o.crossedToFlow && o.localRepair && o.exactLandmarks && !crossed.empty()) {
        // The whole-sphere loop would fail as the local (and coarse) repair
        // did, at the cost of most of the time (measured: docs/mapping.md
        // "Session 10"): straight to the landmark flow. (Not before those
        // repairs: nearly collinear corresponding landmarks make spurious
        // turned-over triangles, which the coarse repair solves.)
        if (!coarseToo) stage("local repair");
        loop.map = harmonic;
        loop.initialOverlaps = local.initialOverlaps;
        loop.overlaps = std::max(1, local.initialOverlaps);
        r.repair = "none";
        r.notes.push_back("local repair did not succeed and " + std::to_string(crossed.size()) +
                          " landmark triangles lie in opposite order on the two spheres: the landmark flow next (no "
                          "whole-sphere loop)");
      } else {
        if (o.localRepair) r.notes.push_back("local repair did not succeed; bijectivity loop on the whole sphere");
        if (!coarseToo) stage("local repair");
        loop = bijectivityLoop(p, harmonic, o, progress, r.solves);
        stage("whole-sphere loop");
        r.repair = loop.overlaps == 0 ? "whole-sphere loop" : "none";
      }
    }
  }
  // Last resort when the loop left folds (or soft landmarks, when asked): from the last
  // bijective map (the loop's, else the aligned conformal map) the
  // landmarks flow to their targets on the sphere (LandmarkFlow.h).
  // (The loop's soft map is nearer the targets but already distorted; the
  // conformal map is tried second.)
  std::optional<Matrix3Xr> flowed;
  std::optional<LandmarkFlowResult> closest; // of the flows that stopped short, the one nearest the targets (eq. 13's landmark term)
  if (o.exactLandmarks && (loop.overlaps > 0 || (o.flowSoftLandmarks && !loop.exact))) {
    Matrix3Xr to = sphereFromNorthPlane(p.lmTargets);
    normalizeRows(to);
    std::vector<const Eigen::VectorXcd*> starts{&p.domain};
    if (loop.overlaps == 0) starts.insert(starts.begin(), &loop.map);
    for (const Eigen::VectorXcd* start : starts) {
      Matrix3Xr from = sphereFromNorthPlane(*start);
      normalizeRows(from);
      if (countFlipped(from, source.F, orientation) > 0) continue;
      Progress flowProgress = progress.sub(0.8, 0.85);
      // First with steps bounded by the field's sampled strain (a few dozen
      // steps where the analytic bound takes thousands); where that does
      // not arrive, the flows as before session 10, whose smaller steps
      // release fewer landmarks on the real pairs (docs/mapping.md "Session 10").
      LandmarkFlowOptions sampled;
      sampled.sampledLipschitz = true, sampled.maxStrain = 0.2;
      LandmarkFlowResult f = flowLandmarks(source.F, orientation, from, landmarks, to, sampled, flowProgress);
      r.flowSteps += f.steps;
      stage("flow, sampled strain");
      if (!f.reached) {
        f = flowLandmarks(source.F, orientation, std::move(from), landmarks, to, {}, flowProgress);
        r.flowSteps += f.steps;
        stage("flow");
      }
      if (!f.reached && o.closestFoldFree && loop.overlaps > 0) {
        // Where it stopped, and on from there with the landmarks it is blocked at released.
        LandmarkFlowOptions release;
        release.releaseBlocked = true;
        LandmarkFlowResult g = flowLandmarks(source.F, orientation, f.sphere, landmarks, to, release, flowProgress);
        r.flowSteps += g.steps;
        stage("flow releasing landmarks");
        if (!closest || landmarkCost(f) < landmarkCost(*closest)) closest = f;
        if (landmarkCost(g) < landmarkCost(*closest)) closest = std::move(g);
      }
      const std::string what = start == &p.domain ? "from the aligned conformal map" : "from the loop's map";
      if (f.reached) {
        flowed = f.sphere;
        loop.overlaps = 0, loop.exact = true;
        r.repair = "landmark flow";
        r.notes.push_back("landmarks carried to their targets by a flow on the sphere " + what + " (" +
                          std::to_string(f.steps) + " steps, " + std::to_string(f.rejected) + " rejected)");
        break;
      }
      r.notes.push_back("the landmark flow " + what + " stopped " + std::to_string(f.remaining) + " rad short after " +
                        std::to_string(f.steps) + " steps");
    }
  }
  if (!flowed && loop.overlaps > 0 && o.closestFoldFree && mayLeaveOut && o.leaveOutCrossed) {
    // Landmark triangles in opposite order cannot all be met by a bijective
    // map; the fewest landmarks that remove them are left out and FLASH runs
    // on the rest - kept when it meets them all and leaves fewer landmarks
    // unmet than the closest flow.
    const Matrix3Xr alignedLm = rowsOf(aligned, landmarks);
    const std::vector<int> out =
        crossed.empty() ? std::vector<int>{} : consistentLeaveOut(alignedLm, targetsR);
    int closestUnmet = int(landmarks.size());
    if (closest) {
      closestUnmet = 0;
      for (double angle : closest->remainingPerLandmark)
        closestUnmet += !(2.0 * std::sin(0.5 * angle) <= 0.01 * r.before.meanEdgeLength);
    }
    if (!out.empty() && int(out.size()) < closestUnmet) {
      stage("bijectivity");
      Progress sub = progress.sub(0.85, 1.0);
      if (std::optional<FlashResult> left = leaveOutFlash(source, sourceSphere, landmarks, targets, out, o, sub)) {
        FlashResult& l = *left;
        l.before = r.before;
        l.afterSimilarity = r.afterSimilarity;
        l.after = landmarkMismatch(l.sphere, source.F, landmarks, targets);
        l.closestFoldFree = true;
        l.exactLandmarks = false; // not all of them
        l.crossedTriangles = crossed;
        l.unmetLandmarks.clear();
        for (size_t i = 0; i < landmarks.size(); ++i)
          if (const double d = (l.sphere.row(landmarks[i]) - targets.row(Eigen::Index(i))).norm(); !(d <= 0.01 * l.after.meanEdgeLength))
            l.unmetLandmarks.push_back({int(i), d});
        l.warnings.assign(1, unmetWarning(l, o.gamma));
        l.repair = "leave-out, then " + l.repair;
        r.notes.push_back("FLASH again without the landmarks left out");
        l.notes.insert(l.notes.begin(), r.notes.begin(), r.notes.end());
        add(l.solves, r.solves);
        for (auto& [name, seconds] : l.stageCpuSeconds) name = "leave-out " + name;
        l.stageCpuSeconds.insert(l.stageCpuSeconds.begin(), r.stageCpuSeconds.begin(), r.stageCpuSeconds.end());
        l.flowSteps += r.flowSteps;
        l.seconds = std::chrono::duration<double>(Clock::now() - start).count();
        return l;
      }
      r.notes.push_back("leaving landmarks out did not give a fold-free map meeting the others");
    }
  }
  if (!flowed && loop.overlaps > 0 && o.closestFoldFree) {
    // No fold-free map meets every landmark: the closest one found.
    if (closest) {
      flowed = closest->sphere;
      r.flowReleased = int(closest->released.size());
      r.repair = "closest flow";
      r.notes.push_back("the flow's map nearest the targets returned (" + std::to_string(r.flowReleased) + " landmarks released)");
    } else if (Matrix3Xr conformal = sphereFromNorthPlane(p.domain); (normalizeRows(conformal), countFlipped(conformal, source.F, orientation) == 0)) {
      flowed = std::move(conformal);
      r.flowSteps = 0; // nothing to relax: the conformal map itself
      r.repair = "aligned conformal map";
      r.notes.push_back("the aligned conformal map returned: the landmarks cannot be met without folding");
    }
    if (flowed) loop.overlaps = 0, loop.exact = false, r.closestFoldFree = true;
  }
  r.initialOverlaps = loop.initialOverlaps;
  r.iterations = loop.iterations;
  r.exactLandmarks = loop.exact;
  if (loop.continuation) r.notes.push_back("landmarks reached by continuation from the aligned conformal map");
  if (loop.overlaps > 0)
    r.notes.push_back("bijectivity loop stopped after " + std::to_string(loop.iterations) + " iterations with " +
                      std::to_string(loop.overlaps) + " folded triangles");
  const bool relax = flowed && o.relaxFlow && r.flowSteps > 0; // the flow's map (not the conformal fallback)
  Matrix3Xr S = flowed ? std::move(*flowed) : sphereFromNorthPlane(loop.map);
  normalizeRows(S);
  stage("bijectivity");

  // 6. conformality north of the landmarks
  if (o.poleFix) {
    progress.report(0.85, "north pole fix");
    r.poleFixApplied = northPoleFix(source, S, landmarks, orientation, o.backend, r.solves);
    if (!r.poleFixApplied) r.notes.push_back("north pole fix not applied (no gain in angle distortion, or it would fold)");
    stage("pole fix");
  }
  // After the pole fix, so that the relaxed map is never more distorted than
  // the flow's map with its pole fixed.
  if (relax) {
    progress.report(0.9, "relaxing the flow's map");
    relaxAfterFlow(source, p, frame.north, S, o, r);
    stage("relaxation");
  }
  r.sphere = S * R; // back to the target sphere's frame
  r.flippedTriangles = countFlipped(r.sphere, source.F, orientation);
  r.after = landmarkMismatch(r.sphere, source.F, landmarks, targets);
  r.crossedTriangles = crossed;
  for (size_t i = 0; i < landmarks.size(); ++i)
    if (const double d = (r.sphere.row(landmarks[i]) - targets.row(Eigen::Index(i))).norm(); !(d <= 0.01 * r.after.meanEdgeLength))
      r.unmetLandmarks.push_back({int(i), d});
  if (!r.unmetLandmarks.empty() && r.flippedTriangles == 0) r.warnings.push_back(unmetWarning(r, o.gamma));
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  progress.report(1.0, "FLASH done");
  if (o.requireBijective && r.flippedTriangles > 0) {
    const std::string crossed = crossedMessage(r.crossedTriangles);
    throw FoldedMapError("FLASH could not make the map bijective: " + std::to_string(r.flippedTriangles) +
                             " triangles stay folded after " + std::to_string(r.iterations) + " iterations" +
                             (crossed.empty() ? "; try fewer or more consistent landmarks, or a smaller --gamma" : crossed),
                         r.flippedTriangles);
  }
  return r;
}

} // namespace hepatica
