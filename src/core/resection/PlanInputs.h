#pragma once
// The inputs of a hepatectomy plan as the user has them - closed surface
// meshes or labelmaps, in any mix - brought onto one voxel grid: a labelmap
// liver keeps its own grid, a mesh liver is voxelised onto an axis-aligned
// grid covering it and every vessel mesh. Shared by `hepatica-cli
// resection` (files) and the Resection module (scene nodes).
#include <string>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "resection/HepatectomyPlan.h"

namespace hepatica {

/// A mesh (kept as polydata) or a labelmap (nonzero = inside); `name`
/// (a path or a node name) is what error messages say.
struct PlanSource {
  std::string name;
  vtkSmartPointer<vtkPolyData> mesh;
  PlacedMask mask;
  bool isMesh() const { return mesh != nullptr; }
};

/// Reads a mesh (.vtk .vtp .stl .obj .ply) or a labelmap; throws io::IOError naming the path.
PlanSource readPlanSource(const std::string& path);

/// The liver's grid: a labelmap's own, or `spacing` mm covering the liver
/// mesh and every mesh among `others` plus 3 voxels. Throws io::IOError
/// when a mesh encloses no voxel.
PlacedMask planGrid(const PlanSource& liver, const std::vector<const PlanSource*>& others, double spacing);

/// A vessel or tumour on the liver's grid (voxelised or resampled to the nearest voxel).
Mask onPlanGrid(const PlanSource& source, const PlacedMask& grid);

/// Everything planHepatectomy needs; the liver mesh (if any) is kept as the surface.
HepatectomyInputs planInputs(const PlanSource& liver, const PlanSource& portal, const PlanSource& hepatic,
                             double spacing);

} // namespace hepatica
