#pragma once
// The surface pipeline before spherical mapping: repair → (smooth) → remesh,
// as the paper (MeshFix, then resampling to 12k vertices). Used by the
// mapping code and by `hepatica-cli surface`.
#include <nlohmann/json_fwd.hpp>
#include <vtkSmartPointer.h>

#include "mesh/IsotropicRemeshing.h"
#include "mesh/MeshRepair.h"
#include "mesh/SurfaceSmoothing.h"
#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

struct SurfacePreparationOptions {
  /// Off: a mesh with any defect (SurfaceDefects::list) is refused instead.
  bool repair = true;
  MeshRepairOptions repairOptions;
  /// Smoothing iterations; 0 = no smoothing.
  int smoothingIterations = 0;
  SmoothingOptions smoothing; // its iterations field is replaced by smoothingIterations
  bool remesh = true;
  RemeshOptions remeshOptions;
};

struct SurfacePreparationResult {
  vtkSmartPointer<vtkPolyData> mesh; // closed, genus 0, outward
  bool repaired = false, smoothed = false, remeshed = false;
  SurfaceDefects defects; // of the input, when repair was off
  MeshRepairReport repair;
  SmoothingReport smoothing;
  RemeshReport remesh;
  MeshTopology topology; // of the output
  double volume = 0, area = 0;
  double seconds = 0;
};

/// Throws std::invalid_argument (MeshRepairRefused when repair refused) with
/// the reason when the result cannot be one closed genus-0 surface.
SurfacePreparationResult prepareSurface(vtkPolyData* input, const SurfacePreparationOptions& options = {},
                                        Progress& progress = noProgress());

/// The options the Surface module and `hepatica-cli surface` expose: remeshing
/// to `targetVertices` or to `targetEdgeLength` (vertices 12,000 when only an
/// edge length is given; both 0 = no remeshing), smoothing iterations (0 = none).
SurfacePreparationOptions surfacePreparationOptions(bool repair, const MeshRepairOptions& repairOptions,
                                                    int smoothingIterations, int targetVertices,
                                                    double targetEdgeLength);

/// Keys: repaired, repair{...fix counts...}, smoothed, remeshed, remesh{...},
/// vertices, faces, genus, euler_characteristic, closed, volume, area, seconds.
nlohmann::json toJson(const SurfacePreparationResult& result);
nlohmann::json toJson(const MeshRepairReport& report);

} // namespace hepatica
