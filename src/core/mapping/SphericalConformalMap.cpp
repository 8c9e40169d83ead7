#include "mapping/SphericalConformalMap.h"

#include "mapping/MapQuality.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "mapping/LinearBeltramiSolver.h"
#include "mapping/MappingGeometry.h"
#include "mapping/MobiusNormalization.h"

namespace hepatica {

int mostRegularFace(const TriMesh& mesh) {
  Eigen::VectorXd score = Eigen::VectorXd::Constant(mesh.faceCount(), std::numeric_limits<double>::infinity());
  for (int f = 0; f < mesh.faceCount(); ++f) {
    double e[3];
    for (int k = 0; k < 3; ++k) e[k] = (mesh.V.row(mesh.F(f, (k + 1) % 3)) - mesh.V.row(mesh.F(f, (k + 2) % 3))).norm();
    const double sum = e[0] + e[1] + e[2];
    if (sum > 0) score[f] = std::abs(e[0] / sum - 1.0 / 3) + std::abs(e[1] / sum - 1.0 / 3) + std::abs(e[2] / sum - 1.0 / 3);
  }
  // The first face within rounding of the best: a rotated or scaled copy of
  // a mesh (many near-ties on regular meshes) gets the same puncture.
  const double best = score.minCoeff();
  for (int f = 0; f < mesh.faceCount(); ++f)
    if (score[f] <= best + 1e-9 * (1.0 + best)) return f;
  return 0;
}

namespace {

using Clock = std::chrono::steady_clock;

void requireSaneGeometry(const TriMesh& mesh) {
  if (!mesh.V.allFinite()) throw std::invalid_argument("mesh has non-finite vertex coordinates");
  const Eigen::VectorXd area = faceAreas(mesh.V, mesh.F);
  const double h = meanEdgeLength(mesh.V, mesh.F);
  const Eigen::Index degenerate = (area.array() <= 1e-14 * h * h).count();
  if (degenerate > 0)
    throw std::invalid_argument("mesh has " + std::to_string(degenerate) +
                                " degenerate (zero-area) triangles; repair it first (hepatica-cli surface --repair)");
}

// Planar positions of the puncture triangle with its shape: p1 at 0, p2 at 1,
// p3 above (or below, for an inward-oriented mesh, so that the map keeps the
// surface's orientation).
Eigen::VectorXcd pinnedPositions(const TriMesh& mesh, int face, double orientation) {
  const Eigen::Vector3d p1 = mesh.V.row(mesh.F(face, 0)), p2 = mesh.V.row(mesh.F(face, 1)), p3 = mesh.V.row(mesh.F(face, 2));
  const Eigen::Vector3d a = p2 - p1, b = p3 - p1;
  const double scale = 1.0 / a.norm();
  const double x3 = a.dot(b) / a.norm() * scale, y3 = a.cross(b).norm() / a.norm() * scale;
  Eigen::VectorXcd z(3);
  z << Complex(0, 0), Complex(1, 0), Complex(x3, orientation * y3);
  return z;
}

/// Rows (x, y) of a two-column solution as complex numbers.
Eigen::VectorXcd complexRows(const Eigen::MatrixXd& x) {
  Eigen::VectorXcd z(x.rows());
  for (Eigen::Index v = 0; v < x.rows(); ++v) z[v] = Complex(x(v, 0), x(v, 1));
  return z;
}

Eigen::VectorXcd harmonicToPlane(const TriMesh& mesh, int face, double orientation, ConstrainedSystem& system,
                                 const ElementMatrices& elements) {
  const std::vector<int> pinned{mesh.F(face, 0), mesh.F(face, 1), mesh.F(face, 2)};
  system.setConstrained(pinned);
  if (!system.factorize(elements))
    throw std::invalid_argument("the cotangent Laplacian is not positive definite (degenerate triangles?); "
                                "repair the mesh first (hepatica-cli surface --repair)");
  const Eigen::VectorXcd pin = pinnedPositions(mesh, face, orientation);
  Eigen::MatrixXd values(3, 2);
  for (int k = 0; k < 3; ++k) {
    // The system keeps its constrained vertices sorted.
    const int row = int(std::find(system.constrained().begin(), system.constrained().end(), pinned[k]) - system.constrained().begin());
    values.row(row) << pin[k].real(), pin[k].imag();
  }
  const Eigen::VectorXcd z = complexRows(system.solve(values));
  return z.array() - z.mean();
}

double meanPlanarEdge(const Eigen::VectorXcd& z, const Faces& F, int f) {
  return (std::abs(z[F(f, 0)] - z[F(f, 1)]) + std::abs(z[F(f, 1)] - z[F(f, 2)]) + std::abs(z[F(f, 2)] - z[F(f, 0)])) / 3.0;
}

/// Raises every edge weight cot(alpha) + cot(beta) below `floor` to it, by
/// setting the edge's entry in both its faces' elements (the entry of an
/// element is -cot/2 of the angle opposite the edge) and the diagonals to
/// the rows' negative sums: the assembled matrix is then a graph Laplacian
/// with positive weights, whose map of the punctured mesh onto the
/// puncture's (convex) triangle is an embedding (Tutte, Floater 2003). The
/// cotangent weights are negative across edges whose opposite angles sum
/// beyond pi, the obtuse triangles of sharp creases, and the map folds
/// there. Returns how many edges were raised.
int raiseEdgeWeights(const Faces& F, ElementMatrices& K, double floor) {
  // Slots 3, 4, 5 hold the corner pairs (1,0), (2,1), (2,0): edges 0-1, 1-2, 2-0.
  static constexpr int kSlot[3] = {3, 4, 5};
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, int>>> edges;
  edges.reserve(size_t(F.rows()) * 2);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = std::uint32_t(F(f, k)), b = std::uint32_t(F(f, (k + 1) % 3));
      edges[a < b ? (a << 32 | b) : (b << 32 | a)].emplace_back(f, kSlot[k]);
    }
  std::vector<char> touched(size_t(F.rows()), 0);
  int raised = 0;
  for (auto& [key, slots] : edges) {
    double entry = 0;
    for (auto [f, slot] : slots) entry += K(f, slot);
    if (-2.0 * entry >= floor) continue;
    ++raised;
    for (auto [f, slot] : slots) K(f, slot) = -floor / (2.0 * double(slots.size())), touched[size_t(f)] = 1;
  }
  for (int f = 0; f < F.rows(); ++f)
    if (touched[size_t(f)]) {
      K(f, 0) = -(K(f, 3) + K(f, 5));
      K(f, 1) = -(K(f, 3) + K(f, 4));
      K(f, 2) = -(K(f, 4) + K(f, 5));
    }
  return raised;
}

// Scale the plane so that the triangles at both poles end up the same size
// on the sphere (otherwise the south is crowded).
void balancePoles(Eigen::VectorXcd& z, const Faces& F, int puncture) {
  int south = -1;
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (f == puncture) continue;
    const double s = std::abs(z[F(f, 0)]) + std::abs(z[F(f, 1)]) + std::abs(z[F(f, 2)]);
    if (s < best) best = s, south = int(f);
  }
  const Eigen::VectorXcd w = projectFromSouth(sphereFromNorthPlane(z));
  const double north = meanPlanarEdge(z, F, puncture), southSize = meanPlanarEdge(w, F, south);
  if (north > 0 && southSize > 0 && std::isfinite(southSize)) z *= std::sqrt(southSize / north);
}

} // namespace

