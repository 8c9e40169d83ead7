#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkDataArray.h>
#include <vtkSphereSource.h>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/NodeFactory.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/TransformNode.h"
#include "scene/VolumeNode.h"

using namespace hepatica;

// Every node kind: a clone carries the same properties, and properties
// survive a write/read through JSON (Slicer's generic node test, as a typed test).
class EveryNodeKind : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryNodeKind, CloneAndPropertyRoundTrip) {
  vtkSmartPointer<Node> node = createNodeOfKind(GetParam());
  ASSERT_NE(node, nullptr);
  EXPECT_EQ(node->kind(), GetParam());
  node->setName("n");
  node->setAttribute("key", "value");
  node->addReference("someRole", "Other1");
  nlohmann::json original;
  node->writeProperties(original);

  vtkSmartPointer<Node> copy = node->clone();
  nlohmann::json copied;
  copy->writeProperties(copied);
  EXPECT_EQ(copied, original);

  vtkSmartPointer<Node> read = createNodeOfKind(GetParam());
  read->readProperties(original);
  nlohmann::json reread;
  read->writeProperties(reread);
  reread["id"] = original["id"]; // IDs are assigned by the scene, not by readProperties
  EXPECT_EQ(reread, original);
}

INSTANTIATE_TEST_SUITE_P(Scene, EveryNodeKind, ::testing::ValuesIn(knownNodeKinds()));

TEST(NodeFactory, UnknownKindGivesNull) { EXPECT_EQ(createNodeOfKind("Nope"), nullptr); }

TEST(ImageGeometry, IndexPhysicalRoundTripWithObliqueDirection) {
  ImageGeometry g;
  g.origin = {-100, 20, 5};
  g.spacing = {0.7, 0.8, 2.5};
  const double c = std::cos(0.3), s = std::sin(0.3);
  g.direction = {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
  Vec3 p = g.indexToPhysical({10, 20, 3});
  Vec3 back = g.physicalToIndex(p);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(back[a], (Vec3{10, 20, 3})[a], 1e-9);
  ImageGeometry fromMatrix = ImageGeometry::fromIJKToLPS(g.ijkToLPS());
  EXPECT_TRUE(fromMatrix.approxEquals(g, 1e-12));
}

TEST(VolumeNode, ValueAtUsesPhysicalCoordinates) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(4, 4, 4);
  img->AllocateScalars(VTK_SHORT, 1);
  img->GetPointData()->GetScalars()->Fill(0);
  img->SetScalarComponentFromDouble(2, 1, 3, 0, 123);
  vtkNew<VolumeNode> v;
  ImageGeometry g;
  g.origin = {10, 10, 10};
  g.spacing = {2, 2, 2};
  v->setImageData(img, g);
  double value = 0;
  ASSERT_TRUE(v->valueAt({14, 12, 16}, value));
  EXPECT_EQ(value, 123);
  EXPECT_FALSE(v->valueAt({0, 0, 0}, value));
  auto b = v->physicalBounds();
  EXPECT_DOUBLE_EQ(b[0], 10);
  EXPECT_DOUBLE_EQ(b[1], 16);
}

TEST(SegmentationNode, MasksVolumesAndOverlapGoesToANewLayer) {
  vtkNew<SegmentationNode> seg;
  int dims[3] = {10, 10, 10};
  ImageGeometry g;
  g.spacing = {1, 1, 2};
  seg->setGrid(dims, g);
  std::string liver = seg->addSegment("Liver", segmentPaletteColor(0));
  std::string tumour = seg->addSegment("Tumour", segmentPaletteColor(1));
  auto box = [&](int lo, int hi) {
    vtkNew<vtkImageData> m;
    m->SetDimensions(dims);
    m->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    m->GetPointData()->GetScalars()->Fill(0);
    for (int k = lo; k < hi; ++k)
      for (int j = lo; j < hi; ++j)
        for (int i = lo; i < hi; ++i) m->SetScalarComponentFromDouble(i, j, k, 0, 1);
    return vtkSmartPointer<vtkImageData>(m);
  };
  seg->setSegmentMask(liver, box(0, 6));
  EXPECT_EQ(seg->voxelCount(liver), 216u);
  EXPECT_NEAR(seg->volumeML(liver), 216 * 2 / 1000.0, 1e-12);
  EXPECT_EQ(seg->layerCount(), 1);
  seg->setSegmentMask(tumour, box(4, 8)); // overlaps the liver
  EXPECT_EQ(seg->layerCount(), 2);
  EXPECT_EQ(seg->voxelCount(liver), 216u); // liver untouched
  EXPECT_EQ(seg->voxelCount(tumour), 64u);
  seg->removeSegment(tumour);
  EXPECT_EQ(seg->segments().size(), 1u);
  EXPECT_EQ(seg->segmentByName("Liver")->id, liver);
}

