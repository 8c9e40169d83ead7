#include "resection/VesselSkeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>

#include "evaluation/DistanceTransform.h"

namespace hepatica {

std::vector<std::vector<int>> VesselSkeleton::children() const {
  std::vector<std::vector<int>> c(points.size());
  for (int v = 0; v < size(); ++v)
    if (parent[v] >= 0) c[parent[v]].push_back(v);
  return c;
}

std::vector<int> VesselSkeleton::leaves() const {
  std::vector<int> count(points.size(), 0), out;
  for (int v = 0; v < size(); ++v)
    if (parent[v] >= 0) ++count[parent[v]];
  for (int v = 0; v < size(); ++v)
    if (count[v] == 0 && (v != root || size() == 1)) out.push_back(v);
  return out;
}

void VesselSkeleton::reroot(int node) {
  std::vector<std::vector<int>> adjacent(points.size());
  for (int v = 0; v < size(); ++v)
    if (parent[v] >= 0) adjacent[v].push_back(parent[v]), adjacent[parent[v]].push_back(v);
  std::fill(parent.begin(), parent.end(), -2);
  parent[node] = -1;
  std::vector<int> stack{node};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int w : adjacent[v])
      if (parent[w] == -2) parent[w] = v, stack.push_back(w);
  }
  root = node;
}

std::vector<int> VesselSkeleton::topologicalOrder() const {
  const auto c = children();
  std::vector<int> order;
  order.reserve(points.size());
  if (root < 0) return order;
  order.push_back(root);
  for (size_t i = 0; i < order.size(); ++i)
    for (int w : c[order[i]]) order.push_back(w);
  return order;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The vessel voxels as a compact graph (26-neighbourhood) with distances to the wall.
struct VoxelGraph {
  Mask mask;                    // cropped
  std::vector<int> id;          // cropped linear index -> compact id, -1 outside
  std::vector<size_t> voxel;    // compact id -> cropped linear index
  std::vector<double> wall;     // compact id -> distance to the nearest outside voxel (mm)
  struct Step { long offset; int dx, dy, dz; double length; };
  std::vector<Step> steps;

  double stepLength(int a, int b) const {
    const long d = long(voxel[a]) - long(voxel[b]);
    for (const Step& s : steps)
      if (s.offset == d) return s.length;
    return 0.0;
  }

  template <class F> void forNeighbours(int v, F&& f) const {
    const size_t lin = voxel[v];
    const int x = int(lin % mask.nx), y = int((lin / mask.nx) % mask.ny), z = int(lin / mask.sliceSize());
    for (const Step& s : steps) {
      if (!mask.contains(x + s.dx, y + s.dy, z + s.dz)) continue;
      const int w = id[size_t(long(lin) + s.offset)];
      if (w >= 0) f(w, s.length);
    }
  }
};

VoxelGraph buildGraph(Mask mask, int threads) {
  VoxelGraph g;
  g.mask = std::move(mask);
  const Mask& m = g.mask;
  g.id.assign(m.size(), -1);
  for (size_t v = 0; v < m.size(); ++v)
    if (m.data[v]) g.id[v] = int(g.voxel.size()), g.voxel.push_back(v);
  ByteMask outside(m.size());
  for (size_t v = 0; v < m.size(); ++v) outside[v] = m.data[v] ? 0 : 1;
  VoxelBuffer d2;
  squaredDistanceTransform(outside, {m.nx, m.ny, m.nz}, m.spacing, threads, d2);
  g.wall.resize(g.voxel.size());
  for (size_t i = 0; i < g.voxel.size(); ++i) g.wall[i] = std::sqrt(d2[g.voxel[i]]);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy && !dz) continue;
        const double len = std::sqrt(std::pow(dx * m.spacing[0], 2) + std::pow(dy * m.spacing[1], 2) +
                                     std::pow(dz * m.spacing[2], 2));
        g.steps.push_back({(long(dz) * m.ny + dy) * m.nx + dx, dx, dy, dz, len});
      }
  return g;
}

/// Single-source shortest paths; `weight(w)` scales the step length into w.
template <class W>
void dijkstra(const VoxelGraph& g, int source, W&& weight, std::vector<double>& dist, std::vector<int>* parent) {
  dist.assign(g.voxel.size(), kInf);
  if (parent) parent->assign(g.voxel.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    g.forNeighbours(v, [&](int w, double len) {
      const double nd = d + len * weight(w);
      if (nd < dist[w]) {
        dist[w] = nd;
        if (parent) (*parent)[w] = v;
        queue.push({nd, w});
      }
    });
  }
}

