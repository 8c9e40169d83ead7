#include "mapping/SphericalRegistration.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "mesh/SurfaceLocator.h"
#include "mapping/MappingGeometry.h"

namespace hepatica {

SphericalCorrespondence::SphericalCorrespondence(const TriMesh& target, const Matrix3Xr& targetSphere)
    : target_(target), sphere_(targetSphere),
      locator_(targetSphere, target.F, surfaceOrientationSign(target.V, target.F)) {
  if (targetSphere.rows() != target.V.rows()) throw std::invalid_argument("target sphere and target mesh differ in vertex count");
}

Eigen::Vector3d SphericalCorrespondence::position(const SphereSample& s) const {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) x += s.bary[k] * target_.V.row(target_.F(s.face, k)).transpose();
  return x;
}

namespace {

Matrix3Xr faceCentroidDirections(const Matrix3Xr& S, const Faces& F) {
  Matrix3Xr c(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) c.row(f) = (S.row(F(f, 0)) + S.row(F(f, 1)) + S.row(F(f, 2))).normalized();
  return c;
}

Eigen::VectorXd signedDistances(const Matrix3Xr& points, const TriMesh& surface) {
  auto distance = vtkSmartPointer<vtkImplicitPolyDataDistance>::New();
  distance->SetInput(toPolyData(surface));
  Eigen::VectorXd d(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double x[3] = {points(i, 0), points(i, 1), points(i, 2)};
    d[i] = distance->EvaluateFunction(x);
  }
  return d;
}

} // namespace

RegistrationResult registerThroughSphere(const TriMesh& source, const Matrix3Xr& sourceSphere,
                                         const SphericalCorrespondence& target, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (sourceSphere.rows() != source.V.rows()) throw std::invalid_argument("source sphere and source mesh differ in vertex count");
  RegistrationResult r;
  progress.report(0.1, "locating source vertices on the target sphere");
  Matrix3Xr directions = sourceSphere;
  normalizeRows(directions);
  r.vertexSamples = target.locate(directions);
  r.faceSamples = target.locate(faceCentroidDirections(directions, source.F));
  r.registered.resize(source.V.rows(), 3);
  for (Eigen::Index i = 0; i < source.V.rows(); ++i) {
    r.registered.row(i) = target.position(r.vertexSamples[size_t(i)]).transpose();
    r.inexact += r.vertexSamples[size_t(i)].exact ? 0 : 1;
  }
  r.displacement = r.registered - source.V;
  progress.report(0.6, "distance to the target surface");
  r.distanceToTarget = signedDistances(r.registered, target.target());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "registration done");
  return r;
}

vtkSmartPointer<vtkPolyData> registeredPolyData(const TriMesh& source, const RegistrationResult& r) {
  auto poly = toPolyData(r.registered, source.F);
  auto disp = vtkSmartPointer<vtkDoubleArray>::New();
  disp->SetName("Displacement");
  disp->SetNumberOfComponents(3);
  disp->SetNumberOfTuples(r.registered.rows());
  auto mag = vtkSmartPointer<vtkDoubleArray>::New();
  mag->SetName("DisplacementMagnitude");
  mag->SetNumberOfTuples(r.registered.rows());
  auto dist = vtkSmartPointer<vtkDoubleArray>::New();
  dist->SetName("DistanceToTarget");
  dist->SetNumberOfTuples(r.registered.rows());
  for (Eigen::Index i = 0; i < r.registered.rows(); ++i) {
    disp->SetTuple3(i, r.displacement(i, 0), r.displacement(i, 1), r.displacement(i, 2));
    mag->SetValue(i, r.displacement.row(i).norm());
    dist->SetValue(i, r.distanceToTarget[i]);
  }
  poly->GetPointData()->AddArray(disp);
  poly->GetPointData()->AddArray(mag);
  poly->GetPointData()->SetScalars(dist);
  return poly;
}

vtkSmartPointer<vtkDataArray> transferPointData(vtkDataArray* in, const SphericalCorrespondence& target,
                                                const RegistrationResult& r) {
  if (!in || in->GetNumberOfTuples() != target.target().V.rows())
    throw std::invalid_argument("point array does not match the target's vertices");
  vtkSmartPointer<vtkDataArray> out = vtk::TakeSmartPointer(in->NewInstance());
  out->SetName(in->GetName());
  const int nc = in->GetNumberOfComponents();
  out->SetNumberOfComponents(nc);
  out->SetNumberOfTuples(vtkIdType(r.vertexSamples.size()));
  const bool integral = in->GetDataType() != VTK_FLOAT && in->GetDataType() != VTK_DOUBLE;
  std::vector<double> value(static_cast<size_t>(nc));
  for (size_t i = 0; i < r.vertexSamples.size(); ++i) {
    const SphereSample& s = r.vertexSamples[i];
    const Faces& F = target.target().F;
    if (integral) {
      Eigen::Index k;
      s.bary.maxCoeff(&k);
      out->SetTuple(vtkIdType(i), F(s.face, k), in);
      continue;
    }
    std::fill(value.begin(), value.end(), 0.0);
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < nc; ++c) value[size_t(c)] += s.bary[k] * in->GetComponent(F(s.face, k), c);
    out->SetTuple(vtkIdType(i), value.data());
  }
  return out;
}

vtkSmartPointer<vtkDataArray> transferCellData(vtkDataArray* in, const RegistrationResult& r) {
  if (!in) throw std::invalid_argument("no cell array");
  vtkSmartPointer<vtkDataArray> out = vtk::TakeSmartPointer(in->NewInstance());
  out->SetName(in->GetName());
  out->SetNumberOfComponents(in->GetNumberOfComponents());
  out->SetNumberOfTuples(vtkIdType(r.faceSamples.size()));
  for (size_t f = 0; f < r.faceSamples.size(); ++f) {
    const int tf = r.faceSamples[f].face;
    if (tf >= in->GetNumberOfTuples()) throw std::invalid_argument("cell array does not match the target's faces");
    out->SetTuple(vtkIdType(f), tf, in);
  }
  return out;
}

Matrix3Xr transferPoints(const Matrix3Xr& points, const TriMesh& source, const Matrix3Xr& sourceSphere,
                         const SphericalCorrespondence& target) {
  const SurfaceLocator surface(toPolyData(source)); // cell ids = rows of source.F
  Matrix3Xr directions(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const SurfacePoint p = surface.closest({points(i, 0), points(i, 1), points(i, 2)});
    const auto f = source.F.row(p.cell);
    directions.row(i) = (p.bary[0] * sourceSphere.row(f[0]) + p.bary[1] * sourceSphere.row(f[1]) +
                         p.bary[2] * sourceSphere.row(f[2])).normalized();
  }
  const std::vector<SphereSample> samples = target.locate(directions);
  Matrix3Xr out(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) out.row(i) = target.position(samples[size_t(i)]).transpose();
  return out;
}

} // namespace hepatica
