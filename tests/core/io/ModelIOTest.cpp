// Mesh round trips, Slicer's SPACE marker, volumetric meshes and every
// mesh in the shared data.
#include <filesystem>

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkTetra.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>

#include "IoTestUtil.h"
#include "TestData.h"
#include "io/ModelIO.h"
#include "scene/ModelNode.h"

namespace fs = std::filesystem;
using namespace hepatica;
using namespace hepatica::test;

namespace {

vtkSmartPointer<ModelNode> sphereModel() {
  vtkNew<vtkSphereSource> src;
  src->SetCenter(10.5, -3.25, 7);
  src->SetRadius(12.345);
  src->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  src->Update();
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(src->GetOutput());
  mesh->GetPointData()->SetNormals(nullptr);
  auto dist = vtkSmartPointer<vtkDoubleArray>::New();
  dist->SetName("distance");
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) dist->InsertNextValue(i * 0.25);
  mesh->GetPointData()->AddArray(dist);
  auto label = vtkSmartPointer<vtkIntArray>::New();
  label->SetName("segment");
  for (vtkIdType i = 0; i < mesh->GetNumberOfCells(); ++i) label->InsertNextValue(int(i % 8));
  mesh->GetCellData()->AddArray(label);
  auto m = vtkSmartPointer<ModelNode>::New();
  m->setPolyData(mesh);
  return m;
}

double maxPointDistance(vtkPolyData* a, vtkPolyData* b) {
  double d = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a->GetPoint(i)[c] - b->GetPoint(i)[c]));
  return d;
}

TEST(ModelIO, ExactFormatsKeepArrays) {
  auto m = sphereModel();
  const auto dir = tempDir("modelrt");
  for (const char* name : {"m.vtp", "m.vtk"}) {
    const std::string path = (dir / name).string();
    io::writeModel(*m, path);
    auto r = io::readModel(path);
    vtkPolyData *a = m->polyData(), *b = r->polyData();
    ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints()) << name;
    ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
    EXPECT_EQ(maxPointDistance(a, b), 0.0) << name;
    auto* dist = b->GetPointData()->GetArray("distance");
    ASSERT_NE(dist, nullptr) << name;
    EXPECT_EQ(dist->GetComponent(5, 0), 1.25);
    auto* seg = b->GetCellData()->GetArray("segment");
    ASSERT_NE(seg, nullptr) << name;
    EXPECT_EQ(seg->GetComponent(11, 0), 3);
    EXPECT_EQ(r->name(), "m");
  }
  fs::remove_all(dir);
}

TEST(ModelIO, GeometryOnlyFormats) {
  auto m = sphereModel();
  const auto dir = tempDir("modelgeo");
  for (const char* name : {"m.stl", "m.obj", "m.ply"}) {
    const std::string path = (dir / name).string();
    io::writeModel(*m, path);
    EXPECT_NE(readFile(path).find("SPACE=LPS"), std::string::npos) << name;
    auto r = io::readModel(path);
    EXPECT_EQ(r->polyData()->GetNumberOfCells(), m->polyData()->GetNumberOfCells()) << name;
    // STL stores float triangles (points are merged again on reading).
    double b1[6], b2[6];
    m->polyData()->GetBounds(b1);
    r->polyData()->GetBounds(b2);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(b1[i], b2[i], 1e-4) << name;
  }
  fs::remove_all(dir);
}

TEST(ModelIO, SpaceRasMarkerConvertsToLps) {
  const auto dir = tempDir("modelras");
  const std::string obj = "# SPACE=RAS\nv 1 2 3\nv 4 5 6\nv 7 8 10\nf 1 2 3\n";
  writeFile((dir / "ras.obj").string(), obj);
  writeFile((dir / "lps.obj").string(), "# SPACE=LPS\nv 1 2 3\nv 4 5 6\nv 7 8 10\nf 1 2 3\n");
  writeFile((dir / "none.vtk").string(),
            "# vtk DataFile Version 3.0\nvtk output SPACE=RAS\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n1 2 3 4 5 6 7 8 10\nPOLYGONS 1 4\n3 0 1 2\n");
  auto ras = io::readModel((dir / "ras.obj").string());
  EXPECT_DOUBLE_EQ(ras->polyData()->GetPoint(0)[0], -1);
  EXPECT_DOUBLE_EQ(ras->polyData()->GetPoint(0)[1], -2);
  EXPECT_DOUBLE_EQ(ras->polyData()->GetPoint(0)[2], 3);
  EXPECT_DOUBLE_EQ(io::readModel((dir / "lps.obj").string())->polyData()->GetPoint(0)[0], 1);
  EXPECT_DOUBLE_EQ(io::readModel((dir / "none.vtk").string())->polyData()->GetPoint(1)[1], -5);
  fs::remove_all(dir);
}

TEST(ModelIO, UnstructuredGridGivesSurface) {
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->InsertNextPoint(0, 0, 0), pts->InsertNextPoint(1, 0, 0), pts->InsertNextPoint(0, 1, 0), pts->InsertNextPoint(0, 0, 1);
  grid->SetPoints(pts);
  vtkIdType ids[4] = {0, 1, 2, 3};
  grid->InsertNextCell(VTK_TETRA, 4, ids);
  const auto dir = tempDir("modelug");
  vtkNew<vtkUnstructuredGridWriter> w;
  w->SetInputData(grid);
  w->SetFileName((dir / "tet.vtk").c_str());
  w->Write();
  auto m = io::readModel((dir / "tet.vtk").string());
  EXPECT_EQ(m->polyData()->GetNumberOfPolys(), 4);
  fs::remove_all(dir);
}

TEST(ModelIOShared, EveryLiverMeshReads) {
  std::vector<fs::path> files;
  auto collect = [&](const std::string& rel, bool recursive) {
    const fs::path p = sharedFile(rel);
    if (p.empty()) return;
    if (fs::is_regular_file(p)) return files.push_back(p);
    auto add = [&](const fs::path& f) {
      const std::string e = io::detail::lower(f.extension().string());
      if (e == ".vtk" || e == ".ply" || e == ".stl" || e == ".obj") files.push_back(f);
    };
    if (recursive)
      for (auto& e : fs::recursive_directory_iterator(p)) add(e.path());
    else
      for (auto& e : fs::directory_iterator(p)) add(e.path());
  };
  collect("sofa-liver", true);
  collect("sksurgery-liver", true);
  collect("p2ilf-sample/meshGT.obj", false);
  collect("p2ilf-sample/patient2_3d-liver-model.obj", false);
  collect("tsmcn-liver-meshes/3dircadb_obj", false);
  if (files.empty()) GTEST_SKIP() << "no shared meshes under " << sharedData();
  for (auto& f : files) {
    SCOPED_TRACE(f.string());
    auto m = io::readModel(f.string());
    EXPECT_GT(m->polyData()->GetNumberOfPoints(), 0);
    EXPECT_GT(m->polyData()->GetNumberOfCells(), 0);
  }
  std::cout << "read " << files.size() << " shared meshes\n";
}

} // namespace
