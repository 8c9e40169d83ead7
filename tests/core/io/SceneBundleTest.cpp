// Scene bundle: exact round trip of every node kind (folder and zip),
// atomic save, and failed loads that leave the scene untouched.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>

#include "IoTestUtil.h"
#include "io/SceneBundle.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

namespace fs = std::filesystem;
using namespace hepatica;
using namespace hepatica::test;

namespace {

vtkSmartPointer<vtkImageData> mask(const int d[3], int x0, int x1) {
  auto m = vtkSmartPointer<vtkImageData>::New();
  m->SetDimensions(d);
  m->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(m->GetScalarPointer());
  for (int i = 0; i < d[0] * d[1] * d[2]; ++i) p[i] = (i % d[0]) >= x0 && (i % d[0]) <= x1;
  return m;
}

void addModel(Scene* scene) {
  vtkNew<vtkSphereSource> src;
  src->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  src->Update();
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(src->GetOutput());
  auto d = vtkSmartPointer<vtkDoubleArray>::New();
  d->SetName("distance");
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) d->InsertNextValue(i / 3.0);
  mesh->GetPointData()->AddArray(d);
  auto c = vtkSmartPointer<vtkIntArray>::New();
  c->SetName("label");
  for (vtkIdType i = 0; i < mesh->GetNumberOfCells(); ++i) c->InsertNextValue(int(i % 5));
  mesh->GetCellData()->AddArray(c);
  auto* model = scene->addNew<ModelNode>("Liver surface");
  model->setPolyData(mesh);
  auto* md = ModelDisplayNode::SafeDownCast(model->ensureDisplayNode());
  md->setActiveScalars("distance");
  md->setScalarRange(0, 5);
  md->setEdgesVisible(true);
}

void addMarkups(Scene* scene, const std::string& volumeID) {
  const MarkupsNode::Type types[] = {MarkupsNode::Type::PointList, MarkupsNode::Type::OpenCurve,
                                     MarkupsNode::Type::ClosedCurve, MarkupsNode::Type::Plane};
  int k = 0;
  for (auto t : types) {
    auto* m = scene->addNew<MarkupsNode>(MarkupsNode::typeName(t));
    m->setType(t);
    for (int i = 0; i < 3; ++i) m->addPoint({i + 0.1 * k, -i * 1.5, 7.25 + k});
    m->setPointStatus(1, PositionStatus::Preview);
    m->setReference(role::ReferenceVolume, volumeID);
    MarkupsDisplayNode::SafeDownCast(m->ensureDisplayNode())->setGlyphSize(2.5 + k++);
  }
}

/// A scene with each node kind, references, attributes and display settings.
vtkSmartPointer<Scene> richScene() {
  auto scene = vtkSmartPointer<Scene>::New();
  scene->setLayout("fourUp");
  auto* tf = scene->addNew<TransformNode>("Registration");
  vtkNew<vtkMatrix4x4> m;
  m->SetElement(0, 3, 12.5), m->SetElement(1, 2, -0.25), m->SetElement(2, 1, 0.25);
  tf->setMatrixToParent(m);
  auto* vol = scene->addNew<VolumeNode>("CT");
  vol->setImageData(patternImage(VTK_SHORT, 7, 6, 5), obliqueGeometry());
  vol->setAttribute("DICOM.PatientID", "anon");
  vol->setReference(role::Transform, tf->id());
  VolumeDisplayNode::SafeDownCast(vol->ensureDisplayNode())->setWindowLevel(350, 50);
  auto* seg = scene->addNew<SegmentationNode>("Segmentation");
  const int d[3] = {7, 6, 5};
  seg->setGrid(d, obliqueGeometry());
  const std::string liver = seg->addSegment("Liver", {0.8, 0.3, 0.2});
  const std::string tumour = seg->addSegment("Tumour", {0.9, 0.9, 0.1});
  seg->setSegmentMask(liver, mask(d, 0, 4));
  seg->setSegmentMask(tumour, mask(d, 2, 3));
  seg->setReference(role::SegmentationOf, vol->id());
  SegmentationDisplayNode::SafeDownCast(seg->ensureDisplayNode())->setFillOpacity2D(0.7);
  addModel(scene);
  addMarkups(scene, vol->id());
  return scene;
}

