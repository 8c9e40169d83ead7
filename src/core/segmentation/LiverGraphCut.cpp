#include "segmentation/LiverGraphCut.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "segmentation/FlowGraph.h"

namespace hepatica {

namespace {
constexpr float kHard = 1e9f;

struct Offset {
  int dx, dy, dz;
};

// Each undirected neighbour pair once ("forward" half of the neighbourhood).
std::vector<Offset> forwardOffsets(GraphCutMode mode, int n) {
  std::vector<Offset> o;
  if (mode == GraphCutMode::Slice2D) {
    if (n != 4 && n != 8) throw std::invalid_argument("2D graph cut neighbourhood must be 4 or 8");
    o = {{1, 0, 0}, {0, 1, 0}};
    if (n == 8) o.insert(o.end(), {{1, 1, 0}, {-1, 1, 0}});
    return o;
  }
  if (n != 6 && n != 18 && n != 26) throw std::invalid_argument("3D graph cut neighbourhood must be 6, 18 or 26");
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int key = dz * 9 + dy * 3 + dx;
        const int manhattan = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (key <= 0 || manhattan > (n == 6 ? 1 : n == 18 ? 2 : 3)) continue;
        o.push_back({dx, dy, dz});
      }
  return o;
}

// Band membership: dilation of the uncertain set by a (2r+1)^3 box (in 2D
// the z radius is 0), separable running maxima.
Mask narrowBand(const Volume<float>& pr, const GraphCutParameters& p) {
  Mask band(pr.nx, pr.ny, pr.nz, pr.spacing, 0);
  if (p.bandRadius < 0) {
    std::fill(band.data.begin(), band.data.end(), 1);
    return band;
  }
  for (int z = 0; z < pr.nz; ++z)
    for (int y = 0; y < pr.ny; ++y)
      for (int x = 0; x < pr.nx; ++x) {
        const float v = pr.at(x, y, z);
        bool u = v > p.bandLow && v < p.bandHigh;
        const bool l = v > 0.5f;
        if (!u && x + 1 < pr.nx) u = (pr.at(x + 1, y, z) > 0.5f) != l;
        if (!u && y + 1 < pr.ny) u = (pr.at(x, y + 1, z) > 0.5f) != l;
        if (!u && z + 1 < pr.nz) u = (pr.at(x, y, z + 1) > 0.5f) != l;
        if (u) band.at(x, y, z) = 1;
        if (u && x + 1 < pr.nx) band.at(x + 1, y, z) = 1;  // both sides of a label change
        if (u && y + 1 < pr.ny) band.at(x, y + 1, z) = 1;
        if (u && z + 1 < pr.nz) band.at(x, y, z + 1) = 1;
      }
  const int r = p.bandRadius;
  const int rz = p.mode == GraphCutMode::Slice2D ? 0 : r;
  auto dilateAxis = [&](int axis, int rad) {
    if (rad == 0) return;
    Mask src = band;
    const int n[3] = {band.nx, band.ny, band.nz};
    const std::ptrdiff_t stride[3] = {1, band.nx, std::ptrdiff_t(band.nx) * band.ny};
    for (int z = 0; z < band.nz; ++z)
      for (int y = 0; y < band.ny; ++y)
        for (int x = 0; x < band.nx; ++x) {
          if (!src.at(x, y, z)) continue;
          const int c[3] = {x, y, z};
          const int lo = std::max(0, c[axis] - rad), hi = std::min(n[axis] - 1, c[axis] + rad);
          uint8_t* base = &band.at(x, y, z) - std::ptrdiff_t(c[axis]) * stride[axis];
          for (int i = lo; i <= hi; ++i) base[i * stride[axis]] = 1;
        }
  };
  dilateAxis(0, r);
  dilateAxis(1, r);
  dilateAxis(2, rz);
  return band;
}

struct CutContext {
  const Volume<float>& ct;
  const Volume<float>& pr;
  const Volume<float>* g;
  const Mask& band;
  const Mask& hard;
  std::vector<Offset> offsets;
  std::vector<float> invDist;
  float alpha, inv2d2;
};

// Builds and solves the graph over voxels of z in [z0, z1); writes the labels.
// Cancel is honoured per slice of the graph build, just before the flow and,
// with `abandonable` (the one big 3D graph), during it. `reuse` is reused when
// given (reset keeps its arrays: a fresh graph per slice paid ~20 MB of
// first-touch page faults on every slice); an abandonable flow takes it.
size_t cutBlock(const CutContext& c, int z0, int z1, Mask& out, double& flow, Progress& progress,
                std::shared_ptr<FlowGraph>& reuse, bool abandonable) {
  const auto& pr = c.pr;
  const size_t first = pr.index(0, 0, z0), last = pr.index(0, 0, z1);
  std::vector<int> node(last - first, -1);
  int count = 0;
  for (size_t i = first; i < last; ++i)
    if (c.band.data[i]) node[i - first] = count++;
  for (size_t i = first; i < last; ++i)
    if (!c.band.data[i]) out.data[i] = pr.data[i] > 0.5f ? 1 : 0;
  if (count == 0) return 0;
  if (reuse) {
    reuse->reset();
  } else {
    const int edges = int(std::min<size_t>(size_t(count) * c.offsets.size(), 1u << 30));
    reuse = std::make_shared<FlowGraph>(count, edges);
    adviseArcHugePages(*reuse, 2 * size_t(edges));
  }
  FlowGraph& graph = *reuse;
  graph.add_node(count);
  for (int z = z0; z < z1; ++z) {
    progress.check();
    for (int y = 0; y < pr.ny; ++y)
      for (int x = 0; x < pr.nx; ++x) {
        const size_t i = pr.index(x, y, z);
        const int id = node[i - first];
        if (id < 0) continue;
        const float p = pr.data[i];
        float src = c.alpha * p, snk = c.alpha * (1.f - p);
        if (c.hard.data[i]) src = kHard;
        // Links to neighbours in both directions; a pair inside the band is added once.
        for (size_t k = 0; k < c.offsets.size(); ++k)
          for (int sgn = -1; sgn <= 1; sgn += 2) {
            const Offset& o = c.offsets[k];
            const int qx = x + sgn * o.dx, qy = y + sgn * o.dy, qz = z + sgn * o.dz;
            if (!pr.contains(qx, qy, qz) || qz < z0 || qz >= z1) continue;
            const size_t j = pr.index(qx, qy, qz);
            const int jd = node[j - first];
            if (jd >= 0 && sgn < 0) continue;
            const float diff = c.ct.data[i] - c.ct.data[j];
            const float F = c.g ? std::max(c.g->data[i], c.g->data[j]) : 1.f;
            const float w = (1.f - c.alpha) * std::exp(-F * diff * diff * c.inv2d2) * c.invDist[k];
            if (jd >= 0)
              graph.add_edge(id, jd, w, w);
            else if (pr.data[j] > 0.5f)
              src += w;  // fixed liver neighbour: cut when p is background
            else
              snk += w;
          }
        graph.add_tweights(id, src, snk);
      }
  }
  if (abandonable) progress.report(0.6, "graph cut: max-flow");  // the one step that reports nothing for seconds
  progress.check();
  const FlowResult r = abandonable ? solveFlowAbandonable(std::move(reuse), count, progress) : solveFlow(graph, count);
  flow += r.flow;
  for (size_t i = first; i < last; ++i)
    if (node[i - first] >= 0) out.data[i] = r.source[size_t(node[i - first])];
  return size_t(count);
}

Mask seedDiscs(const Volume<float>& pr, const std::vector<std::array<int, 3>>& seeds, int r) {
  Mask hard(pr.nx, pr.ny, pr.nz, pr.spacing, 0);
  for (const auto& s : seeds) {
    if (!pr.contains(s[0], s[1], s[2])) throw std::invalid_argument("seed outside the graph-cut region");
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dx * dx + dy * dy <= r * r && pr.contains(s[0] + dx, s[1] + dy, s[2]))
          hard.at(s[0] + dx, s[1] + dy, s[2]) = 1;
  }
  return hard;
}
} // namespace

