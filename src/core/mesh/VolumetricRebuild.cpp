#include "mesh/VolumetricRebuild.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <utility>
#include <vector>

#include <vtkGenericCell.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStaticCellLocator.h>

#include "mesh/LabelSurface.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

namespace {

struct Grid {
  std::array<double, 3> origin{};
  double h = 1;
  std::array<int, 3> dims{};
  size_t size() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  size_t index(int i, int j, int k) const { return (size_t(k) * dims[1] + j) * dims[0] + i; }
};

double meanEdgeLength(const TriangleSoup& soup) {
  double sum = 0;
  for (const auto& t : soup.triangles)
    for (int e = 0; e < 3; ++e) {
      const auto &p = soup.points[size_t(t[e])], &q = soup.points[size_t(t[(e + 1) % 3])];
      sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    }
  return soup.triangles.empty() ? 0 : sum / (3.0 * double(soup.triangles.size()));
}

/// Voxel size from the edge length, capped, then coarsened to the voxel
/// budget; `pad` voxels of outside all round (the closing needs room).
Grid gridAround(const TriangleSoup& soup, const VolumetricRebuildOptions& o, int pad) {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : soup.points)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  Grid g;
  g.h = meanEdgeLength(soup) / std::max(1.0, o.voxelsPerEdge);
  if (o.maxVoxelSize > 0) g.h = std::min(g.h, o.maxVoxelSize);
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(g.h > 0)) g.h = extent / 128;
  auto count = [&](double h) {
    double n = 1;
    for (int k = 0; k < 3; ++k) n *= std::ceil((hi[k] - lo[k]) / h) + 2 * pad + 1;
    return n;
  };
  while (count(g.h) > double(std::max<size_t>(o.maxVoxels, 1000))) g.h *= 1.1;
  for (int k = 0; k < 3; ++k) {
    g.origin[k] = lo[k] - pad * g.h;
    g.dims[k] = int(std::ceil((hi[k] - lo[k]) / g.h)) + 2 * pad + 1;
  }
  return g;
}

/// Adds 1 to votes[v] where the winding number along +axis rays through the
/// voxel centres' columns is >= 1: the union of overlapping folds (parity
/// would cancel them). Column centres are offset by irrational fractions of
/// a voxel so rays miss edges and vertices.
void voteAlongAxis(const TriangleSoup& soup, const Grid& g, int axis, std::vector<std::uint8_t>& votes) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3; // (u, v, axis) is right-handed
  const double ju = 1e-4 * std::sqrt(2.0), jv = 1e-4 * std::sqrt(3.0);
  std::vector<std::vector<std::pair<double, int>>> columns(size_t(g.dims[u]) * g.dims[v]);
  for (const auto& t : soup.triangles) {
    const auto &a = soup.points[size_t(t[0])], &b = soup.points[size_t(t[1])], &c = soup.points[size_t(t[2])];
    const double det = (b[u] - a[u]) * (c[v] - a[v]) - (c[u] - a[u]) * (b[v] - a[v]);
    if (det == 0) continue; // seen edge-on: no ray crosses it
    const int sign = det > 0 ? -1 : 1; // facing +axis: a ray going +axis leaves through it
    const int i0 = std::max(0, int(std::floor((std::min({a[u], b[u], c[u]}) - g.origin[u]) / g.h)));
    const int i1 = std::min(g.dims[u] - 1, int(std::ceil((std::max({a[u], b[u], c[u]}) - g.origin[u]) / g.h)));
    const int j0 = std::max(0, int(std::floor((std::min({a[v], b[v], c[v]}) - g.origin[v]) / g.h)));
    const int j1 = std::min(g.dims[v] - 1, int(std::ceil((std::max({a[v], b[v], c[v]}) - g.origin[v]) / g.h)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = g.origin[u] + (i + ju) * g.h, y = g.origin[v] + (j + jv) * g.h;
        const double wa = ((b[u] - x) * (c[v] - y) - (c[u] - x) * (b[v] - y)) / det;
        const double wb = ((c[u] - x) * (a[v] - y) - (a[u] - x) * (c[v] - y)) / det;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        columns[size_t(j) * g.dims[u] + i].push_back({wa * a[axis] + wb * b[axis] + wc * c[axis], sign});
      }
  }
  for (int j = 0; j < g.dims[v]; ++j)
    for (int i = 0; i < g.dims[u]; ++i) {
      auto& hits = columns[size_t(j) * g.dims[u] + i];
      if (hits.empty()) continue;
      std::sort(hits.begin(), hits.end());
      int winding = 0;
      size_t next = 0;
      std::array<int, 3> at{};
      at[u] = i, at[v] = j;
      for (int k = 0; k < g.dims[axis]; ++k) {
        const double z = g.origin[axis] + k * g.h;
        while (next < hits.size() && hits[next].first < z) winding += hits[next++].second;
        at[axis] = k;
        if (winding >= 1) ++votes[g.index(at[0], at[1], at[2])];
      }
    }
}