// Masks of any scalar type: nonzero (first component) is inside, as for
// unsigned char masks, which are read in place.
TEST(SegmentationNode, MaskOfAnyScalarTypeSetsItsNonzeroVoxels) {
  vtkNew<SegmentationNode> seg;
  int dims[3] = {6, 5, 4};
  seg->setGrid(dims, ImageGeometry{});
  const std::string id = seg->addSegment("Liver", segmentPaletteColor(0));
  for (int type : {VTK_UNSIGNED_CHAR, VTK_FLOAT, VTK_SHORT}) {
    vtkNew<vtkImageData> m;
    m->SetDimensions(dims);
    m->AllocateScalars(type, 1);
    m->GetPointData()->GetScalars()->Fill(0);
    m->SetScalarComponentFromDouble(1, 1, 1, 0, type == VTK_FLOAT ? 0.25 : 7);
    m->SetScalarComponentFromDouble(5, 4, 3, 0, type == VTK_SHORT ? -3 : 2);
    seg->setSegmentMask(id, m);
    EXPECT_EQ(seg->voxelCount(id), 2u) << type;
    const auto* layer = static_cast<const unsigned char*>(seg->layer(0)->GetScalarPointer());
    EXPECT_EQ(layer[(1 * 5 + 1) * 6 + 1], seg->segment(id)->labelValue);
    EXPECT_EQ(layer[(3 * 5 + 4) * 6 + 5], seg->segment(id)->labelValue);
  }
  vtkNew<vtkImageData> none;
  none->SetDimensions(dims);
  EXPECT_THROW(seg->setSegmentMask(id, none), std::invalid_argument);
}

TEST(MarkupsNode, LabelsLockingAndLimits) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>("Seed");
  EXPECT_EQ(m->addPoint({0, 0, 0}), 0);
  EXPECT_EQ(m->point(0).label, "Seed-1");
  EXPECT_EQ(m->addPoint({1, 0, 0}, "tip"), 1);
  EXPECT_EQ(m->pointIndexByLabel("tip"), 1);
  m->setLocked(true);
  EXPECT_EQ(m->addPoint({2, 0, 0}), -1);
  m->setLocked(false);
  m->setType(MarkupsNode::Type::Plane);
  m->addPoint({0, 1, 0});
  EXPECT_EQ(m->addPoint({0, 2, 0}), -1); // a plane has three points
  m->setType(MarkupsNode::Type::ClosedCurve);
  EXPECT_NEAR(m->curveLength(), 1 + std::sqrt(2.0) + 1, 1e-12);
  EXPECT_THROW(m->removePoint(7), std::out_of_range);
  EXPECT_THROW(MarkupsNode::typeFromName("Angle"), std::invalid_argument);
}

TEST(TransformNode, ComposesParentsAndSurvivesCycles) {
  vtkNew<Scene> scene;
  auto* parent = scene->addNew<TransformNode>("parent");
  auto* child = scene->addNew<TransformNode>("child");
  vtkNew<vtkMatrix4x4> t;
  t->SetElement(0, 3, 5);
  parent->setMatrixToParent(t);
  t->SetElement(0, 3, 0);
  t->SetElement(1, 3, 7);
  child->setMatrixToParent(t);
  child->setReference(role::Transform, parent->id());
  vtkNew<vtkMatrix4x4> world;
  child->matrixToWorld(world);
  EXPECT_EQ(world->GetElement(0, 3), 5);
  EXPECT_EQ(world->GetElement(1, 3), 7);
  parent->setReference(role::Transform, child->id()); // a cycle must not hang
  child->matrixToWorld(world);
  SUCCEED();
}

TEST(TransformNode, WorldPointsGoToTheCoordinatesOfANodeUnderATransformAndBack) {
  vtkNew<Scene> scene;
  auto* m = scene->addNew<MarkupsNode>("points");
  const Vec3 world{10, -20, 30};
  EXPECT_EQ(worldPointToNode(m, world), world) << "no transform: unchanged";
  EXPECT_EQ(nodePointToWorld(m, world), world);
  EXPECT_EQ(worldPointToNode(nullptr, world), world);
  auto* parent = scene->addNew<TransformNode>("parent");
  auto* child = scene->addNew<TransformNode>("child");
  vtkNew<vtkMatrix4x4> scaleBy2, shift;
  for (int a = 0; a < 3; ++a) scaleBy2->SetElement(a, a, 2.0);
  shift->SetElement(0, 3, 5.0);
  parent->setMatrixToParent(scaleBy2);
  child->setMatrixToParent(shift);
  child->setReference(role::Transform, parent->id());
  m->setReference(role::Transform, child->id());
  // world = 2 * (local + (5, 0, 0))  =>  local = world / 2 - (5, 0, 0)
  const Vec3 local = worldPointToNode(m, world);
  EXPECT_NEAR(local[0], 0.0, 1e-12);
  EXPECT_NEAR(local[1], -10.0, 1e-12);
  EXPECT_NEAR(local[2], 15.0, 1e-12);
  const Vec3 back = nodePointToWorld(m, local);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(back[a], world[a], 1e-12);
  vtkNew<vtkMatrix4x4> toWorld;
  nodeToWorld(m, toWorld);
  EXPECT_EQ(toWorld->GetElement(0, 0), 2.0);
  EXPECT_EQ(toWorld->GetElement(0, 3), 10.0);
}
