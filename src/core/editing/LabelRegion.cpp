#include "editing/LabelRegion.h"

#include <algorithm>
#include <stdexcept>

#include <vtkImageData.h>
#include <vtkTemplateAliasMacro.h>

#include "scene/SegmentationNode.h"

namespace hepatica {

namespace {

template <class T> bool matches(T value, int label) {
  return label == 0 ? value != T(0) : value == static_cast<T>(label);
}

template <class T> Box boundsOf(const T* p, const int d[3], int label) {
  Box b{{d[0], d[1], d[2]}, {0, 0, 0}};
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j) {
      const T* row = p + (size_t(k) * d[1] + j) * d[0];
      int first = -1, last = -1;
      for (int i = 0; i < d[0]; ++i)
        if (matches(row[i], label)) {
          if (first < 0) first = i;
          last = i;
        }
      if (first < 0) continue;
      b.lo = {std::min(b.lo[0], first), std::min(b.lo[1], j), std::min(b.lo[2], k)};
      b.hi = {std::max(b.hi[0], last + 1), std::max(b.hi[1], j + 1), std::max(b.hi[2], k + 1)};
    }
  if (b.hi[0] <= b.lo[0]) return Box{};
  return b;
}

template <class T> void copyOut(const T* p, const int d[3], int label, const Box& box, unsigned char* out) {
  for (int k = box.lo[2]; k < box.hi[2]; ++k)
    for (int j = box.lo[1]; j < box.hi[1]; ++j) {
      const T* row = p + (size_t(k) * d[1] + j) * d[0];
      for (int i = box.lo[0]; i < box.hi[0]; ++i) *out++ = matches(row[i], label) ? 1 : 0;
    }
}

} // namespace

Box labelBounds(vtkImageData* image, int label) {
  if (!image || image->GetNumberOfPoints() == 0) return Box{};
  if (image->GetNumberOfScalarComponents() != 1)
    throw std::invalid_argument("label image must have one component");
  int d[3];
  image->GetDimensions(d);
  Box b;
  switch (image->GetScalarType()) {
    vtkTemplateAliasMacro(b = boundsOf(static_cast<const VTK_TT*>(image->GetScalarPointer()), d, label));
    default: throw std::invalid_argument("unsupported label image scalar type");
  }
  return b;
}

Box grownBox(const Box& box, int margin, const int dims[3]) {
  Box g;
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = std::max(0, box.lo[a] - margin);
    g.hi[a] = std::min(dims[a], box.hi[a] + margin);
  }
  return g;
}

CroppedMask cropLabel(vtkImageData* image, const ImageGeometry& geometry, int label, int margin) {
  CroppedMask out;
  out.geometry = geometry;
  const Box tight = labelBounds(image, label);
  if (tight.empty()) return out;
  int d[3];
  image->GetDimensions(d);
  out.box = grownBox(tight, margin, d);
  out.mask = vtkSmartPointer<vtkImageData>::New();
  out.mask->SetDimensions(out.box.size(0), out.box.size(1), out.box.size(2));
  out.mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* dst = static_cast<unsigned char*>(out.mask->GetScalarPointer());
  switch (image->GetScalarType()) {
    vtkTemplateAliasMacro(copyOut(static_cast<const VTK_TT*>(image->GetScalarPointer()), d, label, out.box, dst));
    default: throw std::invalid_argument("unsupported label image scalar type");
  }
  out.geometry.origin = geometry.indexToPhysical({double(out.box.lo[0]), double(out.box.lo[1]), double(out.box.lo[2])});
  return out;
}

CroppedMask cropSegment(const SegmentationNode& node, const std::string& segmentId, int margin) {
  const Segment* s = node.segment(segmentId);
  if (!s) throw std::invalid_argument("no segment '" + segmentId + "' in " + node.name());
  return cropLabel(node.layer(s->layer), node.geometry(), s->labelValue, margin);
}

} // namespace hepatica
