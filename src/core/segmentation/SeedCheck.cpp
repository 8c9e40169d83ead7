#include "segmentation/SeedCheck.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

namespace hepatica {

namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// `value(x, y, z)` reads a voxel of a grid of `dims`.
template <class Value>
SeedCheck check(const std::array<int, 3>& dims, const ImageGeometry& g, int index, const Vec3& lps, int window,
                double minHU, double maxHU, Value value) {
  SeedCheck c;
  const Vec3 ijk = g.physicalToIndex(lps);
  c.voxel = {int(std::lround(ijk[0])), int(std::lround(ijk[1])), int(std::lround(ijk[2]))};
  const std::string name = seedName(index, lps);
  for (int a = 0; a < 3; ++a)
    if (c.voxel[a] < 0 || c.voxel[a] >= dims[a]) {
      c.status = SeedCheck::Status::OutsideVolume;
      c.message = name + " is outside the volume";
      return c;
    }
  // A single voxel is too noisy to judge: the mean over the model window.
  const int r = window / 2;
  double sum = 0;
  int n = 0;
  for (int y = std::max(0, c.voxel[1] - r); y <= std::min(dims[1] - 1, c.voxel[1] + r); ++y)
    for (int x = std::max(0, c.voxel[0] - r); x <= std::min(dims[0] - 1, c.voxel[0] + r); ++x, ++n)
      sum += value(x, y, c.voxel[2]);
  c.meanHU = sum / n;
  if (c.meanHU < minHU || c.meanHU > maxHU) {
    c.status = SeedCheck::Status::OutsideLiverRange;
    c.message = name + " lies at " + fmt(c.meanHU) + " HU, outside the plausible liver range " + fmt(minHU) +
                " .. " + fmt(maxHU) + " HU";
  }
  return c;
}
} // namespace

std::string seedName(int index, const Vec3& s) {
  return "seed " + std::to_string(index + 1) + " (" + fmt(s[0]) + ", " + fmt(s[1]) + ", " + fmt(s[2]) + ")";
}

SeedCheck checkSeed(const Volume<float>& ct, const ImageGeometry& geometry, int index, const Vec3& lps, int window,
                    double minHU, double maxHU) {
  return check({ct.nx, ct.ny, ct.nz}, geometry, index, lps, window, minHU, maxHU,
               [&](int x, int y, int z) { return double(ct.at(x, y, z)); });
}

SeedCheck checkSeed(const VolumeNode& ct, int index, const Vec3& lps, int window, double minHU, double maxHU) {
  vtkImageData* image = ct.imageData();
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  std::array<int, 3> dims{0, 0, 0};
  if (scalars) image->GetDimensions(dims.data());
  return check(dims, ct.geometry(), index, lps, window, minHU, maxHU, [&](int x, int y, int z) {
    return scalars->GetComponent((vtkIdType(z) * dims[1] + y) * dims[0] + x, 0);
  });
}

SeedCheck checkSeed(const VolumeNode& ct, int index, const Vec3& lps, const LiverSegmentationParameters& p) {
  return checkSeed(ct, index, lps, p.seedModel.window, p.minSeedHU, p.maxSeedHU);
}

} // namespace hepatica