/// 6-connected flood fill from `seeds` over voxels equal to `value`; marks
/// them in `label` with `id` and returns how many.
size_t flood(const Grid& g, const std::vector<std::uint8_t>& mask, std::uint8_t value, std::vector<std::int32_t>& label,
             std::int32_t id, std::vector<size_t> seeds) {
  std::deque<size_t> queue;
  for (size_t s : seeds)
    if (mask[s] == value && label[s] == 0) label[s] = id, queue.push_back(s);
  const size_t nx = size_t(g.dims[0]), nxy = nx * size_t(g.dims[1]);
  size_t count = 0;
  while (!queue.empty()) {
    const size_t s = queue.front();
    queue.pop_front();
    ++count;
    const size_t i = s % nx, j = (s / nx) % size_t(g.dims[1]), k = s / nxy;
    const size_t neighbours[6] = {i > 0 ? s - 1 : s, i + 1 < nx ? s + 1 : s, j > 0 ? s - nx : s,
                                  j + 1 < size_t(g.dims[1]) ? s + nx : s, k > 0 ? s - nxy : s,
                                  k + 1 < size_t(g.dims[2]) ? s + nxy : s};
    for (size_t t : neighbours)
      if (mask[t] == value && label[t] == 0) label[t] = id, queue.push_back(t);
  }
  return count;
}

/// Keeps the largest 6-connected inside piece.
void keepLargestPiece(const Grid& g, std::vector<std::uint8_t>& mask, VolumetricRebuildReport& r) {
  std::vector<std::int32_t> label(mask.size(), 0);
  std::int32_t id = 0, best = 0;
  size_t bestSize = 0;
  for (size_t s = 0; s < mask.size(); ++s)
    if (mask[s] && label[s] == 0) {
      const size_t n = flood(g, mask, 1, label, ++id, {s});
      if (n > bestSize) bestSize = n, best = id;
    }
  r.pieces = size_t(id);
  for (size_t s = 0; s < mask.size(); ++s)
    if (mask[s] && label[s] != best) mask[s] = 0, ++r.droppedVoxels;
}

/// Outside voxels the grid border cannot reach become inside.
void fillCavities(const Grid& g, std::vector<std::uint8_t>& mask, VolumetricRebuildReport& r) {
  std::vector<std::int32_t> label(mask.size(), 0);
  std::vector<size_t> border;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        if (i == 0 || j == 0 || k == 0 || i == g.dims[0] - 1 || j == g.dims[1] - 1 || k == g.dims[2] - 1)
          border.push_back(g.index(i, j, k));
  flood(g, mask, 0, label, 1, border);
  for (size_t s = 0; s < mask.size(); ++s)
    if (!mask[s] && label[s] == 0) mask[s] = 1, ++r.filledCavityVoxels;
}

/// Dilation (any) or erosion (all) over a window of 2r+1 voxels along one
/// axis, by a running count.
void windowAlongAxis(const Grid& g, std::vector<std::uint8_t>& mask, int axis, int r, bool dilate) {
  const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(g.dims[0]) : size_t(g.dims[0]) * g.dims[1];
  const int n = g.dims[axis], width = 2 * r + 1;
  std::vector<std::uint8_t> line(static_cast<size_t>(n));
  for (size_t s = 0; s < mask.size(); ++s) {
    if ((s / stride) % size_t(n) != 0) continue; // one pass per line, from its first voxel
    for (int k = 0; k < n; ++k) line[size_t(k)] = mask[s + size_t(k) * stride];
    int count = 0;
    for (int k = 0; k < std::min(r, n); ++k) count += line[size_t(k)];
    for (int k = 0; k < n; ++k) {
      if (k + r < n) count += line[size_t(k + r)];
      if (k - r - 1 >= 0) count -= line[size_t(k - r - 1)];
      mask[s + size_t(k) * stride] = dilate ? count > 0 : count == width;
    }
  }
}

