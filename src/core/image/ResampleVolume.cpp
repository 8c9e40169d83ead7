#include "image/ResampleVolume.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkImageReslice.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

namespace hepatica {

namespace {

struct ProgressBridge {
  Progress* progress;
  vtkImageReslice* reslice;
};

// VTK calls this from inside its executive (possibly on its own threads):
// never let Cancelled propagate through VTK, ask the filter to abort instead.
void onVtkProgress(vtkObject*, unsigned long, void* clientData, void* callData) {
  auto* bridge = static_cast<ProgressBridge*>(clientData);
  double fraction = callData ? *static_cast<double*>(callData) : 0.0;
  try {
    bridge->progress->report(fraction, "Resampling");
  } catch (const Cancelled&) {
    bridge->reslice->SetAbortExecute(1);
  }
}

void configureInterpolation(vtkImageReslice* reslice, Interpolation interpolation) {
  switch (interpolation) {
  case Interpolation::Nearest: reslice->SetInterpolationModeToNearestNeighbor(); break;
  case Interpolation::Linear: reslice->SetInterpolationModeToLinear(); break;
  case Interpolation::Cubic: reslice->SetInterpolationModeToCubic(); break;
  }
}

} // namespace

ImageGeometry resampledGeometry(const int dims[3], const ImageGeometry& geometry, const Vec3& spacing,
                                int newDims[3]) {
  ImageGeometry out = geometry;
  out.spacing = spacing;
  for (int a = 0; a < 3; ++a) {
    if (!(spacing[a] > 0)) throw std::invalid_argument("resample: spacing must be positive");
    double extent = dims[a] * geometry.spacing[a];
    newDims[a] = std::max(1, static_cast<int>(std::lround(extent / spacing[a])));
  }
  // Keep the box's first corner (half a voxel before the first centre) fixed.
  for (int r = 0; r < 3; ++r) {
    double shift = 0.0;
    for (int a = 0; a < 3; ++a) shift += geometry.direction[r][a] * 0.5 * (spacing[a] - geometry.spacing[a]);
    out.origin[r] = geometry.origin[r] + shift;
  }
  return out;
}

ResampledImage resampleToGrid(vtkImageData* image, const ImageGeometry& geometry, const int targetDims[3],
                              const ImageGeometry& target, Interpolation interpolation, Progress& progress) {
  if (!image || image->GetNumberOfPoints() == 0) throw std::invalid_argument("resample: empty image");
  progress.check();
  // Output voxel index -> LPS -> input voxel index: the reslice axes.
  vtkNew<vtkMatrix4x4> lpsToInput;
  vtkMatrix4x4::Invert(geometry.ijkToLPS(), lpsToInput);
  vtkNew<vtkMatrix4x4> axes;
  vtkMatrix4x4::Multiply4x4(lpsToInput, target.ijkToLPS(), axes);

  // The input must be in voxel indices for the axes to be right.
  vtkNew<vtkImageData> input;
  input->ShallowCopy(image);
  input->SetOrigin(0, 0, 0);
  input->SetSpacing(1, 1, 1);

  vtkNew<vtkImageReslice> reslice;
  reslice->SetInputData(input);
  reslice->SetResliceAxes(axes);
  reslice->SetOutputOrigin(0, 0, 0);
  reslice->SetOutputSpacing(1, 1, 1);
  reslice->SetOutputExtent(0, targetDims[0] - 1, 0, targetDims[1] - 1, 0, targetDims[2] - 1);
  reslice->SetBackgroundLevel(image->GetScalarRange()[0]);
  configureInterpolation(reslice, interpolation);

  ProgressBridge bridge{&progress, reslice};
  vtkNew<vtkCallbackCommand> observer;
  observer->SetCallback(onVtkProgress);
  observer->SetClientData(&bridge);
  reslice->AddObserver(vtkCommand::ProgressEvent, observer);
  reslice->Update();
  progress.check(); // cancelled while VTK ran: drop the partial result

  ResampledImage out;
  out.image = vtkSmartPointer<vtkImageData>::New();
  out.image->ShallowCopy(reslice->GetOutput());
  out.image->SetOrigin(0, 0, 0);
  out.image->SetSpacing(1, 1, 1);
  out.geometry = target;
  progress.report(1.0, "Resampled");
  return out;
}

ResampledImage resampleVolume(vtkImageData* image, const ImageGeometry& geometry, const Vec3& spacing,
                              Interpolation interpolation, Progress& progress) {
  if (!image || image->GetNumberOfPoints() == 0) throw std::invalid_argument("resample: empty image");
  int dims[3];
  image->GetDimensions(dims);
  int newDims[3];
  ImageGeometry target = resampledGeometry(dims, geometry, spacing, newDims);
  return resampleToGrid(image, geometry, newDims, target, interpolation, progress);
}

} // namespace hepatica