void expectSameData(Node* a, Node* b) {
  if (auto* v = VolumeNode::SafeDownCast(a)) {
    EXPECT_TRUE(sameVoxels(v->imageData(), VolumeNode::SafeDownCast(b)->imageData()));
  } else if (auto* s = SegmentationNode::SafeDownCast(a)) {
    auto* t = SegmentationNode::SafeDownCast(b);
    ASSERT_EQ(s->layerCount(), t->layerCount());
    for (int l = 0; l < s->layerCount(); ++l) EXPECT_TRUE(sameVoxels(s->layer(l), t->layer(l)));
  } else if (auto* m = ModelNode::SafeDownCast(a)) {
    vtkPolyData *p = m->polyData(), *q = ModelNode::SafeDownCast(b)->polyData();
    ASSERT_EQ(p->GetNumberOfPoints(), q->GetNumberOfPoints());
    ASSERT_EQ(p->GetNumberOfCells(), q->GetNumberOfCells());
    for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(p->GetPoint(i)[c], q->GetPoint(i)[c]);
    for (vtkIdType i = 0; i < p->GetNumberOfCells(); ++i) EXPECT_EQ(p->GetCellType(i), q->GetCellType(i));
    EXPECT_EQ(q->GetPointData()->GetArray("distance")->GetComponent(7, 0), 7 / 3.0);
    EXPECT_EQ(q->GetCellData()->GetArray("label")->GetComponent(9, 0), 4);
  } else if (auto* k = MarkupsNode::SafeDownCast(a)) {
    EXPECT_EQ(k->points(), MarkupsNode::SafeDownCast(b)->points());
  }
}

void expectSameScene(Scene* a, Scene* b) {
  EXPECT_EQ(a->layout(), b->layout());
  ASSERT_EQ(a->nodeCount(), b->nodeCount());
  for (size_t i = 0; i < a->nodeCount(); ++i) {
    Node *x = a->nodes()[i], *y = b->nodes()[i];
    EXPECT_EQ(x->id(), y->id());
    nlohmann::json px, py;
    x->writeProperties(px);
    y->writeProperties(py);
    EXPECT_EQ(px, py) << x->id();
    expectSameData(x, y);
  }
}

TEST(SceneBundle, FolderAndZipRoundTripExactly) {
  auto scene = richScene();
  const auto dir = tempDir("scenert");
  for (const char* name : {"case", "case.zip", "case.hepatica"}) {
    const std::string path = (dir / name).string();
    io::saveScene(*scene, path);
    auto loaded = vtkSmartPointer<Scene>::New();
    loaded->addNew<VolumeNode>("old content");
    io::loadScene(*loaded, path);
    SCOPED_TRACE(name);
    expectSameScene(scene, loaded);
    EXPECT_FALSE(loaded->undoStack().canUndo());
  }
  // Saving again replaces the bundle; no temporary files remain.
  io::saveScene(*scene, (dir / "case").string());
  io::saveScene(*scene, (dir / "case.zip").string());
  for (auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  fs::remove_all(dir);
}

TEST(SceneBundle, FailedLoadLeavesSceneUnchanged) {
  auto scene = richScene();
  const auto dir = tempDir("scenefail");
  const fs::path bundle = dir / "b";
  io::saveScene(*scene, bundle.string());
  // Corrupt one data file: loading must fail and keep the target as it was.
  for (auto& e : fs::directory_iterator(bundle))
    if (e.path().extension() == ".vtp") writeFile(e.path().string(), "garbage");
  auto target = vtkSmartPointer<Scene>::New();
  target->addNew<VolumeNode>("keep me");
  target->setLayout("3dOnly");
  EXPECT_THROW(io::loadScene(*target, bundle.string()), io::IOError);
  ASSERT_EQ(target->nodeCount(), 1u);
  EXPECT_EQ(target->nodes()[0]->name(), "keep me");
  EXPECT_EQ(target->layout(), "3dOnly");
  expectIOError([&] { io::loadScene(*target, (dir / "none").string()); }, (dir / "none").string(), "file not found");
  writeFile((dir / "bad.zip").string(), "PK not really");
  expectIOError([&] { io::loadScene(*target, (dir / "bad.zip").string()); }, (dir / "bad.zip").string());
  EXPECT_EQ(target->nodeCount(), 1u);
  fs::remove_all(dir);
}

TEST(SceneBundle, RefusesToReplaceFolderThatIsNotABundle) {
  auto scene = richScene();
  const auto dir = tempDir("scenerefuse");
  fs::create_directories(dir / "docs");
  writeFile((dir / "docs" / "thesis.txt").string(), "precious");
  expectIOError([&] { io::saveScene(*scene, (dir / "docs").string()); }, (dir / "docs").string(), "not a scene folder");
  EXPECT_EQ(readFile((dir / "docs" / "thesis.txt").string()), "precious");
  fs::remove_all(dir);
}

TEST(SceneBundle, CancelledSaveLeavesNothing) {
  auto scene = richScene();
  const auto dir = tempDir("scenecancel");
  Progress p;
  p.cancel();
  EXPECT_THROW(io::saveScene(*scene, (dir / "c.zip").string(), p), Cancelled);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

} // namespace