std::vector<int> southernmostVertices(const Matrix3Xr& sphere, int count) {
  std::vector<int> order(size_t(sphere.rows()));
  std::iota(order.begin(), order.end(), 0);
  count = std::clamp(count, 0, int(order.size()));
  std::nth_element(order.begin(), order.begin() + count - (count > 0), order.end(),
                   [&](int a, int b) { return sphere(a, 2) < sphere(b, 2); });
  order.resize(size_t(count));
  return order;
}

namespace {

/// The linear Beltrami solve of the pole fix on a system whose constrained
/// set is the fixed vertices: the map conformal to the surface with them
/// held at their south-pole projection. Empty when the solve degenerates.
Matrix3Xr poleFixOn(ConstrainedSystem& system, const TriMesh& mesh, const Matrix3Xr& sphere) {
  const Eigen::VectorXcd P = projectFromSouth(sphere);
  if (!system.factorize(beltramiElements(P, mesh.F, beltramiCoefficient(P, mesh.F, mesh.V)))) return {};
  const std::vector<int>& fixed = system.constrained(); // sorted, as solve() takes the values
  Eigen::MatrixXd values(Eigen::Index(fixed.size()), 2);
  for (size_t i = 0; i < fixed.size(); ++i) values.row(Eigen::Index(i)) << P[fixed[i]].real(), P[fixed[i]].imag();
  const Eigen::VectorXcd z = complexRows(system.solve(values));
  if (!allFinite(z)) return {};
  return sphereFromSouthPlane(z);
}

} // namespace

