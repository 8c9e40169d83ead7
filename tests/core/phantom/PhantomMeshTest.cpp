// The phantom with a liver voxelised from a closed mesh.
#include <cmath>

#include <gtest/gtest.h>
#include <vtkMassProperties.h>
#include <vtkOBJReader.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSelectEnclosedPoints.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTriangleFilter.h>

#include "TestData.h"
#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomAnatomy.h"

using namespace hepatica;

namespace {

double meshVolumeML(vtkPolyData* mesh) {
  auto mp = vtkSmartPointer<vtkMassProperties>::New();
  mp->SetInputData(mesh);
  mp->Update();
  return mp->GetVolume() / 1000.0;
}

/// An ellipsoid in arbitrary units and placement (the phantom rescales it).
vtkSmartPointer<vtkPolyData> ellipsoidMesh() {
  auto s = vtkSmartPointer<vtkSphereSource>::New();
  s->SetThetaResolution(96);
  s->SetPhiResolution(64);
  s->SetRadius(1.0);
  auto xf = vtkSmartPointer<vtkTransform>::New();
  xf->Translate(40, -7, 3);
  xf->Scale(1.0, 0.8, 0.9);
  auto f = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  f->SetInputConnection(s->GetOutputPort());
  f->SetTransform(xf);
  f->Update();
  return f->GetOutput();
}

PhantomOptions meshOptions(vtkPolyData* mesh) {
  PhantomOptions o;
  o.size = {320, 320, 100}; // 256 mm: the whole liver box is in view
  o.spacing = {0.8, 0.8, 2.0};
  o.liverMesh = mesh;
  o.tumourCount = 1;
  return o;
}

/// Volume (ml) of the voxels of non-liver structures drawn over the liver
/// (IVC, aorta, spine) whose centres lie inside the mesh: the label leaves them out.
double carvedVolumeML(const Phantom& ph) {
  int n[3];
  ph.ct->imageData()->GetDimensions(n);
  const auto* organ = static_cast<const uint8_t*>(ph.organs->layer(0)->GetScalarPointer());
  auto points = vtkSmartPointer<vtkPoints>::New();
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const uint8_t o = organ[(size_t(k) * n[1] + j) * n[0] + i];
        if (o == uint8_t(phantom::Organ::VenaCava) || o == uint8_t(phantom::Organ::Aorta) ||
            o == uint8_t(phantom::Organ::Bone)) {
          const Vec3 p = ph.ct->geometry().indexToPhysical({double(i), double(j), double(k)});
          points->InsertNextPoint(p.data());
        }
      }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  auto sel = vtkSmartPointer<vtkSelectEnclosedPoints>::New();
  sel->SetInputData(cloud);
  sel->SetSurfaceData(ph.liverMesh);
  sel->Update();
  size_t inside = 0;
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) inside += sel->IsInside(i);
  const Vec3& s = ph.ct->geometry().spacing;
  return double(inside) * s[0] * s[1] * s[2] / 1000.0;
}

void expectVolumeMatchesMesh(const Phantom& ph) {
  ASSERT_NE(ph.liverMesh, nullptr);
  const double mesh = meshVolumeML(ph.liverMesh);
  // The signed-distance lattice reproduces the mesh closely...
  EXPECT_NEAR(ph.liverShapeVolumeML, mesh, 0.01 * mesh);
  // ...and the label is the mesh minus the vessels drawn over it.
  const double carved = carvedVolumeML(ph);
  EXPECT_LT(carved, 0.1 * mesh);
  EXPECT_NEAR(ph.liverVolumeML + carved, mesh, 0.03 * mesh)
      << "label " << ph.liverVolumeML << " ml + carved " << carved << " ml, mesh " << mesh << " ml";
  // The placed mesh fills the liver box in the right upper abdomen.
  double b[6];
  ph.liverMesh->GetBounds(b);
  EXPECT_LT((b[0] + b[1]) / 2, 0.0); // patient's right
  EXPECT_GT(b[1] - b[0], 120.0);
  ASSERT_EQ(ph.seeds.size(), 2u);
  for (const Vec3& s : ph.seeds) {
    double v = 0;
    ASSERT_TRUE(ph.ct->valueAt(s, v));
    EXPECT_NEAR(v, 100.0, 60.0); // parenchyma (with noise)
  }
}

} // namespace

TEST(PhantomMesh, EllipsoidLabelVolumeMatchesMeshVolume) {
  const Phantom ph = generatePhantom(meshOptions(ellipsoidMesh()));
  expectVolumeMatchesMesh(ph);
}

TEST(PhantomMesh, RealLiverMeshLabelVolumeMatchesMeshVolume) {
  HEPATICA_REQUIRE_SHARED(path, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-10.obj");
  auto reader = vtkSmartPointer<vtkOBJReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkSmartPointer<vtkPolyData> mesh = reader->GetOutput();
  ASSERT_GT(mesh->GetNumberOfPolys(), 100);
  const Phantom ph = generatePhantom(meshOptions(mesh));
  expectVolumeMatchesMesh(ph);
  EXPECT_GT(ph.liverVolumeML, 800);
  EXPECT_LT(ph.liverVolumeML, 2500);
}

TEST(PhantomMesh, OpenMeshIsRejected) {
  auto plane = vtkSmartPointer<vtkPlaneSource>::New();
  plane->SetResolution(10, 10);
  plane->Update();
  try {
    generatePhantom(meshOptions(plane->GetOutput()));
    FAIL() << "open mesh accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("liver mesh"), std::string::npos) << e.what();
  }
}
