#include "phantom/PhantomVessels.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <vtkImageData.h>

namespace hepatica {

vtkSmartPointer<SegmentationNode> phantomVesselLabel(const Phantom& p, phantom::VesselKind kind) {
  const bool portal = kind == phantom::VesselKind::Portal;
  const phantom::VesselField field(p.vessels, kind, 1.0);
  if (field.empty()) throw std::invalid_argument(std::string("phantom: no ") + (portal ? "portal" : "hepatic") + " veins");
  int dims[3];
  p.ct->imageData()->GetDimensions(dims);
  const ImageGeometry& g = p.ct->geometry();
  auto seg = vtkSmartPointer<SegmentationNode>::New();
  seg->setName(portal ? "Phantom portal veins" : "Phantom hepatic veins");
  seg->setGrid(dims, g);
  seg->addSegment(portal ? "Portal veins" : "Hepatic veins", portal ? Color{0.85, 0.3, 0.55} : Color{0.3, 0.45, 0.9});
  auto* out = static_cast<uint8_t*>(seg->layer(0)->GetScalarPointer());
  // Only the voxels of the field's box can lie inside a tube.
  const Vec3 lo = g.physicalToIndex(field.box().lo), hi = g.physicalToIndex(field.box().hi);
  int from[3], to[3];
  for (int a = 0; a < 3; ++a) {
    from[a] = std::clamp(int(std::floor(std::min(lo[a], hi[a]))), 0, dims[a] - 1);
    to[a] = std::clamp(int(std::ceil(std::max(lo[a], hi[a]))), 0, dims[a] - 1);
  }
  for (int k = from[2]; k <= to[2]; ++k)
    for (int j = from[1]; j <= to[1]; ++j)
      for (int i = from[0]; i <= to[0]; ++i)
        if (field.eval(g.indexToPhysical({double(i), double(j), double(k)})) <= 0)
          out[(size_t(k) * dims[1] + j) * dims[0] + i] = 1;
  seg->layer(0)->Modified();
  return seg;
}

} // namespace hepatica
