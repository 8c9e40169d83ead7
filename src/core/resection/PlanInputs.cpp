#include "resection/PlanInputs.h"

#include <algorithm>
#include <stdexcept>

#include "io/IOCommon.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"

namespace hepatica {

PlanSource readPlanSource(const std::string& path) {
  PlanSource in{path, nullptr, {}};
  const io::FileKind kind = io::detectFileKind(path);
  if (kind == io::FileKind::Model) {
    in.mesh = io::readModel(path)->polyData();
    if (!in.mesh || in.mesh->GetNumberOfPolys() == 0) throw io::IOError(path, "the mesh has no polygons");
    return in;
  }
  if (kind != io::FileKind::Volume && kind != io::FileKind::Segmentation) {
    io::detail::requireReadableFile(path);
    throw io::IOError(path, "neither a mesh (.vtk .vtp .stl .obj .ply) nor a labelmap (.seg.nrrd .nii.gz .nrrd .mha ...)");
  }
  try {
    in.mask = maskFromSegmentation(*io::readSegmentation(path), 0, path);
  } catch (const std::invalid_argument& e) {
    throw io::IOError(path, e.what());
  }
  if (countNonZero(in.mask.mask) == 0) throw io::IOError(path, "the labelmap is empty (no nonzero voxel)");
  return in;
}

PlacedMask planGrid(const PlanSource& liver, const std::vector<const PlanSource*>& others, double spacing) {
  if (!liver.mesh) return liver.mask;
  if (!(spacing > 0)) throw std::invalid_argument("grid spacing must be > 0 mm");
  std::array<double, 6> b;
  liver.mesh->GetBounds(b.data());
  for (const PlanSource* v : others) {
    if (!v || !v->mesh) continue;
    std::array<double, 6> vb;
    v->mesh->GetBounds(vb.data());
    for (int a = 0; a < 3; ++a) b[2 * a] = std::min(b[2 * a], vb[2 * a]), b[2 * a + 1] = std::max(b[2 * a + 1], vb[2 * a + 1]);
  }
  PlacedMask grid = gridCovering(b, spacing, 3.0 * spacing);
  voxeliseSurface(liver.mesh, grid);
  if (countNonZero(grid.mask) == 0) throw io::IOError(liver.name, "the mesh encloses no voxel (is it closed?)");
  return grid;
}

Mask onPlanGrid(const PlanSource& source, const PlacedMask& grid) {
  if (source.mesh) {
    PlacedMask m = grid;
    voxeliseSurface(source.mesh, m);
    if (countNonZero(m.mask) == 0) throw io::IOError(source.name, "the mesh encloses no voxel of the liver's grid");
    return m.mask;
  }
  return resampleNearest(source.mask, grid);
}

HepatectomyInputs planInputs(const PlanSource& liver, const PlanSource& portal, const PlanSource& hepatic,
                             double spacing) {
  HepatectomyInputs in;
  in.liver = planGrid(liver, {&portal, &hepatic}, spacing);
  in.portal = onPlanGrid(portal, in.liver);
  in.hepatic = onPlanGrid(hepatic, in.liver);
  in.liverSurface = liver.mesh;
  return in;
}

} // namespace hepatica