Matrix3Xr fixNorthDistortion(const TriMesh& mesh, const Matrix3Xr& sphere, const std::vector<int>& fixed,
                             SparseBackend backend) {
  ConstrainedSystem system(mesh.vertexCount(), mesh.F, fixed, backend);
  return poleFixOn(system, mesh, sphere);
}

Matrix3Xr fixNorthDistortion(const TriMesh& mesh, const Matrix3Xr& sphere, const std::vector<int>& fixed,
                             ConstrainedSystem& system) {
  system.setConstrained(fixed);
  return poleFixOn(system, mesh, sphere);
}

namespace {

/// The harmonic map of the punctured mesh, balanced and projected to the sphere.
Matrix3Xr harmonicSphere(const TriMesh& mesh, int puncture, double orientation, ConstrainedSystem& system,
                         const ElementMatrices& elements) {
  Eigen::VectorXcd z = harmonicToPlane(mesh, puncture, orientation, system, elements);
  balancePoles(z, mesh.F, puncture);
  Matrix3Xr sphere = sphereFromNorthPlane(z);
  if (!sphere.allFinite())
    throw std::runtime_error("harmonic map failed (non-finite coordinates); the mesh is probably badly "
                             "triangulated: repair or remesh it (hepatica-cli surface --repair)");
  return sphere;
}

void retryWithPositiveWeights(const TriMesh& mesh, const SphericalConformalOptions& options, ConstrainedSystem& system,
                              const ElementMatrices& cotangent, SphericalConformalResult& r) {
  ElementMatrices raised = cotangent;
  const int edges = raiseEdgeWeights(mesh.F, raised, options.minEdgeWeight);
  if (edges == 0) return;
  Matrix3Xr sphere = harmonicSphere(mesh, r.punctureFace, r.orientation, system, raised);
  const int flips = countFlipped(sphere, mesh.F, r.orientation);
  r.notes.push_back("the cotangent harmonic map folded " + std::to_string(r.harmonicFlips) + " triangles; with the " +
                    std::to_string(edges) + " edge weights below " + std::to_string(options.minEdgeWeight).substr(0, 5) +
                    " raised to it: " + std::to_string(flips) + (flips < r.harmonicFlips ? " (kept)" : " (not kept)"));
  if (flips >= r.harmonicFlips) return;
  r.sphere = std::move(sphere);
  r.raisedEdgeWeights = edges;
}

// The pole fix with the reference's retry (5x more fixed vertices when the
// solve degenerates); reverted when it would fold triangles.
void applyPoleFix(const TriMesh& mesh, const SphericalConformalOptions& options, ConstrainedSystem& system,
                  SphericalConformalResult& r) {
  const int before = countFlipped(r.sphere, mesh.F, r.orientation);
  int count = std::max(int(std::lround(mesh.vertexCount() * options.poleFixFraction)), 3);
  for (int attempt = 0; attempt < 2; ++attempt, count *= 5) {
    const std::vector<int> fixed = southernmostVertices(r.sphere, std::min(count, mesh.vertexCount()));
    Matrix3Xr fixedSphere = fixNorthDistortion(mesh, r.sphere, fixed, system);
    if (fixedSphere.rows() == 0 || !fixedSphere.allFinite()) {
      r.notes.push_back("pole fix degenerated with " + std::to_string(fixed.size()) + " fixed vertices");
      continue;
    }
    const int after = countFlipped(fixedSphere, mesh.F, r.orientation);
    if (after > before) {
      r.notes.push_back("pole fix with " + std::to_string(fixed.size()) + " fixed vertices would flip " +
                        std::to_string(after) + " triangles");
      continue;
    }
    r.sphere = std::move(fixedSphere);
    r.poleFixFixedVertices = int(fixed.size());
    return;
  }
  r.notes.push_back("pole fix skipped: the harmonic map is kept");
}

} // namespace