double estimateNoiseSigma(const Volume<float>& ct, const Volume<float>& weight, int threads) {
  std::vector<std::vector<float>> perSlice(size_t(std::max(ct.nz, 0)));
  parallelFor(0, ct.nz, threads, [&](int z) {
    auto& r = perSlice[size_t(z)];
    for (int y = 1; y + 1 < ct.ny; ++y)
      for (int x = 1; x + 1 < ct.nx; ++x) {
        if (weight.at(x, y, z) <= 0.5f) continue;
        auto I = [&](int dx, int dy) { return ct.at(x + dx, y + dy, z); };
        const float l = I(-1, -1) + I(1, -1) + I(-1, 1) + I(1, 1) - 2 * (I(0, -1) + I(0, 1) + I(-1, 0) + I(1, 0)) +
                        4 * I(0, 0);
        r.push_back(std::fabs(l));
      }
  });
  size_t total = 0;
  for (const auto& v : perSlice) total += v.size();
  VoxelStorage<float> all;
  all.reserve(total);
  for (auto& v : perSlice) all.insert(all.end(), v.begin(), v.end());
  if (all.empty()) return 0;
  auto mid = all.begin() + all.size() / 2;
  std::nth_element(all.begin(), mid, all.end());
  return 1.4826 * double(*mid) / 6.0;
}

