#include "mesh/LabelSurface.h"

#include <algorithm>
#include <array>

#include <vtkFlyingEdges3D.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageGaussianSmooth.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "util/HugePageAllocator.h"

namespace hepatica {

namespace {
/// Index box [lo, hi] (inclusive, in the mask's extent) of the nonzero
/// voxels of component 0; empty (lo > hi) when there are none.
std::array<int, 6> nonzeroExtent(vtkImageData* mask) {
  int ext[6];
  mask->GetExtent(ext);
  std::array<int, 6> box{ext[1] + 1, ext[0] - 1, ext[3] + 1, ext[2] - 1, ext[5] + 1, ext[4] - 1};
  vtkDataArray* a = mask->GetPointData()->GetScalars();
  const bool bytes = a->GetDataType() == VTK_UNSIGNED_CHAR && a->GetNumberOfComponents() == 1;
  const auto* p = bytes ? static_cast<const unsigned char*>(a->GetVoidPointer(0)) : nullptr;
  vtkIdType i = 0;
  for (int z = ext[4]; z <= ext[5]; ++z)
    for (int y = ext[2]; y <= ext[3]; ++y)
      for (int x = ext[0]; x <= ext[1]; ++x, ++i) {
        if (bytes ? p[i] == 0 : float(a->GetComponent(i, 0)) == 0.0f) continue;
        box[0] = std::min(box[0], x), box[1] = std::max(box[1], x);
        box[2] = std::min(box[2], y), box[3] = std::max(box[3], y);
        box[4] = std::min(box[4], z), box[5] = z;
      }
  return box;
}

/// The binarised mask as float, in one pass and one buffer (was a cast, a
/// padded copy and a binarised pass over the whole image). Only the nonzero
/// voxels' box plus `margin` (clamped to the mask) is kept, with two voxels
/// of background all round so the iso-surface closes at the image border.
/// The field keeps the mask's index coordinates (extent, origin, spacing), so
/// every value a smoothing of radius <= margin / 2 computes near the object,
/// and so every iso-surface point, is the same as on the whole image.
vtkSmartPointer<vtkImageData> paddedBinaryField(vtkImageData* mask, int margin) {
  int ext[6];
  mask->GetExtent(ext);
  std::array<int, 6> box = nonzeroExtent(mask);
  if (box[0] > box[1]) box = {ext[0], ext[1], ext[2], ext[3], ext[4], ext[5]};  // empty: the whole image, as before
  for (int a = 0; a < 3; ++a) {
    box[2 * a] = std::max(ext[2 * a], box[2 * a] - margin) - 2;
    box[2 * a + 1] = std::min(ext[2 * a + 1], box[2 * a + 1] + margin) + 2;
  }
  auto field = vtkSmartPointer<vtkImageData>::New();
  field->SetExtent(box.data());
  field->SetOrigin(mask->GetOrigin());
  field->SetSpacing(mask->GetSpacing());
  field->AllocateScalars(VTK_FLOAT, 1);
  auto* out = static_cast<float*>(field->GetScalarPointer());
  adviseHugePages(out, size_t(field->GetNumberOfPoints()) * sizeof(float));
  std::fill_n(out, field->GetNumberOfPoints(), 0.0f);
  vtkDataArray* a = mask->GetPointData()->GetScalars();
  const bool bytes = a->GetDataType() == VTK_UNSIGNED_CHAR && a->GetNumberOfComponents() == 1;
  const auto* p = bytes ? static_cast<const unsigned char*>(a->GetVoidPointer(0)) : nullptr;
  const vtkIdType row = vtkIdType(ext[1]) - ext[0] + 1, slice = row * (vtkIdType(ext[3]) - ext[2] + 1);
  const vtkIdType outRow = vtkIdType(box[1]) - box[0] + 1, outSlice = outRow * (vtkIdType(box[3]) - box[2] + 1);
  // Only the part inside the mask's extent; the two-voxel rim stays 0.
  const int x0 = std::max(box[0], ext[0]), x1 = std::min(box[1], ext[1]);
  for (int z = std::max(box[4], ext[4]); z <= std::min(box[5], ext[5]); ++z)
    for (int y = std::max(box[2], ext[2]); y <= std::min(box[3], ext[3]); ++y) {
      float* o = out + (z - box[4]) * outSlice + (y - box[2]) * outRow + (x0 - box[0]);
      const vtkIdType i0 = (z - ext[4]) * slice + (y - ext[2]) * row + (x0 - ext[0]);
      for (vtkIdType k = 0; k <= x1 - x0; ++k)
        o[k] = (bytes ? p[i0 + k] != 0 : float(a->GetComponent(i0 + k, 0)) != 0.0f) ? 1.0f : 0.0f;
    }
  return field;
}
} // namespace

vtkSmartPointer<vtkPolyData> surfaceFromMask(vtkImageData* mask, const ImageGeometry& geometry,
                                             const LabelSurfaceOptions& options, Progress& progress) {
  progress.report(0.0, "extracting surface");
  const double sigma = std::max(0.0, options.maskSmoothingVoxels);
  const double radiusFactor = 2.5;
  // A voxel whose kernel the box cuts sees only background: twice the radius.
  const int margin = 2 * int(sigma * radiusFactor) + 1;
  vtkSmartPointer<vtkImageData> field = paddedBinaryField(mask, margin);
  if (sigma > 0) {
    vtkNew<vtkImageGaussianSmooth> smooth;
    smooth->SetInputData(field);
    smooth->SetStandardDeviations(sigma, sigma, sigma);
    smooth->SetRadiusFactors(radiusFactor, radiusFactor, radiusFactor);
    smooth->Update();
    field = smooth->GetOutput();
  }
  progress.report(0.25, "iso-surface");
  vtkNew<vtkFlyingEdges3D> iso;
  iso->SetInputData(field);
  iso->SetValue(0, 0.5);
  iso->ComputeNormalsOff();
  iso->ComputeGradientsOff();
  iso->ComputeScalarsOff();
  iso->Update();
  vtkSmartPointer<vtkPolyData> surface = iso->GetOutput();
  progress.report(0.5, "smoothing");
  if (options.smoothingIterations > 0 && surface->GetNumberOfPoints() > 0) {
    vtkNew<vtkWindowedSincPolyDataFilter> sinc;
    sinc->SetInputData(surface);
    sinc->SetNumberOfIterations(options.smoothingIterations);
    sinc->SetPassBand(options.passBand);
    sinc->BoundarySmoothingOff();
    sinc->FeatureEdgeSmoothingOff();
    sinc->NonManifoldSmoothingOn();
    sinc->NormalizeCoordinatesOn();
    sinc->Update();
    surface = sinc->GetOutput();
  }
  progress.report(0.7, "decimating");
  const vtkIdType n = surface->GetNumberOfPoints();
  if (options.targetVertices > 0 && n > options.targetVertices) {
    vtkNew<vtkQuadricDecimation> decimate;
    decimate->SetInputData(surface);
    decimate->SetTargetReduction(1.0 - double(options.targetVertices) / double(n));
    decimate->VolumePreservationOn();
    decimate->Update();
    surface = decimate->GetOutput();
  }
  progress.report(0.85, "placing in LPS");
  vtkNew<vtkTransform> toLPS;
  toLPS->SetMatrix(geometry.ijkToLPS());
  vtkNew<vtkTransformPolyDataFilter> place;
  place->SetInputData(surface);
  place->SetTransform(toLPS);
  place->Update();
  surface = place->GetOutput();
  if (options.computeNormals) {
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(surface);
    normals->ConsistencyOn();
    normals->AutoOrientNormalsOn(); // outward, whatever the handedness of IJK->LPS
    normals->SplittingOff();
    normals->Update();
    surface = normals->GetOutput();
  }
  progress.report(1.0);
  return surface;
}

} // namespace hepatica
