#pragma once
// Voxelisation of the phantom's tissues with partial volume at boundaries,
// then correlated (quantum-mottle-like) noise.
#include <array>
#include <cstdint>

#include "phantom/PhantomAnatomy.h"
#include "util/Progress.h"

namespace hepatica::phantom {

struct RasterGrid {
  std::array<int, 3> size{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0}; ///< LPS of voxel (0,0,0); axes aligned with LPS
};

struct RasterSettings {
  uint64_t seed = 1;
  double noiseSigma = 15;        ///< HU, standard deviation of the added noise
  double noiseCorrelationMM = 0.5; ///< sigma of the in-plane Gaussian filtering the white noise
};

struct RasterOutput {
  int16_t* ct = nullptr;     ///< HU, x fastest
  uint8_t* liver = nullptr;  ///< 0/1 liver label
  uint8_t* organs = nullptr; ///< Organ ids, or nullptr to skip
};

struct RasterStats {
  size_t supersampledVoxels = 0;
  size_t liverVoxels = 0;
};

/// Fills the outputs slice by slice (OpenMP; each slice's noise has its own
/// random stream, so the result does not depend on the thread count).
/// Reports progress and checks for cancellation between slabs of slices.
RasterStats rasterize(const Anatomy& anatomy, const RasterGrid& grid, const RasterSettings& settings,
                      const RasterOutput& out, Progress& progress);

/// The noise kernel's lag-1 correlation (for docs/tests): exp(-1/(4 s^2)), s in voxels.
double noiseNeighbourCorrelation(double correlationMM, double spacingMM);

} // namespace hepatica::phantom
