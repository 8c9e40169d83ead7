#include "resection/LiverGrid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <vtkImageData.h>
#include <vtkImageStencilData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataToImageStencil.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include "scene/SegmentationNode.h"

namespace hepatica {

PlacedMask gridCovering(const std::array<double, 6>& bounds, double spacing, double margin) {
  if (!(spacing > 0)) throw std::invalid_argument("grid spacing must be > 0 mm");
  PlacedMask g;
  int n[3];
  for (int a = 0; a < 3; ++a) {
    const double lo = bounds[2 * a] - margin, hi = bounds[2 * a + 1] + margin;
    if (!(hi > lo)) throw std::invalid_argument("empty bounds for the voxel grid");
    n[a] = int(std::ceil((hi - lo) / spacing)) + 1;
    g.geometry.origin[a] = lo;
    g.geometry.spacing[a] = spacing;
  }
  if (double(n[0]) * n[1] * n[2] > 2.0e9)
    throw std::invalid_argument("voxel grid too large (" + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" +
                                std::to_string(n[2]) + "): use a coarser spacing");
  g.mask = Mask(n[0], n[1], n[2], g.geometry.spacing, 0);
  return g;
}

void voxeliseSurface(vtkPolyData* surface, PlacedMask& grid) {
  // Into voxel-index space first, so oblique grids voxelise like axis-aligned ones.
  vtkNew<vtkMatrix4x4> toIndex;
  vtkMatrix4x4::Invert(grid.geometry.ijkToLPS(), toIndex);
  vtkNew<vtkTransform> transform;
  transform->SetMatrix(toIndex);
  vtkNew<vtkTransformPolyDataFilter> move;
  move->SetInputData(surface);
  move->SetTransform(transform);
  move->Update();
  const auto n = grid.dims();
  vtkNew<vtkPolyDataToImageStencil> stencil;
  stencil->SetInputConnection(move->GetOutputPort());
  stencil->SetOutputOrigin(0, 0, 0);
  stencil->SetOutputSpacing(1, 1, 1);
  stencil->SetOutputWholeExtent(0, n[0] - 1, 0, n[1] - 1, 0, n[2] - 1);
  stencil->Update();
  vtkImageStencilData* data = stencil->GetOutput();
  std::fill(grid.mask.data.begin(), grid.mask.data.end(), 0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      int iter = 0, r1, r2;
      while (data->GetNextExtent(r1, r2, 0, n[0] - 1, j, k, iter))
        for (int i = r1; i <= r2; ++i) grid.mask.at(i, j, k) = 1;
    }
}

namespace {

bool hasLabel(const Segment& s, int label) {
  auto original = s.tags.find("OriginalLabelValue");
  if (original != s.tags.end()) return original->second == std::to_string(label);
  return s.labelValue == label;
}

} // namespace

PlacedMask maskFromSegmentation(const SegmentationNode& node, int label, const std::string& what) {
  if (!node.hasGrid()) throw std::invalid_argument(what + ": segmentation has no voxel grid");
  int dims[3];
  node.dimensions(dims);
  PlacedMask out;
  out.geometry = node.geometry();
  out.mask = Mask(dims[0], dims[1], dims[2], out.geometry.spacing, 0);
  bool any = false;
  for (const Segment& s : node.segments()) {
    if (label != 0 && !hasLabel(s, label)) continue;
    any = true;
    auto m = node.segmentMask(s.id);
    const auto* in = static_cast<const uint8_t*>(m->GetScalarPointer());
    for (size_t v = 0; v < out.mask.size(); ++v) out.mask.data[v] |= in[v] ? 1 : 0;
  }
  if (!any) throw std::invalid_argument(what + (label ? ": no segment with label " + std::to_string(label) : ": no segments"));
  return out;
}

Mask resampleNearest(const PlacedMask& source, const PlacedMask& target) {
  Mask out(target.mask.nx, target.mask.ny, target.mask.nz, target.mask.spacing, 0);
  if (source.geometry.approxEquals(target.geometry) && source.mask.sameGrid(target.mask)) return source.mask;
  // index_source = M * index_target (both affine): columns of M from three unit steps.
  vtkNew<vtkMatrix4x4> toSource;
  vtkMatrix4x4::Invert(source.geometry.ijkToLPS(), toSource);
  vtkNew<vtkMatrix4x4> m;
  vtkMatrix4x4::Multiply4x4(toSource, target.geometry.ijkToLPS(), m);
  const Mask& s = source.mask;
  for (int k = 0; k < out.nz; ++k)
    for (int j = 0; j < out.ny; ++j)
      for (int i = 0; i < out.nx; ++i) {
        int idx[3];
        for (int r = 0; r < 3; ++r)
          idx[r] = int(std::lround(m->GetElement(r, 0) * i + m->GetElement(r, 1) * j + m->GetElement(r, 2) * k +
                                   m->GetElement(r, 3)));
        if (s.contains(idx[0], idx[1], idx[2])) out.at(i, j, k) = s.at(idx[0], idx[1], idx[2]) ? 1 : 0;
      }
  return out;
}

PlacedMask cropPlaced(const PlacedMask& m, const Box& box) {
  PlacedMask out;
  out.mask = crop(m.mask, box);
  out.geometry = m.geometry;
  out.geometry.origin = m.position(box.lo[0], box.lo[1], box.lo[2]);
  return out;
}

} // namespace hepatica
