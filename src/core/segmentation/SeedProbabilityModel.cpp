#include "segmentation/SeedProbabilityModel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hepatica {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Integral images with one row/column of zero padding: I(x,y) = sum over [0,x) x [0,y).
struct Integral {
  int w = 0, h = 0;
  std::vector<double> s, s2;
  void build(const float* in, int nx, int ny, double offset) {
    w = nx + 1;
    h = ny + 1;
    s.assign(size_t(w) * h, 0.0);
    s2.assign(size_t(w) * h, 0.0);
    for (int y = 0; y < ny; ++y) {
      double row = 0, row2 = 0;
      const float* r = in + size_t(y) * nx;
      double* o = &s[size_t(y + 1) * w + 1];
      double* o2 = &s2[size_t(y + 1) * w + 1];
      const double* up = &s[size_t(y) * w + 1];
      const double* up2 = &s2[size_t(y) * w + 1];
      for (int x = 0; x < nx; ++x) {
        const double v = double(r[x]) - offset;
        row += v;
        row2 += v * v;
        o[x] = up[x] + row;
        o2[x] = up2[x] + row2;
      }
    }
  }
  double box(const std::vector<double>& a, int x0, int y0, int x1, int y1) const {
    return a[size_t(y1) * w + x1] - a[size_t(y0) * w + x1] - a[size_t(y1) * w + x0] + a[size_t(y0) * w + x0];
  }
};

// The window statistics of slice `stride k` at every `stride`-th voxel of x
// and y: f(i, j, mean, stddev) for the cx x cy samples. The integral images
// cost O(slice); the statistics are evaluated only at the samples (same
// arithmetic as localStatisticsSlice).
template <class F>
void stridedSliceStatistics(const Volume<float>& ct, int window, int stride, int k, int cx, int cy, F&& f) {
  const float* in = ct.slice(k * stride);
  const double offset = in[0];
  Integral I;
  I.build(in, ct.nx, ct.ny, offset);
  const int r = window / 2;
  for (int j = 0; j < cy; ++j) {
    const int y = j * stride, y0 = std::max(0, y - r), y1 = std::min(ct.ny, y + r + 1);
    for (int i = 0; i < cx; ++i) {
      const int x = i * stride, x0 = std::max(0, x - r), x1 = std::min(ct.nx, x + r + 1);
      const double n = double(x1 - x0) * (y1 - y0);
      const double m = I.box(I.s, x0, y0, x1, y1) / n;
      const double var = std::max(0.0, I.box(I.s2, x0, y0, x1, y1) / n - m * m);
      f(i, j, float(m + offset), float(std::sqrt(var)));
    }
  }
}
} // namespace

int windowVoxels(const SeedModelParameters& p, double spacing) {
  if (!(p.windowMM > 0)) return p.window;
  if (!(spacing > 0)) throw std::invalid_argument("seed model: the in-plane spacing must be > 0");
  const int half = int(std::lround((p.windowMM / spacing - 1.0) / 2.0));
  return 2 * std::max(1, half) + 1;
}

void localStatisticsSlice(const float* in, int nx, int ny, int window, float* mean, float* stddev) {
  if (window < 1 || window % 2 == 0) throw std::invalid_argument("local statistics window must be odd and >= 1");
  const int r = window / 2;
  const double offset = nx * ny > 0 ? in[0] : 0.0;
  Integral I;
  I.build(in, nx, ny, offset);
  for (int y = 0; y < ny; ++y) {
    const int y0 = std::max(0, y - r), y1 = std::min(ny, y + r + 1);
    for (int x = 0; x < nx; ++x) {
      const int x0 = std::max(0, x - r), x1 = std::min(nx, x + r + 1);
      const double n = double(x1 - x0) * (y1 - y0);
      const double m = I.box(I.s, x0, y0, x1, y1) / n;
      const double var = std::max(0.0, I.box(I.s2, x0, y0, x1, y1) / n - m * m);
      mean[size_t(y) * nx + x] = float(m + offset);
      stddev[size_t(y) * nx + x] = float(std::sqrt(var));
    }
  }
}

LocalStatistics localStatistics(const Volume<float>& ct, int window, int threads) {
  LocalStatistics s{Volume<float>(ct.nx, ct.ny, ct.nz, ct.spacing), Volume<float>(ct.nx, ct.ny, ct.nz, ct.spacing)};
  parallelFor(0, ct.nz, threads, [&](int z) {
    localStatisticsSlice(ct.slice(z), ct.nx, ct.ny, window, s.mean.slice(z), s.stddev.slice(z));
  });
  return s;
}

