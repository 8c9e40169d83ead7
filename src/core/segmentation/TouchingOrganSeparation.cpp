#include "segmentation/TouchingOrganSeparation.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace hepatica {

namespace {
// Lower envelope of parabolas (Felzenszwalb & Huttenlocher): d[p] = min_q
// (s (p - q))^2 + f[q] along one line of n samples `s` mm apart.
void squaredDistance1D(const float* f, int n, double s, float* d, std::vector<int>& v, std::vector<double>& z) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  v.resize(size_t(n));
  z.resize(size_t(n) + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    const double xq = q * s, hq = f[q] + xq * xq;
    double cut = -inf;
    while (k >= 0) {
      const double xv = v[size_t(k)] * s;
      cut = (hq - (f[v[size_t(k)]] + xv * xv)) / (2.0 * (xq - xv));
      if (cut > z[size_t(k)]) break;
      --k;
    }
    ++k;
    v[size_t(k)] = q;
    z[size_t(k)] = k == 0 ? -inf : cut;
    z[size_t(k) + 1] = inf;
  }
  if (k < 0) {
    std::fill(d, d + n, std::numeric_limits<float>::infinity());
    return;
  }
  int j = 0;
  for (int p = 0; p < n; ++p) {
    const double xp = p * s;
    while (z[size_t(j) + 1] < xp) ++j;
    const double dx = xp - v[size_t(j)] * s;
    d[p] = float(dx * dx + f[v[size_t(j)]]);
  }
}

// One separable pass along `axis` of the squared distance, lines in parallel.
void passAlong(Volume<float>& f, int axis, int threads) {
  const int n[3] = {f.nx, f.ny, f.nz};
  const size_t stride[3] = {1, size_t(f.nx), f.sliceSize()};
  const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;  // the two other axes
  const int len = n[axis] + 2;  // one background sample beyond each end: the outside is background
  parallelFor(0, n[b], threads, [&](int jb) {
    std::vector<float> line(static_cast<size_t>(len)), out(static_cast<size_t>(len));
    std::vector<int> v;
    std::vector<double> z;
    for (int ja = 0; ja < n[a]; ++ja) {
      const size_t base = size_t(ja) * stride[a] + size_t(jb) * stride[b];
      line[0] = line[size_t(len) - 1] = 0.f;
      for (int i = 0; i < n[axis]; ++i) line[size_t(i) + 1] = f.data[base + size_t(i) * stride[axis]];
      squaredDistance1D(line.data(), len, f.spacing[size_t(axis)], out.data(), v, z);
      for (int i = 0; i < n[axis]; ++i) f.data[base + size_t(i) * stride[axis]] = out[size_t(i) + 1];
    }
  });
}
} // namespace

Volume<float> distanceInside(const Mask& mask, int threads) {
  Volume<float> d(mask.nx, mask.ny, mask.nz, mask.spacing, 0.f);
  for (size_t i = 0; i < mask.size(); ++i) d.data[i] = mask.data[i] ? std::numeric_limits<float>::infinity() : 0.f;
  for (int axis = 0; axis < 3; ++axis) passAlong(d, axis, threads);
  for (float& v : d.data) v = std::sqrt(v);
  return d;
}

namespace {
// 26-connected components of D >= r inside the mask, labelled 1..n in scan order.
int labelCores(const Mask& mask, const Volume<float>& d, float r, Volume<int>& label) {
  int n = 0;
  std::vector<size_t> stack;
  for (size_t s = 0; s < mask.size(); ++s) {
    if (!mask.data[s] || d.data[s] < r || label.data[s]) continue;
    label.data[s] = ++n;
    stack.push_back(s);
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      const int x = int(i % mask.nx), y = int((i / mask.nx) % mask.ny), z = int(i / mask.sliceSize());
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (!mask.contains(x + dx, y + dy, z + dz)) continue;
            const size_t j = mask.index(x + dx, y + dy, z + dz);
            if (mask.data[j] && d.data[j] >= r && !label.data[j]) {
              label.data[j] = n;
              stack.push_back(j);
            }
          }
    }
  }
  return n;
}
} // namespace

