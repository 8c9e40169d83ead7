#pragma once
// The liver of the phantom as a signed distance lattice: either procedural
// (deformed, smoothly blended lobes) or voxelised from a closed mesh.
#include <cstdint>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "phantom/Implicit.h"

namespace hepatica::phantom {

struct LiverModel {
  Lattice sdf;           ///< signed distance, mm (negative inside)
  Box box;               ///< tight bounding box of the liver
  double volumeML = 0;   ///< volume of the shape (lattice estimate)
  Vec3 rightLobe{}, leftLobe{}; ///< deep points of the two lobes (hints)
  Vec3 hilum{};          ///< porta hepatis, where the portal vein enters
  bool fromMesh = false;
  vtkSmartPointer<vtkPolyData> placedMesh; ///< mesh variant: the mesh as placed in LPS mm
  double eval(const Vec3& p) const { return sdf.sample(p); }
};

/// Procedural liver, deterministic from `seed`: a large right lobe, a
/// medial segment, a left lobe tapering to the patient's left and a
/// caudate lobe, smoothly blended, displaced by low-frequency noise and
/// cut by the diaphragm dome and the cavity wall.
LiverModel makeProceduralLiver(uint64_t seed);

/// Liver voxelised from a closed mesh. The mesh is centred in and scaled
/// (independently per axis) to layout::liverTargetBox(), because the
/// available liver meshes come in arbitrary units and placements.
/// Throws std::invalid_argument for an empty or non-closed-looking mesh.
LiverModel makeMeshLiver(vtkPolyData* mesh);

/// The lattice node inside `region` maximising
/// min(depth, maxDepth) - weight * distance to `target` (depth = -sdf).
Vec3 deepPointNear(const Lattice& sdf, const Box& region, const Vec3& target, double weight,
                   double maxDepth = 1e9);

} // namespace hepatica::phantom
