#pragma once
// Stage 6: the semi-automatic liver segmentation of the paper end to end:
// seeds -> seed probability (§2.1) -> volume of interest -> MRL (§2.2-2.3)
// -> anisotropy (§2.4) -> graph cut (§2.5) -> anatomical post-processing
// (§2.6) -> liver mask on the CT grid and its surface.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "mesh/LabelSurface.h"
#include "scene/ImageGeometry.h"
#include "segmentation/AdaptiveSeedModel.h"
#include "segmentation/AnatomicalPostProcessing.h"
#include "segmentation/BoundaryRefinement.h"
#include "segmentation/LiverGraphCut.h"
#include "segmentation/LocalAnisotropy.h"
#include "segmentation/MultiSliceRelaxationLabeling.h"
#include "segmentation/SeedProbabilityModel.h"
#include "segmentation/TouchingOrganSeparation.h"
#include "segmentation/WindowCompensation.h"
#include "segmentation/Volume.h"
#include "util/Progress.h"

namespace hepatica {

class MarkupsNode;
class SegmentationNode;
class VolumeNode;

struct LiverSegmentationParameters {
  SeedModelParameters seedModel;
  /// A global model grown from the seeds joins theirs (fourth round; not in the paper).
  AdaptiveModelParameters adaptiveModel;
  /// Grey-dilate the seed probability in-plane by window/2 before the MRL
  /// (compensates the window's erosion at the liver border; not in the paper).
  bool compensateWindow = true;
  /// The intensity gate of that dilation (fourth round; gateSigmas 0 = plain dilation).
  WindowCompensationParameters windowCompensation;
  MRLParameters mrl;
  AnisotropyParameters anisotropy;
  GraphCutParameters graphCut;
  /// 3D separation of organs touching the liver by their neck, before the
  /// post-processing (not in the paper).
  OrganSeparationParameters separation;
  PostProcessingParameters postProcessing;
  /// Narrow-band 3D cut on the CT after the post-processing, then holes and
  /// the largest component again (not in the paper).
  RefinementParameters refinement;

  // Volume of interest: bounding box of the seed-connected region where the
  // seed probability exceeds voiThreshold, grown by voiMarginMM.
  double voiThreshold = 0.1;
  double voiMarginMM = 15.0;
  /// The VOI is searched on a map sampled every voiStride voxels (x, y, z);
  /// the full-resolution probability is then computed only inside it.
  /// 1 = the full map (the first version).
  int voiStride = 2;
  // Input checks: the mean CT number around each seed must lie in this range.
  double minSeedHU = -100.0, maxSeedHU = 300.0;

  int threads = 2;                 ///< 0 = all hardware threads
  bool keepIntermediateMaps = false;
  bool computeSurface = true;
  LabelSurfaceOptions surface;

  /// Everything as in the paper (2D slice-by-slice cut, 8-neighbourhood).
  static LiverSegmentationParameters paper();
  /// The best pipeline measured on the phantoms (docs/segmentation.md).
  static LiverSegmentationParameters best();
};

void to_json(nlohmann::json& j, const LiverSegmentationParameters& p);
/// Missing keys keep their defaults; unknown keys throw std::invalid_argument.
void from_json(const nlohmann::json& j, LiverSegmentationParameters& p);
/// `base` with the keys of a parameter file (`--params`, the GUI's Load) on
/// top; unknown keys throw std::invalid_argument naming them as written.
LiverSegmentationParameters withParameterPatch(const LiverSegmentationParameters& base, const nlohmann::json& patch);

struct StageTiming {
  std::string stage;
  double seconds = 0;
};

struct LiverSegmentationResult {
  Mask mask;                     ///< on the CT grid, 1 = liver
  Box voi;                       ///< the volume of interest (CT voxel indices)
  // Intermediate maps on the volume of interest (only with keepIntermediateMaps).
  Volume<float> probability, mrl, anisotropy;
  Mask graphCut;
  vtkSmartPointer<vtkPolyData> surface; ///< LPS mm, when computeSurface
  std::vector<StageTiming> timings;
  /// The intensity models of P*: one per seed, then the grown global model (adaptiveModel).
  std::vector<SeedGaussian> models;
  /// The adaptive model's region over the seeds' own (0 = adaptiveModel off).
  double modelGrowth = 0;
  /// The adaptive model's grown region (its window-mean median and spread; zeros when off).
  AdaptiveModelInfo modelRegion;
  double noiseSigma = 0;         ///< delta used by the graph cut (HU)
  size_t graphNodes = 0;
  double totalSeconds() const;
  nlohmann::json report() const; ///< timings and statistics
};

/// Core entry: `ct` in HU on a grid placed by `geometry`, seeds in LPS mm.
/// Throws std::invalid_argument for bad input (no seeds, a seed outside the
/// volume or outside [minSeedHU, maxSeedHU], a volume that is not a CT, an
/// empty result) and Cancelled when `progress` is cancelled.
LiverSegmentationResult segmentLiver(const Volume<float>& ct, const ImageGeometry& geometry,
                                     const std::vector<Vec3>& seedsLPS,
                                     const LiverSegmentationParameters& params = {},
                                     Progress& progress = noProgress());
LiverSegmentationResult segmentLiver(const VolumeNode& ct, const std::vector<Vec3>& seedsLPS,
                                     const LiverSegmentationParameters& params = {},
                                     Progress& progress = noProgress());
/// Seeds = the defined control points of a point list.
LiverSegmentationResult segmentLiver(const VolumeNode& ct, const MarkupsNode& seeds,
                                     const LiverSegmentationParameters& params = {},
                                     Progress& progress = noProgress());

/// Bounding box (+ margin in mm, clipped to the grid) of the region where
/// `prob` > threshold that is 26-connected to a seed (searched on a 2x2x1
/// max-pooled grid for speed). Cancelled stops it within a slice of the
/// thresholding or a slice's worth of the flood fill.
Box volumeOfInterest(const Volume<float>& prob, const std::vector<std::array<int, 3>>& seeds, double threshold,
                     double marginMM, Progress& progress = noProgress());

/// The same from a map sampled every `stride` voxels (seedProbabilityStrided);
/// `dims`, `spacing` and `seeds` are those of the full grid.
Box volumeOfInterestStrided(const Volume<float>& coarse, int stride, const std::array<int, 3>& dims,
                            const std::array<double, 3>& spacing, const std::vector<std::array<int, 3>>& seeds,
                            double threshold, double marginMM, Progress& progress = noProgress());

/// A float map on the volume of interest expanded to the CT grid (0 outside).
Volume<float> expandToGrid(const Volume<float>& voiMap, const Box& voi, int nx, int ny, int nz);

/// A segmentation node on the CT's grid with one segment (label 1).
vtkSmartPointer<SegmentationNode> liverSegmentationNode(const VolumeNode& ct, const Mask& mask,
                                                        const std::string& segmentName = "Liver");

} // namespace hepatica
