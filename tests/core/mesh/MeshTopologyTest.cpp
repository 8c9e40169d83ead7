#include <gtest/gtest.h>

#include <vtkAppendPolyData.h>
#include <vtkCubeSource.h>
#include <vtkNew.h>
#include <vtkParametricFunctionSource.h>
#include <vtkParametricTorus.h>
#include <vtkPlaneSource.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>
#include <vtkCleanPolyData.h>

#include "mesh/MeshTopology.h"

using namespace hepatica;

namespace {
vtkSmartPointer<vtkPolyData> cleaned(vtkAlgorithm* source) {
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(tri->GetOutputPort());
  clean->ToleranceIsAbsoluteOn(); // parametric seams repeat points up to rounding
  clean->SetAbsoluteTolerance(1e-6);
  clean->Update();
  return clean->GetOutput();
}
} // namespace

TEST(MeshTopology, SphereIsClosedGenusZero) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(12);
  MeshTopology t = analyzeTopology(cleaned(sphere));
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.eulerCharacteristic, 2);
  EXPECT_EQ(t.genus(), 0);
}

TEST(MeshTopology, TorusHasGenusOne) {
  vtkNew<vtkParametricTorus> torus;
  vtkNew<vtkParametricFunctionSource> source;
  source->SetParametricFunction(torus);
  source->SetUResolution(30);
  source->SetVResolution(20);
  MeshTopology t = analyzeTopology(cleaned(source));
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 1);
}

TEST(MeshTopology, OpenPlaneHasBoundaryAndNoGenus) {
  vtkNew<vtkPlaneSource> plane;
  plane->SetResolution(4, 4);
  MeshTopology t = analyzeTopology(cleaned(plane));
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.boundaryEdges, 16u);
  EXPECT_EQ(t.genus(), -1);
  EXPECT_EQ(t.eulerCharacteristic, 1);
}

TEST(MeshTopology, CountsComponents) {
  vtkNew<vtkSphereSource> a;
  vtkNew<vtkSphereSource> b;
  b->SetCenter(5, 0, 0);
  vtkNew<vtkAppendPolyData> both;
  both->AddInputConnection(a->GetOutputPort());
  both->AddInputConnection(b->GetOutputPort());
  MeshTopology t = analyzeTopology(cleaned(both));
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.genus(), 0); // two spheres: chi = 4 = 2*2 - 0
}
