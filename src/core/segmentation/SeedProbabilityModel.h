#pragma once
// Stage 1 (paper §2.1, eq. 1): liver probability from local statistics.
// Every voxel q gets F_q = [mu_q, sigma_q], the mean and standard deviation
// of the CT over the in-plane N x N window around it (O(1) per voxel from
// integral images). Each seed p gets a bivariate Gaussian fitted to the F_q
// of the N x N patch around it; the liver probability is the maximum over
// the seeds.
#include <array>
#include <vector>

#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

struct SeedModelParameters {
  int window = 9; ///< N, odd: the window of the local statistics and the seed patch
  /// > 0: N is instead the odd voxel count nearest to windowMM / in-plane
  /// spacing (at least 3), so the window covers the same tissue on a 3 mm CT
  /// as on a 0.75 mm one (fourth round; 0 = N voxels whatever the spacing, the paper).
  double windowMM = 0;
  /// Added to both variances of every seed's covariance, in HU^2 (units of
  /// [mu, sigma]). It keeps a flat (noise-free) patch from giving a singular
  /// covariance and widens over-confident models; 1 HU^2 is negligible
  /// against the variances of a real CT patch (tens of HU^2).
  double covarianceFloor = 1.0;
  /// Multiplies every covariance (1 = the paper). Values > 1 make the model
  /// tolerate the smooth parenchyma inhomogeneity the seeds did not sample.
  double covarianceScale = 1.0;
  /// Session 9 (0 = off; needs the adaptive model, whose region is grown
  /// anyway): every seed's variance of mu is at least (this x the spread of
  /// the window mean over the adaptive model's grown region)^2. One 9 x 9
  /// patch sees the window noise only (seed 2 of the 10 HU phantoms: 2.9 HU),
  /// not the liver's slow variation, and the liver 6 HU below the seed was lost
  /// (docs/segmentation.md: ninth round B, tenth round B).
  double meanSpreadFromRegion = 0.0;
  /// Session 10 (0 = off): with meanSpreadFromRegion, a seed's widened model keeps its
  /// +-this many deviations of mu inside the region's median +- this x k x spread
  /// (regionMeanDeviationFloor): a seed brighter or darker than the region's middle
  /// widens less, so it does not reach the organ beyond the liver's own range.
  double meanSpreadWithinRegion = 0.0;
};

/// N for an in-plane spacing (mm): `window`, or the rule of windowMM.
int windowVoxels(const SeedModelParameters& p, double inPlaneSpacingMM);

/// Mean and (population) standard deviation over an in-plane window.
struct LocalStatistics {
  Volume<float> mean, stddev;
};

/// One seed's Gaussian over [mu, sigma].
struct SeedGaussian {
  std::array<double, 2> mean{0, 0};
  std::array<double, 4> covariance{0, 0, 0, 0};  ///< row-major 2x2, after regularisation
  std::array<double, 4> inverse{0, 0, 0, 0};
  double determinant = 0;
  /// exp(-d^2/2) with d the Mahalanobis distance: the density divided by its peak.
  double normalisedDensity(double mu, double sigma) const;
  /// Eq. 1 as written (1/(2 pi |S|^1/2) exp(...)).
  double density(double mu, double sigma) const;
};

/// Raises the variance of mu of `g` to at least `minVariance` (HU^2), the
/// covariance's correlation kept; no change when it is already that wide.
void widenMeanVariance(SeedGaussian& g, double minVariance);

/// P* at one sample: the maximum of normalisedDensity over `models` (0 if none).
double maxNormalisedDensity(const std::vector<SeedGaussian>& models, double mu, double sigma);

/// Local statistics of one slice (`in` has nx*ny values) into mean/stddev.
/// The window is clipped at the slice border (fewer samples there). Sums are
/// in double after subtracting the slice's first value, so sigma keeps full
/// precision even for large HU offsets (no catastrophic cancellation).
void localStatisticsSlice(const float* in, int nx, int ny, int window, float* mean, float* stddev);
LocalStatistics localStatistics(const Volume<float>& ct, int window, int threads = 2);

/// Fits the model of one seed (voxel index, rounded) from local statistics.
SeedGaussian fitSeedGaussian(const LocalStatistics& stats, const std::array<int, 3>& seed,
                             const SeedModelParameters& params);

/// P*(F_q) normalised to [0, 1]: each seed's Gaussian is divided by its own
/// peak value 1/(2 pi |S|^1/2), i.e. P_i = exp(-d_i^2/2), then the maximum
/// over seeds is taken. So a voxel whose statistics equal a seed's mean gets
/// exactly 1; all seeds count equally whatever the spread of their patch.
/// Only voxels inside `box` are computed; the rest of the output is 0.
Volume<float> seedProbability(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                              const SeedModelParameters& params, int threads = 2,
                              const Box* box = nullptr);

/// The seed probability at every `stride`-th voxel along x, y and z (voxel
/// (i, j, k) of the result = CT voxel (stride i, stride j, stride k)), from
/// the full-resolution local statistics: the same values as seedProbability
/// there, at ~1/stride^2 the cost. Used to find the volume of interest.
Volume<float> seedProbabilityStrided(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                                     const SeedModelParameters& params, int stride, int threads = 2);

/// The models of all seeds (each from its own N x N patch, on its slice).
std::vector<SeedGaussian> fitSeedModels(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                                        const SeedModelParameters& params);

/// P* = max over `models` of exp(-d^2/2) with the N x N (`window`) statistics;
/// the seed overload above = this with fitSeedModels.
/// Both report per slice; Cancelled stops them within one slice per thread.
Volume<float> seedProbability(const Volume<float>& ct, const std::vector<SeedGaussian>& models, int window,
                              int threads = 2, const Box* box = nullptr, Progress& progress = noProgress());
Volume<float> seedProbabilityStrided(const Volume<float>& ct, const std::vector<SeedGaussian>& models, int window,
                                     int stride, int threads = 2, Progress& progress = noProgress());

/// The full-resolution window statistics sampled every `stride` voxels
/// along x, y and z (the samples of seedProbabilityStrided); reports per
/// sampled slice.
LocalStatistics localStatisticsStrided(const Volume<float>& ct, int window, int stride, int threads = 2,
                                       Progress& progress = noProgress());

/// In-plane grey dilation (max over a (2r+1) x (2r+1) square), in place.
/// With r = N/2 it undoes the erosion the N x N window causes: a voxel whose
/// window straddles the liver border gets a foreign mean and ~0 probability,
/// so the raw map stops N/2 voxels inside the liver (our addition, see
/// docs/segmentation.md; off in the paper preset).
void dilateInPlane(Volume<float>& v, int radius, int threads = 2);
/// The same on one nx x ny slice; `tmp` is scratch (resized).
void dilateSliceInPlane(float* slice, int nx, int ny, int radius, std::vector<float>& tmp);

} // namespace hepatica