void close(const Grid& g, std::vector<std::uint8_t>& mask, int r, VolumetricRebuildReport& report) {
  const size_t before = size_t(std::count(mask.begin(), mask.end(), 1));
  for (int a = 0; a < 3; ++a) windowAlongAxis(g, mask, a, r, true);
  for (int a = 0; a < 3; ++a) windowAlongAxis(g, mask, a, r, false);
  const size_t after = size_t(std::count(mask.begin(), mask.end(), 1));
  report.closedVoxels = after > before ? after - before : 0;
}

vtkSmartPointer<vtkImageData> imageOf(const Grid& g, const std::vector<std::uint8_t>& mask) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(g.dims.data());
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::copy(mask.begin(), mask.end(), static_cast<std::uint8_t*>(image->GetScalarPointer()));
  return image;
}

} // namespace

TriangleSoup volumetricRebuild(const TriangleSoup& input, const VolumetricRebuildOptions& options,
                               VolumetricRebuildReport& report, Progress& progress) {
  progress.report(0.0, "voxelising");
  // Outward overall (the winding numbers count outward faces as +1 on entry);
  // orienting a self-intersecting surface "to bound a volume" may leave it inward.
  TriangleSoup surface = input;
  if (signedVolume(surface) < 0)
    for (auto& t : surface.triangles) std::swap(t[1], t[2]);
  Grid g = gridAround(surface, options, 3);
  const int closing = int(std::round(std::max(0.0, options.closingRadius) / g.h));
  if (closing > 0) g = gridAround(surface, options, 3 + closing);
  report.voxelSize = g.h;
  report.dims = g.dims;
  std::vector<std::uint8_t> votes(g.size(), 0);
  for (int axis = 0; axis < 3; ++axis) {
    progress.report(0.1 + 0.1 * axis, "winding numbers");
    voteAlongAxis(surface, g, axis, votes);
  }
  for (auto& v : votes) v = v >= 2;
  report.insideVoxels = size_t(std::count(votes.begin(), votes.end(), 1));
  if (report.insideVoxels == 0) throw std::invalid_argument("the voxel rebuild found no inside");
  progress.report(0.4, "keeping the largest piece");
  if (closing > 0) close(g, votes, closing, report);
  keepLargestPiece(g, votes, report);
  fillCavities(g, votes, report);
  progress.report(0.5, "surface of the voxels");
  ImageGeometry geometry;
  geometry.origin = {g.origin[0], g.origin[1], g.origin[2]};
  geometry.spacing = {g.h, g.h, g.h};
  LabelSurfaceOptions surfaceOptions;
  surfaceOptions.computeNormals = false;
  surfaceOptions.targetVertices = options.targetVertices;
  Progress sub = progress.sub(0.5, 1.0);
  return soupFromPolyData(surfaceFromMask(imageOf(g, votes), geometry, surfaceOptions, sub));
}

namespace {

void distancesOnto(const TriangleSoup& from, vtkPolyData* onto, double& mean, double& max) {
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(onto);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  double sum = 0;
  size_t n = 0;
  max = 0;
  auto sample = [&](const double p[3]) {
    double closest[3], d2;
    vtkIdType id;
    int sub;
    locator->FindClosestPoint(p, closest, cell, id, sub, d2);
    const double d = std::sqrt(d2);
    sum += d, ++n, max = std::max(max, d);
  };
  std::vector<char> used(from.points.size(), 0);
  for (const auto& t : from.triangles)
    for (auto i : t) used[size_t(i)] = 1;
  for (size_t i = 0; i < from.points.size(); ++i)
    if (used[i]) sample(from.points[i].data());
  for (const auto& t : from.triangles) {
    double c[3] = {0, 0, 0};
    for (auto i : t)
      for (int k = 0; k < 3; ++k) c[k] += from.points[size_t(i)][k] / 3.0;
    sample(c);
  }
  mean = n ? sum / double(n) : 0;
}

} // namespace

SurfaceDistance surfaceDistance(const TriangleSoup& a, const TriangleSoup& b) {
  SurfaceDistance d;
  distancesOnto(a, polyDataFromSoup(b), d.meanAtoB, d.maxAtoB);
  distancesOnto(b, polyDataFromSoup(a), d.meanBtoA, d.maxBtoA);
  return d;
}

} // namespace hepatica
