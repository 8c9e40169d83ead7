#include "segmentation/LocalAnisotropy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace hepatica {

namespace {
constexpr double kPi = 3.14159265358979323846;

void sliceMaps(const Volume<float>& ct, int z, const AnisotropyParameters& p, AnisotropyMaps& m, bool all) {
  cv::Mat f(ct.ny, ct.nx, CV_32F, const_cast<float*>(ct.slice(z)));
  cv::Mat fx, fy;
  // Central differences ([-1 0 1]/2) in HU per mm.
  const cv::Mat kx = (cv::Mat_<float>(1, 3) << -0.5f, 0.f, 0.5f);
  cv::filter2D(f, fx, CV_32F, kx * (1.0 / ct.spacing[0]), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(f, fy, CV_32F, kx.t() * (1.0 / ct.spacing[1]), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::Mat jxx = fx.mul(fx), jyy = fy.mul(fy), jxy = fx.mul(fy);
  const cv::Size win(p.window, p.window);
  // Unnormalised sums in double keep the ratio exact for large gradients.
  cv::Mat sxx, syy, sxy;
  cv::boxFilter(jxx, sxx, CV_64F, win, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::boxFilter(jyy, syy, CV_64F, win, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::boxFilter(jxy, sxy, CV_64F, win, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  const double invScale2 = 1.0 / (p.intensityScale * p.intensityScale);
  for (int y = 0; y < ct.ny; ++y) {
    const double *a = sxx.ptr<double>(y), *b = syy.ptr<double>(y), *c = sxy.ptr<double>(y);
    float* g = &m.g.at(0, y, z);
    for (int x = 0; x < ct.nx; ++x) {
      const double tr = a[x] + b[x], d = a[x] - b[x];
      g[x] = tr > p.flatTrace ? float(std::min(1.0, (d * d + 4 * c[x] * c[x]) / (tr * tr))) : 0.f;
    }
    if (!all) continue;
    const float *gx = fx.ptr<float>(y), *gy = fy.ptr<float>(y);
    for (int x = 0; x < ct.nx; ++x) {
      const double th = 0.5 * std::atan2(2 * c[x], a[x] - b[x]) + kPi / 2;
      const double grad2 = (double(gx[x]) * gx[x] + double(gy[x]) * gy[x]) * invScale2;
      const double corner = (1.0 - g[x]) * grad2;
      const double s1 = p.kernelRadius / (1.0 + corner / p.lambda);
      m.theta.at(x, y, z) = float(th);
      m.s1.at(x, y, z) = float(s1);
      m.s2.at(x, y, z) = float((1.0 - g[x]) * s1);
    }
  }
}
} // namespace

AnisotropyMaps localAnisotropy(const Volume<float>& ct, const AnisotropyParameters& params, bool allMaps,
                               int threads, Progress& progress) {
  if (params.window < 1 || params.window % 2 == 0) throw std::invalid_argument("anisotropy window must be odd");
  AnisotropyMaps m;
  m.g = Volume<float>(ct.nx, ct.ny, ct.nz, ct.spacing);
  if (allMaps) m.theta = m.s1 = m.s2 = m.g;
  ProgressCounter slices(progress, size_t(std::max(0, ct.nz)), "anisotropy");
  parallelFor(0, ct.nz, threads, [&](int z) {
    sliceMaps(ct, z, params, m, allMaps);
    slices.done();
  });
  return m;
}

} // namespace hepatica
