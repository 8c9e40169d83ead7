#pragma once
// The input check segmentLiver applies to each seed (outside the volume, or
// a window mean outside the plausible liver range), available on its own so
// that the GUI can warn while the user places seeds, before any run.
#include <array>
#include <string>

#include "scene/ImageGeometry.h"
#include "segmentation/Volume.h"

namespace hepatica {

class VolumeNode;
struct LiverSegmentationParameters;

struct SeedCheck {
  enum class Status { Ok, OutsideVolume, OutsideLiverRange };
  Status status = Status::Ok;
  std::array<int, 3> voxel{0, 0, 0}; ///< nearest voxel (may lie outside the grid)
  double meanHU = 0;                 ///< in-plane window mean; 0 outside the volume
  std::string message;               ///< empty when ok
  bool ok() const { return status == Status::Ok; }
};

/// "seed 2 (x, y, z)": how messages name the seed with 0-based `index`.
std::string seedName(int index, const Vec3& lps);

/// Mean over the in-plane window x window patch (clipped at the slice
/// border) around the seed's voxel must lie in [minHU, maxHU].
SeedCheck checkSeed(const Volume<float>& ct, const ImageGeometry& geometry, int index, const Vec3& lps, int window,
                    double minHU, double maxHU);
/// The same on a volume node's image (any scalar type, no copy of the volume).
SeedCheck checkSeed(const VolumeNode& ct, int index, const Vec3& lps, int window, double minHU, double maxHU);
/// Window and range from the parameters (seedModel.window, seedCheck).
SeedCheck checkSeed(const VolumeNode& ct, int index, const Vec3& lps, const LiverSegmentationParameters& params);

} // namespace hepatica
