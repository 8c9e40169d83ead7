#include "mesh/LabelSurface.h"

#include <algorithm>

#include <vtkFlyingEdges3D.h>
#include <vtkImageCast.h>
#include <vtkImageConstantPad.h>
#include <vtkImageData.h>
#include <vtkImageGaussianSmooth.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

namespace hepatica {

namespace {
vtkSmartPointer<vtkImageData> paddedFloatMask(vtkImageData* mask) {
  // One voxel of background all round so the iso-surface closes at the border.
  vtkNew<vtkImageCast> cast;
  cast->SetInputData(mask);
  cast->SetOutputScalarTypeToFloat();
  vtkNew<vtkImageConstantPad> pad;
  pad->SetInputConnection(cast->GetOutputPort());
  int ext[6];
  mask->GetExtent(ext);
  pad->SetOutputWholeExtent(ext[0] - 2, ext[1] + 2, ext[2] - 2, ext[3] + 2, ext[4] - 2, ext[5] + 2);
  pad->SetConstant(0.0);
  pad->Update();
  return pad->GetOutput();
}

// Binarise in place so any nonzero label value counts as inside.
void binarise(vtkImageData* img) {
  auto* p = static_cast<float*>(img->GetScalarPointer());
  const vtkIdType n = img->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i) p[i] = p[i] != 0.0f ? 1.0f : 0.0f;
}
} // namespace

vtkSmartPointer<vtkPolyData> surfaceFromMask(vtkImageData* mask, const ImageGeometry& geometry,
                                             const LabelSurfaceOptions& options, Progress& progress) {
  progress.report(0.0, "extracting surface");
  vtkSmartPointer<vtkImageData> field = paddedFloatMask(mask);
  binarise(field);
  if (options.maskSmoothingVoxels > 0) {
    vtkNew<vtkImageGaussianSmooth> smooth;
    smooth->SetInputData(field);
    const double s = options.maskSmoothingVoxels;
    smooth->SetStandardDeviations(s, s, s);
    smooth->SetRadiusFactors(2.5, 2.5, 2.5);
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