Volume<int> coreWatershed(const Mask& mask, const Volume<float>& d, double coreRadiusMM, std::vector<float>& peak,
                          std::vector<float>& saddle) {
  Volume<int> label(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  const int n = labelCores(mask, d, float(coreRadiusMM), label);
  peak.assign(size_t(n) + 1, 0.f);
  saddle.assign(size_t(n + 1) * size_t(n + 1), 0.f);
  if (n == 0) return label;
  // Bucket queue on D in 0.1 mm steps, FIFO within a bucket: the flood
  // order (and so the result) depends on the input only.
  constexpr float step = 0.1f;
  float dmax = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask.data[i]) dmax = std::max(dmax, d.data[i]);
  std::vector<std::deque<size_t>> bucket(size_t(dmax / step) + 2);
  auto level = [&](size_t i) { return size_t(d.data[i] / step); };
  for (size_t i = 0; i < mask.size(); ++i)
    if (label.data[i]) bucket[level(i)].push_back(i);
  const int off[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (size_t b = bucket.size(); b-- > 0;) {
    while (!bucket[b].empty()) {
      const size_t i = bucket[b].front();
      bucket[b].pop_front();
      const int li = label.data[i];
      peak[size_t(li)] = std::max(peak[size_t(li)], d.data[i]);
      const int x = int(i % mask.nx), y = int((i / mask.nx) % mask.ny), z = int(i / mask.sliceSize());
      for (const auto& o : off) {
        if (!mask.contains(x + o[0], y + o[1], z + o[2])) continue;
        const size_t j = mask.index(x + o[0], y + o[1], z + o[2]);
        if (!mask.data[j]) continue;
        const int lj = label.data[j];
        if (lj == 0) {
          label.data[j] = li;
          // A voxel deeper than the current level floods at this level: the
          // queue never goes back up.
          bucket[std::min(level(j), b)].push_back(j);
        } else if (lj != li) {
          const float s = std::min(d.data[i], d.data[j]);
          float& a = saddle[size_t(li) * size_t(n + 1) + size_t(lj)];
          float& c = saddle[size_t(lj) * size_t(n + 1) + size_t(li)];
          a = c = std::max(a, s);
        }
      }
    }
  }
  return label;
}

Mask seedRegions(const Mask& mask, const std::vector<std::array<int, 3>>& seeds, const OrganSeparationParameters& p,
                 int threads, OrganSeparationInfo* info) {
  Mask out(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  if (seeds.empty()) return out;
  const Volume<float> d = distanceInside(mask, threads);
  std::vector<float> peak, saddle;
  const Volume<int> label = coreWatershed(mask, d, p.coreRadiusMM, peak, saddle);
  const size_t n = peak.size();
  std::vector<SeparatedRegion> regions(n);
  for (size_t i = 0; i < mask.size(); ++i)
    if (label.data[i]) ++regions[size_t(label.data[i])].voxels;
  for (size_t r = 1; r < n; ++r) regions[r].peakMM = peak[r];
  for (const auto& s : seeds)
    if (mask.contains(s[0], s[1], s[2]))
      if (const int l = label.at(s[0], s[1], s[2])) regions[size_t(l)].seed = regions[size_t(l)].kept = true;
  // Grow the liver region by region (in label order: deterministic) until stable.
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t r = 1; r < n; ++r) {
      if (regions[r].kept) continue;
      float s = 0;
      for (size_t k = 1; k < n; ++k)
        if (regions[k].kept) s = std::max(s, saddle[r * n + k]);
      regions[r].saddleMM = s;
      if (s > 0 && s >= p.mergeRatio * regions[r].peakMM) regions[r].kept = changed = true;
    }
  }
  for (size_t i = 0; i < mask.size(); ++i)
    if (label.data[i]) out.data[i] = regions[size_t(label.data[i])].kept ? 1 : 2;
  if (info) info->regions.assign(regions.begin() + (n ? 1 : 0), regions.end());
  return out;
}

void separateTouchingOrgans(Mask& mask, const std::vector<std::array<int, 3>>& seeds,
                            const OrganSeparationParameters& p, int threads, OrganSeparationInfo* info) {
  OrganSeparationInfo local;
  OrganSeparationInfo& inf = info ? *info : local;
  const Mask regions = seedRegions(mask, seeds, p, threads, &inf);
  // No seed in any region (all seeds in thin parts): nothing to go by.
  if (std::none_of(inf.regions.begin(), inf.regions.end(), [](const SeparatedRegion& r) { return r.kept; })) return;
  size_t removed = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (regions.data[i] == 2) mask.data[i] = 0, ++removed;
  inf.removedVoxels = removed;
}

} // namespace hepatica
