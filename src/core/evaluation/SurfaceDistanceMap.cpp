#include "evaluation/SurfaceDistanceMap.h"

#include <cmath>
#include <stdexcept>

#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "editing/LabelRegion.h"

namespace hepatica {

namespace {
// Enough background around the crop for the mask smoothing's kernel.
constexpr int kCropMargin = 3;

vtkSmartPointer<vtkPolyData> surfaceOf(vtkImageData* image, const ImageGeometry& geometry, int label,
                                       const char* what, const LabelSurfaceOptions& options, Progress& progress) {
  if (!image) throw std::invalid_argument(std::string(what) + ": no image");
  CroppedMask crop = cropLabel(image, geometry, label, kCropMargin);
  if (!crop.mask) throw std::invalid_argument(std::string(what) + " is empty: nothing to measure");
  return surfaceFromMask(crop.mask, crop.geometry, options, progress);
}
} // namespace

SurfaceDistanceMap surfaceDistanceMap(vtkImageData* segmentation, const ImageGeometry& segmentationGeometry,
                                      int segmentationLabel, vtkImageData* reference,
                                      const ImageGeometry& referenceGeometry, int referenceLabel,
                                      const SurfaceDistanceOptions& options, Progress& progress) {
  Progress segSurface = progress.sub(0.0, 0.3), refSurface = progress.sub(0.3, 0.6);
  SurfaceDistanceMap out;
  out.surface = surfaceOf(segmentation, segmentationGeometry, segmentationLabel, "segmentation", options.surface,
                          segSurface);
  vtkSmartPointer<vtkPolyData> ref =
      surfaceOf(reference, referenceGeometry, referenceLabel, "reference", options.surface, refSurface);
  if (ref->GetNumberOfPolys() == 0) throw std::invalid_argument("reference has no surface");

  progress.report(0.6, "signed distances");
  vtkNew<vtkImplicitPolyDataDistance> distance;
  distance->SetInput(ref);
  const vtkIdType n = out.surface->GetNumberOfPoints();
  vtkNew<vtkDoubleArray> values;
  values->SetName(kSignedDistanceArray);
  values->SetNumberOfValues(n);
  double sumAbs = 0, sumSq = 0;
  out.minimum = n ? 1e300 : 0;
  out.maximum = n ? -1e300 : 0;
  for (vtkIdType i = 0; i < n; ++i) {
    if ((i & 4095) == 0) progress.report(0.6 + 0.4 * double(i) / double(n), "signed distances");
    double p[3];
    out.surface->GetPoint(i, p);
    const double d = distance->EvaluateFunction(p);
    values->SetValue(i, d);
    sumAbs += std::abs(d), sumSq += d * d;
    out.minimum = std::min(out.minimum, d), out.maximum = std::max(out.maximum, d);
    if (out.largestErrorVertex < 0 || std::abs(d) > std::abs(out.largestError)) {
      out.largestErrorVertex = i;
      out.largestError = d;
      out.largestErrorPoint = {p[0], p[1], p[2]};
    }
  }
  if (n > 0) out.meanAbsolute = sumAbs / n, out.rms = std::sqrt(sumSq / n);
  out.surface->GetPointData()->AddArray(values);
  progress.report(1.0);
  return out;
}

} // namespace hepatica
