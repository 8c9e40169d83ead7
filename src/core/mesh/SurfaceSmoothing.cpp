#include "mesh/SurfaceSmoothing.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "mesh/CgalMeshOps.h"

namespace hepatica {

namespace {

// Uniform scaling about the vertex centroid by s.
void scalePoints(vtkPoints* points, double s) {
  const vtkIdType n = points->GetNumberOfPoints();
  double c[3] = {0, 0, 0};
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    points->GetPoint(i, p);
    for (int k = 0; k < 3; ++k) c[k] += p[k] / double(n);
  }
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    points->GetPoint(i, p);
    for (int k = 0; k < 3; ++k) p[k] = c[k] + s * (p[k] - c[k]);
    points->SetPoint(i, p);
  }
}

} // namespace

vtkSmartPointer<vtkPolyData> smoothSurface(vtkPolyData* mesh, const SmoothingOptions& options,
                                           SmoothingReport* report, Progress& progress) {
  if (!mesh || mesh->GetNumberOfPolys() == 0) throw std::invalid_argument("smoothing needs a mesh with faces");
  if (options.iterations < 0) throw std::invalid_argument("smoothing iterations must be >= 0");
  if (!(options.passBand > 0 && options.passBand <= 2)) throw std::invalid_argument("pass band must be in (0, 2]");
  const auto start = std::chrono::steady_clock::now();
  progress.report(0.0, "smoothing");
  const double before = signedVolume(soupFromPolyData(mesh));
  vtkNew<vtkWindowedSincPolyDataFilter> filter;
  filter->SetInputData(mesh);
  filter->SetNumberOfIterations(options.iterations);
  filter->SetPassBand(options.passBand);
  filter->BoundarySmoothingOff(); // a boundary (if any) stays where it is
  filter->FeatureEdgeSmoothingOff();
  filter->NonManifoldSmoothingOn();
  filter->NormalizeCoordinatesOn(); // numerically stable for any mesh size
  filter->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(filter->GetOutput());
  const double filtered = signedVolume(soupFromPolyData(out));
  // The filter can return float points; restore keeps double precision.
  if (options.restoreVolume && filtered != 0 && before / filtered > 0) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(out->GetNumberOfPoints());
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i) points->SetPoint(i, out->GetPoint(i));
    scalePoints(points, std::cbrt(before / filtered));
    out->SetPoints(points);
  }
  if (report) {
    report->iterations = options.iterations;
    report->volumeBefore = before;
    report->volumeAfter = signedVolume(soupFromPolyData(out));
    report->filterVolumeChange = before != 0 ? (filtered - before) / before : 0;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  progress.report(1.0, "smoothed");
  return out;
}

} // namespace hepatica
