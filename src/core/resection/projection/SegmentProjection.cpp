#include "resection/projection/SegmentProjection.h"

#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include "mesh/SurfaceLocator.h"
#include "scene/SegmentationNode.h"

namespace hepatica {

namespace {

/// The target's segments as one label volume: value k + 1 = segment k.
struct TargetLabels {
  Volume<uint8_t> labels;
  ImageGeometry geometry;
  std::vector<Segment> segments;
  std::vector<double> volumesML;
};

TargetLabels targetLabels(const SegmentationNode& node) {
  if (!node.hasGrid() || node.segments().empty())
    throw std::invalid_argument("target segments: the segmentation has no segments");
  if (node.segments().size() > 255) throw std::invalid_argument("target segments: more than 255 segments");
  TargetLabels t;
  int dims[3];
  node.dimensions(dims);
  t.geometry = node.geometry();
  t.labels = Volume<uint8_t>(dims[0], dims[1], dims[2], t.geometry.spacing, 0);
  t.segments = node.segments();
  for (size_t k = 0; k < t.segments.size(); ++k) {
    auto m = node.segmentMask(t.segments[k].id);
    const auto* in = static_cast<const uint8_t*>(m->GetScalarPointer());
    for (size_t v = 0; v < t.labels.size(); ++v)
      if (in[v] && !t.labels.data[v]) t.labels.data[v] = uint8_t(k + 1);
    t.volumesML.push_back(node.volumeML(t.segments[k].id));
  }
  return t;
}

/// The label at `p`, else the nearest labelled voxel within `radius` voxels, else 0.
uint8_t labelNear(const TargetLabels& t, const Eigen::Vector3d& p, int radius) {
  const Vec3 f = t.geometry.physicalToIndex({p[0], p[1], p[2]});
  const int c[3] = {int(std::lround(f[0])), int(std::lround(f[1])), int(std::lround(f[2]))};
  const Volume<uint8_t>& L = t.labels;
  if (L.contains(c[0], c[1], c[2]) && L.at(c[0], c[1], c[2])) return L.at(c[0], c[1], c[2]);
  double best = std::numeric_limits<double>::infinity();
  uint8_t label = 0;
  for (int dz = -radius; dz <= radius; ++dz)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        const int x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
        if (!L.contains(x, y, z) || !L.at(x, y, z)) continue;
        const double d = std::pow((x - f[0]) * L.spacing[0], 2) + std::pow((y - f[1]) * L.spacing[1], 2) +
                         std::pow((z - f[2]) * L.spacing[2], 2);
        if (d < best) best = d, label = L.at(x, y, z);
      }
  return label;
}

/// Nodes every `stride` source voxels over the liver's box plus one node on each side.
struct CoarseGrid {
  std::array<int, 3> origin{}, stride{}, n{};
  int index(int a, int b, int c) const { return (c * n[1] + b) * n[0] + a; }
  int count() const { return n[0] * n[1] * n[2]; }
  std::array<int, 3> voxel(int a, int b, int c) const {
    return {origin[0] + a * stride[0], origin[1] + b * stride[1], origin[2] + c * stride[2]};
  }
};

CoarseGrid coarseGrid(const PlacedMask& liver, double spacing) {
  const Box box = nonzeroBox(liver.mask, 0);
  if (box.empty()) throw std::invalid_argument("source liver label: no liver voxel");
  CoarseGrid g;
  for (int a = 0; a < 3; ++a) {
    g.stride[a] = std::max(1, int(std::lround(spacing / liver.mask.spacing[a])));
    g.origin[a] = box.lo[a] - g.stride[a];
    g.n[a] = (box.hi[a] - 1 - g.origin[a]) / g.stride[a] + 2;
  }
  return g;
}

bool insideLiver(const Mask& m, const std::array<int, 3>& v) {
  return m.contains(v[0], v[1], v[2]) && m.at(v[0], v[1], v[2]);
}

/// phi at the needed nodes: harmonic inside, the surface correspondence elsewhere.
struct HarmonicMap {
  CoarseGrid grid;
  Matrix3Xr phi; ///< one row per node (rows of unneeded nodes are unused)
  int unknowns = 0;
  int iterations = 0; ///< of the slowest CG solve
};

HarmonicMap harmonicMap(const ProjectionRoute& route, const PlacedMask& liver, double spacing, Progress& progress) {
  HarmonicMap h;
  h.grid = coarseGrid(liver, spacing);
  const CoarseGrid& g = h.grid;
  const Mask& m = liver.mask;
  std::vector<uint8_t> inside(size_t(g.count()), 0), needed(size_t(g.count()), 0);
  for (int c = 0; c < g.n[2]; ++c)
    for (int b = 0; b < g.n[1]; ++b)
      for (int a = 0; a < g.n[0]; ++a) inside[size_t(g.index(a, b, c))] = insideLiver(m, g.voxel(a, b, c));
  // Corners of the cell of every liver voxel (what the interpolation reads).
  for (int z = 0; z < m.nz; ++z)
    for (int y = 0; y < m.ny; ++y)
      for (int x = 0; x < m.nx; ++x) {
        if (!m.at(x, y, z)) continue;
        const int a = (x - g.origin[0]) / g.stride[0], b = (y - g.origin[1]) / g.stride[1], c = (z - g.origin[2]) / g.stride[2];
        for (int k = 0; k < 8; ++k) needed[size_t(g.index(a + (k & 1), b + ((k >> 1) & 1), c + ((k >> 2) & 1)))] = 1;
      }
  progress.report(0.1, "segments: boundary of the harmonic map");
  std::vector<int> unknown(size_t(g.count()), -1);
  std::vector<int> boundary;
  for (int c = 0; c < g.n[2]; ++c)
    for (int b = 0; b < g.n[1]; ++b)
      for (int a = 0; a < g.n[0]; ++a) {
        const int i = g.index(a, b, c);
        if (!needed[size_t(i)]) continue;
        bool interior = inside[size_t(i)] && a > 0 && b > 0 && c > 0 && a + 1 < g.n[0] && b + 1 < g.n[1] && c + 1 < g.n[2];
        if (interior)
          for (int i2 : {g.index(a - 1, b, c), g.index(a + 1, b, c), g.index(a, b - 1, c), g.index(a, b + 1, c),
                         g.index(a, b, c - 1), g.index(a, b, c + 1)})
            interior = interior && inside[size_t(i2)];
        if (interior) unknown[size_t(i)] = h.unknowns++;
        else boundary.push_back(i);
      }
  // Boundary nodes: phi(x) = g(c) + (x - c), c the closest source surface
  // point; the offset keeps translations exact off the surface.
  const TriMesh& surface = route.legs.back().source;
  const SurfaceLocator locator(toPolyData(surface));
  h.phi = Matrix3Xr::Zero(g.count(), 3);
  Matrix3Xr onSurface(Eigen::Index(boundary.size()), 3), offsets(Eigen::Index(boundary.size()), 3);
  double insideOff = 0;
  int insideCount = 0;
  for (size_t k = 0; k < boundary.size(); ++k) {
    const int i = boundary[k];
    const int a = i % g.n[0], b = (i / g.n[0]) % g.n[1], c = i / (g.n[0] * g.n[1]);
    const std::array<int, 3> v = g.voxel(a, b, c);
    const Vec3 x = liver.geometry.indexToPhysical({double(v[0]), double(v[1]), double(v[2])});
    const SurfacePoint sp = locator.closest(x);
    onSurface.row(Eigen::Index(k)) << sp.position[0], sp.position[1], sp.position[2];
    offsets.row(Eigen::Index(k)) << x[0] - sp.position[0], x[1] - sp.position[1], x[2] - sp.position[2];
    if (inside[size_t(i)]) insideOff += sp.distance, ++insideCount;
  }
  const double limit = 3.0 * spacing + 5.0;
  if (insideCount > 0 && insideOff / insideCount > limit)
    throw std::invalid_argument("source liver label: its border is on average " + std::to_string(insideOff / insideCount) +
                                " mm from the source surface (more than " + std::to_string(limit) +
                                " mm): the label and the surface must be the same liver in the same frame");
  progress.report(0.3, "segments: surface correspondence");
  const Matrix3Xr mapped = pullBackSourcePoints(route, onSurface) + offsets;
  for (size_t k = 0; k < boundary.size(); ++k) h.phi.row(boundary[k]) = mapped.row(Eigen::Index(k));
  if (h.unknowns == 0) return h;
  // Laplace on the unknowns: sum_a w_a (phi_n - phi_i) = 0, w_a = 1 / h_a^2.
  double w[3];
  for (int a = 0; a < 3; ++a) w[a] = 1.0 / std::pow(g.stride[a] * m.spacing[a], 2);
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(h.unknowns, 3), guess(h.unknowns, 3);
  const Eigen::RowVector3d meanShift = (mapped - onSurface - offsets).colwise().mean();
  for (int c = 1; c + 1 < g.n[2]; ++c)
    for (int b = 1; b + 1 < g.n[1]; ++b)
      for (int a = 1; a + 1 < g.n[0]; ++a) {
        const int i = g.index(a, b, c), row = unknown[size_t(i)];
        if (row < 0) continue;
        const std::array<int, 3> v = g.voxel(a, b, c);
        const Vec3 x = liver.geometry.indexToPhysical({double(v[0]), double(v[1]), double(v[2])});
        guess.row(row) = Eigen::RowVector3d(x[0], x[1], x[2]) + meanShift;
        const std::pair<int, int> nbrs[6] = {{g.index(a - 1, b, c), 0}, {g.index(a + 1, b, c), 0}, {g.index(a, b - 1, c), 1},
                                             {g.index(a, b + 1, c), 1}, {g.index(a, b, c - 1), 2}, {g.index(a, b, c + 1), 2}};
        double diag = 0;
        for (const auto& [j, axis] : nbrs) {
          diag += w[axis];
          if (unknown[size_t(j)] >= 0) triplets.emplace_back(row, unknown[size_t(j)], -w[axis]);
          else rhs.row(row) += w[axis] * h.phi.row(j);
        }
        triplets.emplace_back(row, row, diag);
      }
  Eigen::SparseMatrix<double> A(h.unknowns, h.unknowns);
  A.setFromTriplets(triplets.begin(), triplets.end());
  // Lower only: Eigen runs the Lower|Upper product on OpenMP threads, which
  // mostly spin on a shared machine (2/3 of the time when measured).
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower> cg;
  cg.setTolerance(1e-7); // relative residual; phi is in mm of ~100, so ~1e-5 mm
  cg.setMaxIterations(4000);
  cg.compute(A);
  int& iterations = h.iterations;
  for (int axis = 0; axis < 3; ++axis) {
    progress.report(0.4 + 0.15 * axis, "segments: harmonic extension");
    const Eigen::VectorXd x = cg.solveWithGuess(rhs.col(axis), guess.col(axis));
    iterations = std::max(iterations, int(cg.iterations()));
    for (int c = 0; c < g.count(); ++c)
      if (unknown[size_t(c)] >= 0) h.phi(c, axis) = x[unknown[size_t(c)]];
  }
  return h;
}

Eigen::Vector3d interpolate(const HarmonicMap& h, int x, int y, int z) {
  const CoarseGrid& g = h.grid;
  const int v[3] = {x, y, z};
  int cell[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    cell[a] = (v[a] - g.origin[a]) / g.stride[a];
    t[a] = double(v[a] - g.origin[a] - cell[a] * g.stride[a]) / g.stride[a];
  }
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int k = 0; k < 8; ++k) {
    const int d[3] = {k & 1, (k >> 1) & 1, (k >> 2) & 1};
    const double weight = (d[0] ? t[0] : 1 - t[0]) * (d[1] ? t[1] : 1 - t[1]) * (d[2] ? t[2] : 1 - t[2]);
    if (weight == 0) continue;
    out += weight * h.phi.row(g.index(cell[0] + d[0], cell[1] + d[1], cell[2] + d[2])).transpose();
  }
  return out;
}