Mask liverGraphCut(const Volume<float>& ct, const Volume<float>& pr, const Volume<float>* g,
                   const std::vector<std::array<int, 3>>& seeds, const GraphCutParameters& params, int threads,
                   GraphCutInfo* info, Progress& progress) {
  if (!ct.sameGrid(pr) || (g && !ct.sameGrid(*g))) throw std::invalid_argument("graph cut inputs differ in size");
  Mask out(ct.nx, ct.ny, ct.nz, ct.spacing, 0);
  if (ct.size() == 0) return out;
  double sigma = params.noiseSigma;
  if (!(sigma > 0)) sigma = estimateNoiseSigma(ct, pr, threads);
  if (!(sigma > 0)) sigma = 1.0;  // noise-free image: any positive scale works
  const Mask hard = seedDiscs(pr, seeds, params.seedRadius);
  const Mask band = narrowBand(pr, params);
  CutContext c{ct, pr, params.useAnisotropy ? g : nullptr, band, hard,
               forwardOffsets(params.mode, params.neighbourhood), {}, float(params.alpha),
               float(1.0 / (2 * sigma * sigma))};
  const double unit = std::min({ct.spacing[0], ct.spacing[1], ct.spacing[2]});
  for (const auto& o : c.offsets) {
    const double d = std::sqrt(std::pow(o.dx * ct.spacing[0], 2) + std::pow(o.dy * ct.spacing[1], 2) +
                               std::pow(o.dz * ct.spacing[2], 2));
    c.invDist.push_back(float(unit / d));
  }
  if (params.mode == GraphCutMode::Slice2D) {
    // In 2D the distance unit is the in-plane spacing whatever the slice thickness.
    const double u2 = std::min(ct.spacing[0], ct.spacing[1]);
    for (size_t k = 0; k < c.offsets.size(); ++k) c.invDist[k] *= float(u2 / unit);
  }
  std::vector<double> flows(size_t(ct.nz), 0.0);
  std::vector<size_t> nodes(size_t(ct.nz), 0);
  if (params.mode == GraphCutMode::Slice2D) {
    ProgressCounter slices(progress, size_t(ct.nz), "graph cut");
    // One graph per worker and contiguous slice block, reused slice after slice.
    const int workers = std::clamp(resolveThreads(threads), 1, ct.nz);
    parallelFor(0, workers, workers, [&](int t) {
      std::shared_ptr<FlowGraph> graph;
      for (int z = int(int64_t(ct.nz) * t / workers); z < int(int64_t(ct.nz) * (t + 1) / workers); ++z) {
        nodes[size_t(z)] = cutBlock(c, z, z + 1, out, flows[size_t(z)], progress, graph, /*abandonable=*/false);
        slices.done();
      }
    });
  } else {
    progress.report(0.0, "graph cut");
    std::shared_ptr<FlowGraph> graph;
    nodes[0] = cutBlock(c, 0, ct.nz, out, flows[0], progress, graph, /*abandonable=*/true);
    progress.report(1.0, "graph cut");
  }
  if (info) {
    info->noiseSigma = sigma;
    info->nodes = 0;
    info->flow = 0;
    for (int z = 0; z < ct.nz; ++z) {
      info->nodes += nodes[size_t(z)];
      info->flow += flows[size_t(z)];
    }
  }
  return out;
}

} // namespace hepatica