double SeedGaussian::normalisedDensity(double mu, double sigma) const {
  const double a = mu - mean[0], b = sigma - mean[1];
  const double d2 = a * (inverse[0] * a + inverse[1] * b) + b * (inverse[2] * a + inverse[3] * b);
  return std::exp(-0.5 * d2);
}

double SeedGaussian::density(double mu, double sigma) const {
  return normalisedDensity(mu, sigma) / (2 * kPi * std::sqrt(determinant));
}

SeedGaussian fitSeedGaussian(const LocalStatistics& stats, const std::array<int, 3>& seed,
                             const SeedModelParameters& params) {
  const auto& mu = stats.mean;
  if (!mu.contains(seed[0], seed[1], seed[2])) throw std::invalid_argument("seed outside the volume");
  const int r = params.window / 2;
  double s0 = 0, s1 = 0;
  std::vector<std::array<double, 2>> f;
  for (int y = std::max(0, seed[1] - r); y <= std::min(mu.ny - 1, seed[1] + r); ++y)
    for (int x = std::max(0, seed[0] - r); x <= std::min(mu.nx - 1, seed[0] + r); ++x) {
      f.push_back({stats.mean.at(x, y, seed[2]), stats.stddev.at(x, y, seed[2])});
      s0 += f.back()[0];
      s1 += f.back()[1];
    }
  SeedGaussian g;
  const double n = double(f.size());
  g.mean = {s0 / n, s1 / n};
  double c00 = 0, c01 = 0, c11 = 0;
  for (const auto& v : f) {
    const double a = v[0] - g.mean[0], b = v[1] - g.mean[1];
    c00 += a * a;
    c01 += a * b;
    c11 += b * b;
  }
  const double k = params.covarianceScale / std::max(1.0, n - 1);
  c00 = c00 * k + params.covarianceFloor;
  c11 = c11 * k + params.covarianceFloor;
  c01 *= k;
  g.covariance = {c00, c01, c01, c11};
  g.determinant = c00 * c11 - c01 * c01;
  if (!(g.determinant > 0)) throw std::invalid_argument("seed model covariance is singular (covarianceFloor must be > 0)");
  g.inverse = {c11 / g.determinant, -c01 / g.determinant, -c01 / g.determinant, c00 / g.determinant};
  return g;
}

void widenMeanVariance(SeedGaussian& g, double minVariance) {
  const double c00 = g.covariance[0];
  if (!(minVariance > c00) || !(c00 > 0)) return;
  // Scaling mu's deviation by f scales the covariance term by f: the correlation stays.
  const double f = std::sqrt(minVariance / c00);
  const double c01 = g.covariance[1] * f, c11 = g.covariance[3];
  g.covariance = {minVariance, c01, c01, c11};
  g.determinant = minVariance * c11 - c01 * c01;
  g.inverse = {c11 / g.determinant, -c01 / g.determinant, -c01 / g.determinant, minVariance / g.determinant};
}

namespace {
// The seed models need the statistics only around the seeds.
LocalStatistics seedPatchStatistics(const Volume<float>& ct, const std::array<int, 3>& seed, int window) {
  LocalStatistics s{Volume<float>(ct.nx, ct.ny, 1, ct.spacing), Volume<float>(ct.nx, ct.ny, 1, ct.spacing)};
  localStatisticsSlice(ct.slice(seed[2]), ct.nx, ct.ny, window, s.mean.data.data(), s.stddev.data.data());
  return s;
}

} // namespace

double maxNormalisedDensity(const std::vector<SeedGaussian>& models, double mu, double sigma) {
  double best = 0;
  for (const auto& m : models) best = std::max(best, m.normalisedDensity(mu, sigma));
  return best;
}

std::vector<SeedGaussian> fitSeedModels(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                                        const SeedModelParameters& params) {
  if (seeds.empty()) throw std::invalid_argument("no seeds");
  std::vector<SeedGaussian> models;
  for (const auto& s : seeds) {
    if (!ct.contains(s[0], s[1], s[2])) throw std::invalid_argument("seed outside the volume");
    auto st = seedPatchStatistics(ct, s, params.window);
    models.push_back(fitSeedGaussian(st, {s[0], s[1], 0}, params));
  }
  return models;
}

Volume<float> seedProbabilityStrided(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                                     const SeedModelParameters& params, int stride, int threads) {
  return seedProbabilityStrided(ct, fitSeedModels(ct, seeds, params), params.window, stride, threads);
}