/// Unlabelled liver voxels take the label of the nearest labelled one (6-connected, inside the liver).
size_t floodUnlabelled(const Mask& liver, Volume<uint8_t>& labels) {
  std::deque<size_t> queue;
  size_t unlabelled = 0;
  for (size_t v = 0; v < labels.size(); ++v) {
    if (liver.data[v] && labels.data[v]) queue.push_back(v);
    if (liver.data[v] && !labels.data[v]) ++unlabelled;
  }
  const long long step[3] = {1, labels.nx, (long long)labels.sliceSize()};
  while (!queue.empty()) {
    const size_t v = queue.front();
    queue.pop_front();
    const int x = int(v % size_t(labels.nx)), y = int((v / size_t(labels.nx)) % size_t(labels.ny)),
              z = int(v / labels.sliceSize());
    const int coord[3] = {x, y, z}, size[3] = {labels.nx, labels.ny, labels.nz};
    for (int a = 0; a < 3; ++a)
      for (int s : {-1, 1}) {
        if (coord[a] + s < 0 || coord[a] + s >= size[a]) continue;
        const size_t u = size_t((long long)v + s * step[a]);
        if (!liver.data[u] || labels.data[u]) continue;
        labels.data[u] = labels.data[v];
        queue.push_back(u);
      }
  }
  return unlabelled;
}

} // namespace