/// Marks every voxel within `radius` mm of compact voxel v as covered.
void coverBall(const VoxelGraph& g, int v, double radius, std::vector<uint8_t>& covered) {
  const Mask& m = g.mask;
  const size_t lin = g.voxel[v];
  const int x = int(lin % m.nx), y = int((lin / m.nx) % m.ny), z = int(lin / m.sliceSize());
  int r[3];
  for (int a = 0; a < 3; ++a) r[a] = int(std::ceil(radius / m.spacing[a]));
  for (int dz = -r[2]; dz <= r[2]; ++dz)
    for (int dy = -r[1]; dy <= r[1]; ++dy)
      for (int dx = -r[0]; dx <= r[0]; ++dx) {
        if (!m.contains(x + dx, y + dy, z + dz)) continue;
        const double d2 = std::pow(dx * m.spacing[0], 2) + std::pow(dy * m.spacing[1], 2) + std::pow(dz * m.spacing[2], 2);
        if (d2 > radius * radius) continue;
        const int w = g.id[m.index(x + dx, y + dy, z + dz)];
        if (w >= 0) covered[w] = 1;
      }
}

/// Keeps the largest 26-connected component (thin vessels touch diagonally);
/// returns how many voxels were removed.
size_t keepLargest26Component(Mask& m) {
  std::vector<int> comp(m.size(), -1);
  std::vector<size_t> sizes, stack;
  for (size_t start = 0; start < m.size(); ++start) {
    if (!m.data[start] || comp[start] >= 0) continue;
    const int id = int(sizes.size());
    size_t count = 0;
    stack.assign(1, start);
    comp[start] = id;
    while (!stack.empty()) {
      const size_t v = stack.back();
      stack.pop_back();
      ++count;
      const int x = int(v % m.nx), y = int((v / m.nx) % m.ny), z = int(v / m.sliceSize());
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (!m.contains(x + dx, y + dy, z + dz)) continue;
            const size_t w = m.index(x + dx, y + dy, z + dz);
            if (m.data[w] && comp[w] < 0) comp[w] = id, stack.push_back(w);
          }
    }
    sizes.push_back(count);
  }
  if (sizes.size() <= 1) return 0;
  const int best = int(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  size_t removed = 0;
  for (size_t v = 0; v < m.size(); ++v)
    if (m.data[v] && comp[v] != best) m.data[v] = 0, ++removed;
  return removed;
}

} // namespace

SkeletonResult skeletonizeVessels(const PlacedMask& vessel, const std::string& what, const SkeletonOptions& options,
                                  Progress& progress) {
  SkeletonResult result;
  result.vesselVoxels = countNonZero(vessel.mask);
  if (result.vesselVoxels == 0) throw std::invalid_argument(what + ": the vessel mask is empty");
  progress.report(0.0, "skeleton of " + what);
  const Box box = nonzeroBox(vessel.mask, 2);
  PlacedMask cropped = cropPlaced(vessel, box);
  result.droppedVoxels = keepLargest26Component(cropped.mask);
  const VoxelGraph g = buildGraph(cropped.mask, options.threads);
  const int n = int(g.voxel.size());
  const int thickest = int(std::max_element(g.wall.begin(), g.wall.end()) - g.wall.begin());
  const double rMax = g.wall[thickest];
  std::vector<double> dist;
  dijkstra(g, thickest, [](int) { return 1.0; }, dist, nullptr);
  // A tree end as TEASAR's root; the caller re-roots at the anatomical one.
  int root = 0;
  for (int v = 0; v < n; ++v)
    if (dist[v] < kInf && (dist[root] == kInf || dist[v] > dist[root])) root = v;
  progress.report(0.3);
  std::vector<double> fromRoot, penalised;
  std::vector<int> parent;
  dijkstra(g, root, [](int) { return 1.0; }, fromRoot, nullptr);
  dijkstra(g, root, [&](int w) {
    return 1.0 + options.penaltyScale * std::pow(std::max(0.0, 1.0 - g.wall[w] / rMax), options.penaltyExponent);
  }, penalised, &parent);
  progress.report(0.6);

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return fromRoot[a] > fromRoot[b]; });
  std::vector<uint8_t> covered(n, 0);
  std::vector<int> node(n, -1);
  VesselSkeleton& s = result.skeleton;
  auto addNode = [&](int v, int parentNode) {
    node[v] = s.size();
    const size_t lin = g.voxel[v];
    s.points.push_back(cropped.position(int(lin % g.mask.nx), int((lin / g.mask.nx) % g.mask.ny),
                                        int(lin / g.mask.sliceSize())));
    s.radius.push_back(g.wall[v]);
    s.parent.push_back(parentNode);
  };
  addNode(root, -1);
  s.root = 0;
  coverBall(g, root, options.coverScale * g.wall[root] + options.coverOffsetMM, covered);
  std::vector<int> path;
  for (int v : order) {
    if (covered[v] || fromRoot[v] == kInf) continue;
    path.clear();
    for (int w = v; w >= 0 && node[w] < 0; w = parent[w]) path.push_back(w);
    const int attach = parent[path.back()];
    double length = 0;
    for (size_t i = 0; i + 1 < path.size(); ++i) length += g.stepLength(path[i], path[i + 1]);
    for (int w : path) coverBall(g, w, options.coverScale * g.wall[w] + options.coverOffsetMM, covered);
    covered[v] = 1;
    if (attach < 0 || length < options.minBranchLengthMM) continue;
    int p = node[attach];
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      addNode(*it, p);
      p = node[*it];
    }
  }
  progress.report(1.0);
  return result;
}

} // namespace hepatica