LocalStatistics localStatisticsStrided(const Volume<float>& ct, int window, int stride, int threads,
                                       Progress& progress) {
  stride = std::max(1, stride);
  const int cx = (ct.nx + stride - 1) / stride, cy = (ct.ny + stride - 1) / stride, cz = (ct.nz + stride - 1) / stride;
  const std::array<double, 3> sp{ct.spacing[0] * stride, ct.spacing[1] * stride, ct.spacing[2] * stride};
  LocalStatistics out{Volume<float>(cx, cy, cz, sp, 0.f), Volume<float>(cx, cy, cz, sp, 0.f)};
  ProgressCounter slices(progress, size_t(cz), "local statistics (strided)");
  parallelFor(0, cz, threads, [&](int k) {
    stridedSliceStatistics(ct, window, stride, k, cx, cy, [&](int i, int j, float m, float sd) {
      out.mean.at(i, j, k) = m;
      out.stddev.at(i, j, k) = sd;
    });
    slices.done();
  });
  return out;
}

Volume<float> seedProbabilityStrided(const Volume<float>& ct, const std::vector<SeedGaussian>& models, int window,
                                     int stride, int threads, Progress& progress) {
  if (models.empty()) throw std::invalid_argument("no seeds");
  stride = std::max(1, stride);
  const int cx = (ct.nx + stride - 1) / stride, cy = (ct.ny + stride - 1) / stride, cz = (ct.nz + stride - 1) / stride;
  Volume<float> out(cx, cy, cz, {ct.spacing[0] * stride, ct.spacing[1] * stride, ct.spacing[2] * stride}, 0.f);
  ProgressCounter slices(progress, size_t(cz), "seed probability (strided)");
  parallelFor(0, cz, threads, [&](int k) {
    float* o = out.slice(k);
    stridedSliceStatistics(ct, window, stride, k, cx, cy, [&](int i, int j, float m, float sd) {
      o[size_t(j) * cx + i] = float(maxNormalisedDensity(models, m, sd));
    });
    slices.done();
  });
  return out;
}

Volume<float> seedProbability(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                              const SeedModelParameters& params, int threads, const Box* box) {
  return seedProbability(ct, fitSeedModels(ct, seeds, params), params.window, threads, box);
}

Volume<float> seedProbability(const Volume<float>& ct, const std::vector<SeedGaussian>& models, int window,
                              int threads, const Box* box, Progress& progress) {
  if (models.empty()) throw std::invalid_argument("no seeds");
  const SeedModelParameters params{window};
  const Box b = box ? *box : Box::whole(ct);
  Volume<float> out(ct.nx, ct.ny, ct.nz, ct.spacing, 0.f);
  ProgressCounter slices(progress, size_t(std::max(0, b.hi[2] - b.lo[2])), "seed probability");
  parallelFor(b.lo[2], b.hi[2], threads, [&](int z) {
    std::vector<float> mean(ct.sliceSize()), sd(ct.sliceSize());
    localStatisticsSlice(ct.slice(z), ct.nx, ct.ny, params.window, mean.data(), sd.data());
    float* o = out.slice(z);
    for (int y = b.lo[1]; y < b.hi[1]; ++y)
      for (int x = b.lo[0]; x < b.hi[0]; ++x) {
        const size_t i = size_t(y) * ct.nx + x;
        o[i] = float(maxNormalisedDensity(models, mean[i], sd[i]));
      }
    slices.done();
  });
  return out;
}

void dilateSliceInPlane(float* s, int nx, int ny, int r, std::vector<float>& tmp) {
  if (r <= 0) return;
  tmp.resize(size_t(nx) * ny);
  for (int y = 0; y < ny; ++y)  // rows
    for (int x = 0; x < nx; ++x) {
      float m = s[size_t(y) * nx + x];
      for (int k = std::max(0, x - r); k <= std::min(nx - 1, x + r); ++k) m = std::max(m, s[size_t(y) * nx + k]);
      tmp[size_t(y) * nx + x] = m;
    }
  for (int y = 0; y < ny; ++y)  // columns
    for (int x = 0; x < nx; ++x) {
      float m = tmp[size_t(y) * nx + x];
      for (int k = std::max(0, y - r); k <= std::min(ny - 1, y + r); ++k) m = std::max(m, tmp[size_t(k) * nx + x]);
      s[size_t(y) * nx + x] = m;
    }
}

void dilateInPlane(Volume<float>& v, int r, int threads) {
  if (r <= 0) return;
  parallelFor(0, v.nz, threads, [&](int z) {
    std::vector<float> tmp;
    dilateSliceInPlane(v.slice(z), v.nx, v.ny, r, tmp);
  });
}

} // namespace hepatica