SphericalConformalResult sphericalConformalMap(const TriMesh& mesh, const SphericalConformalOptions& options,
                                               Progress& progress) {
  const auto start = Clock::now();
  SphericalConformalResult r;
  auto last = start;
  auto stage = [&](const char* name) {
    const auto now = Clock::now();
    r.stageSeconds.emplace_back(name, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  requireGenusZero(mesh);
  requireSaneGeometry(mesh);
  stage("checks");
  r.orientation = surfaceOrientationSign(mesh.V, mesh.F);
  r.punctureFace = options.punctureFace >= 0 ? options.punctureFace : mostRegularFace(mesh);
  if (r.punctureFace >= mesh.faceCount()) throw std::invalid_argument("puncture face index out of range");
  progress.report(0.05, "harmonic map to the plane");
  // One system for the harmonic map and the pole fix: the same mesh with two
  // Dirichlet sets, so the pole fix needs no second pattern, ordering,
  // analysis or factor memory (docs/mapping.md, "Session 7").
  ConstrainedSystem system(mesh.vertexCount(), mesh.F, {}, ConstrainedSystem::KeepAllVertices{}, options.backend);
  const ElementMatrices cotangent = cotangentElements(mesh.V, mesh.F);
  r.sphere = harmonicSphere(mesh, r.punctureFace, r.orientation, system, cotangent);
  stage("harmonic");
  r.harmonicFlips = countFlipped(r.sphere, mesh.F, r.orientation);
  if (r.harmonicFlips > 0 && options.positiveWeightRetry) {
    progress.report(0.3, "harmonic map with positive weights");
    retryWithPositiveWeights(mesh, options, system, cotangent, r);
    stage("positive weights");
  }
  if (options.poleFix) {
    progress.report(0.5, "fixing the distortion at the pole");
    applyPoleFix(mesh, options, system, r);
    stage("pole fix");
  }
  normalizeRows(r.sphere);
  if (options.areaNormalization) {
    progress.report(0.85, "area normalisation");
    normalizeAreaMobius(r.sphere, mesh);
    stage("area normalisation");
  }
  r.flippedTriangles = countFlipped(r.sphere, mesh.F, r.orientation);
  stage("flip check");
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  progress.report(1.0, "spherical map done");
  if (options.requireBijective && r.flippedTriangles > 0)
    throw FoldedMapError("the spherical map folds " + std::to_string(r.flippedTriangles) +
                             " triangles: the surface has slivers or a sharp crease there; smooth it before "
                             "remeshing (hepatica-cli surface --repair --smooth 20, or Smoothing 20 in the "
                             "Surface module)",
                         r.flippedTriangles);
  return r;
}

} // namespace hepatica
