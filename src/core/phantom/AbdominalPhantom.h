#pragma once
// The built-in demo case: a synthetic contrast-enhanced (portal venous
// phase) abdominal CT with its SLIVER07-style ground-truth liver label.
// See docs/phantom.md for the anatomy, the CT numbers and the timings.
#include <array>
#include <cstdint>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "phantom/VesselTree.h"
#include "scene/ImageGeometry.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "util/Progress.h"

namespace hepatica {

struct PhantomOptions {
  std::array<int, 3> size{384, 384, 120}; ///< voxels; each >= 32 (z >= 8), at most 1024
  Vec3 spacing{0.75, 0.75, 2.0};          ///< mm; in-plane 0.55-0.8, slices 1-3
  uint64_t seed = 1;
  double noiseSigma = 15;          ///< HU; 10-30, or 0 for a noise-free image
  double noiseCorrelationMM = 0.5; ///< in-plane correlation length of the noise (0.2-2)
  double liverHU = 100;            ///< parenchyma (40-200)
  double liverInhomogeneityHU = 10;///< peak smooth variation of the parenchyma (0-30)
  double tumourHU = 50;            ///< mean tumour CT number (-50-200)
  int tumourCount = 2;             ///< 0-5
  /// Closed liver surface in LPS mm (any units/placement: it is centred and
  /// scaled into the right upper abdomen); null = procedural liver.
  vtkSmartPointer<vtkPolyData> liverMesh;
  bool organMap = true;            ///< also produce the multi-label organ map
};

struct PhantomTumour {
  Vec3 centre;
  double radius;
  double hu;
};

struct Phantom {
  vtkSmartPointer<VolumeNode> ct;               ///< signed short HU
  vtkSmartPointer<SegmentationNode> liverLabel; ///< one segment "Liver" (label 1)
  vtkSmartPointer<SegmentationNode> organs;     ///< segments with label value = phantom::Organ id, or null
  /// LPS points of parenchyma, [0] right lobe, [1] left lobe: every voxel
  /// within 10 mm is labelled liver, no vessel or tumour within 4 mm. A lobe
  /// the grid does not show well enough gets no seed.
  std::vector<Vec3> seeds;
  double seedClearanceMM = 0; ///< estimated distance of the seeds to the label boundary (implicit shapes)
  double liverVolumeML = 0;                     ///< volume of the label
  double liverShapeVolumeML = 0;                ///< volume of the liver shape before IVC/gallbladder cut-outs
  std::vector<phantom::VesselSegment> vessels;  ///< portal and hepatic trees (LPS mm)
  std::vector<PhantomTumour> tumours;
  vtkSmartPointer<vtkPolyData> liverMesh;       ///< mesh variant: the mesh as placed (LPS mm)
  size_t supersampledVoxels = 0;                ///< voxels that were near a boundary
};

/// Throws std::invalid_argument naming the offending option.
void validatePhantomOptions(const PhantomOptions& options);

/// Generates the phantom. Deterministic for a given seed and options,
/// independent of the number of threads. Throws std::invalid_argument for
/// bad options and Cancelled when `progress` is cancelled.
Phantom generatePhantom(const PhantomOptions& options, Progress& progress = noProgress());

/// LPS centre of the phantom's grid (the body frame of docs/phantom.md).
Vec3 phantomGridCentre();

} // namespace hepatica
