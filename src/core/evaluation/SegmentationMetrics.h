#pragma once
// Segmentation accuracy as in the MICCAI SLIVER07 liver evaluation (Heimann
// et al., IEEE TMI 2009), exactly as defined in
// ../shared/notes/sliver07-metrics.md and docs/evaluation.md:
//   A = segmentation, B = reference (binary masks on one voxel grid)
//   VOE [%]  = 100 (1 - |A∩B| / |A∪B|)
//   RVD [%]  = 100 (|A| - |B|) / |B|            (signed; negative = under-segmentation)
//   border   = object voxels with at least one of their 26 neighbours outside
//              the object (voxels outside the image count as outside)
//   for every border voxel of A the Euclidean distance [mm] to the closest
//   border voxel of B, and vice versa; both sets pooled:
//   ASD = mean, RMSD = sqrt(mean of squares), MSD = maximum
//   score(e) = max(100 - 25 |e| / ē, 0), ē = VOE 6.4, RVD 4.7, ASD 1.0,
//   RMSD 1.8, MSD 19; total = mean of the five scores.
// Distances use an exact anisotropic Euclidean distance transform of the
// other mask's border voxels over the bounding box of both masks, so they
// equal a brute-force nearest-border search.
//
// Edge cases: both masks empty -> std::invalid_argument (nothing to compare).
// Exactly one empty -> VOE 100; RVD -100 (empty segmentation) or +inf (empty
// reference); ASD/RMSD/MSD +inf (a border voxel without counterpart has no
// finite distance); every score of an infinite error is 0.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/ImageGeometry.h"
#include "util/Progress.h"

class vtkImageData;

namespace hepatica {

class SegmentationNode;
class VolumeNode;

/// The human rater's errors ē of SLIVER07 (an error equal to them scores 75).
namespace sliver_rater {
constexpr double VOE = 6.4, RVD = 4.7, ASD = 1.0, RMSD = 1.8, MSD = 19.0;
}

struct SliverScores {
  double voe = 0, rvd = 0, asd = 0, rmsd = 0, msd = 0;
  double total = 0;  // mean of the five
};

struct SegmentationMetrics {
  double voe = 0;   // [%]
  double rvd = 0;   // [%], signed
  double asd = 0;   // [mm]
  double rmsd = 0;  // [mm]
  double msd = 0;   // [mm]
  SliverScores scores;

  std::uint64_t segmentationVoxels = 0, referenceVoxels = 0, intersectionVoxels = 0;
  std::uint64_t segmentationBorderVoxels = 0, referenceBorderVoxels = 0;
  /// Voxel (i, j, k) where the maximum distance occurs (for "jump to the
  /// largest error"); {-1, -1, -1} when MSD is not finite.
  std::array<int, 3> msdVoxel{-1, -1, -1};
  /// Whether msdVoxel is a border voxel of the segmentation (else of the reference).
  bool msdOnSegmentation = true;
};

struct EvaluationOptions {
  /// Worker threads for the distance transform; 0 = hardware concurrency.
  /// Results are bit-identical for every thread count.
  int threads = 0;
};

/// max(100 - 25 |error| / rater, 0); 0 for infinite or NaN errors.
double sliverScore(double error, double raterError);
/// The five scores and their mean from the five errors.
SliverScores sliverScores(double voe, double rvd, double asd, double rmsd, double msd);

/// Masks as x-fastest buffers of dims[0]*dims[1]*dims[2] bytes (nonzero =
/// object); spacing in mm along i, j, k (the grid's axes are orthonormal).
SegmentationMetrics evaluateMasks(const std::uint8_t* segmentation, const std::uint8_t* reference,
                                  const std::array<int, 3>& dims, const Vec3& spacing,
                                  const EvaluationOptions& options = {}, Progress& progress = noProgress());

/// Images in voxel indices (any scalar type, one component, nonzero = object)
/// placed by their geometries. Dimensions, spacing, origin and direction must
/// agree, else std::invalid_argument naming both grids.
SegmentationMetrics evaluateMasks(vtkImageData* segmentation, const ImageGeometry& segmentationGeometry,
                                  vtkImageData* reference, const ImageGeometry& referenceGeometry,
                                  const EvaluationOptions& options = {}, Progress& progress = noProgress());

/// One segment of each node (std::invalid_argument when an ID is missing).
SegmentationMetrics evaluateSegmentation(const SegmentationNode& segmentation, const std::string& segmentId,
                                         const SegmentationNode& reference, const std::string& referenceId,
                                         const EvaluationOptions& options = {}, Progress& progress = noProgress());

/// Label volumes: object = voxels equal to the label, or any nonzero voxel
/// when the label is 0.
SegmentationMetrics evaluateLabelVolumes(const VolumeNode& segmentation, int segmentationLabel,
                                         const VolumeNode& reference, int referenceLabel,
                                         const EvaluationOptions& options = {}, Progress& progress = noProgress());

/// Object mask (0/1) of a one-component image of any scalar type: voxels
/// equal to `label`, or every nonzero voxel when label is 0.
std::vector<std::uint8_t> labelMask(vtkImageData* image, int label);

/// Throws std::invalid_argument unless the two grids match (tolerances:
/// spacing 1e-5 relative, origin 1e-3 of the smallest spacing, direction 1e-5).
void requireSameGrid(const std::array<int, 3>& segmentationDims, const ImageGeometry& segmentationGeometry,
                     const std::array<int, 3>& referenceDims, const ImageGeometry& referenceGeometry);

/// The individual border distances behind ASD/RMSD/MSD, for review displays
/// and for testing: one entry per border voxel, in raster order (i fastest).
struct BorderDistance {
  std::array<int, 3> ijk;
  double mm;  // +inf when the other mask is empty
};
struct BorderDistances {
  std::vector<BorderDistance> segmentationToReference;  // from each border voxel of the segmentation
  std::vector<BorderDistance> referenceToSegmentation;  // from each border voxel of the reference
};
BorderDistances borderDistances(const std::uint8_t* segmentation, const std::uint8_t* reference,
                                const std::array<int, 3>& dims, const Vec3& spacing,
                                const EvaluationOptions& options = {}, Progress& progress = noProgress());

} // namespace hepatica