SegmentProjectionResult projectSegments(const ProjectionRoute& route, const SegmentationNode& targetSegments,
                                        const PlacedMask& sourceLiver, const SegmentProjectionOptions& options,
                                        Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (route.legs.empty()) throw std::invalid_argument("segment projection: the route has no correspondence");
  if (options.gridSpacing <= 0) throw std::invalid_argument("segment projection: grid spacing must be positive");
  const TargetLabels target = targetLabels(targetSegments);
  Progress solve = progress.sub(0.0, 0.85);
  const HarmonicMap h = harmonicMap(route, sourceLiver, options.gridSpacing, solve);
  const Mask& m = sourceLiver.mask;
  Volume<uint8_t> labels(m.nx, m.ny, m.nz, m.spacing, 0);
  SegmentProjectionResult r;
  for (int z = 0; z < m.nz; ++z) {
    if (z % 16 == 0) progress.report(0.85 + 0.1 * z / m.nz, "segments: labelling the source voxels");
    for (int y = 0; y < m.ny; ++y)
      for (int x = 0; x < m.nx; ++x)
        if (m.at(x, y, z)) labels.at(x, y, z) = labelNear(target, interpolate(h, x, y, z), options.searchVoxels);
  }
  r.outsideTargetVoxels = floodUnlabelled(m, labels);
  r.harmonicUnknowns = h.unknowns;
  r.solverIterations = h.iterations;
  std::vector<size_t> counts(target.segments.size() + 1, 0);
  for (size_t v = 0; v < labels.size(); ++v) counts[labels.data[v]] += m.data[v] ? 1 : 0;
  std::vector<Segment> segments = target.segments;
  for (size_t k = 0; k < segments.size(); ++k) {
    segments[k].labelValue = int(k + 1);
    segments[k].layer = 0;
    r.volumes.push_back({segments[k].name, double(counts[k + 1]) * sourceLiver.voxelML(), target.volumesML[k]});
    r.sourceLiverML += r.volumes.back().sourceML;
  }
  r.segments = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
  r.segments->setName(targetSegments.name().empty() ? "Projected segments" : targetSegments.name() + " (projected)");
  r.segments->setContent({imageFromMask(labels)}, segments, sourceLiver.geometry);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "segments projected");
  return r;
}

} // namespace hepatica
