#include <cmath>

#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>

#include "TestData.h"
#include "io/MarkupsIO.h"
#include "io/SceneBundle.h"
#include "landmarks/SurfaceLandmarks.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"

namespace hepatica {
namespace {

vtkSmartPointer<vtkPolyData> sphere(double radius) {
  vtkNew<vtkSphereSource> s;
  s->SetRadius(radius);
  s->SetThetaResolution(40);
  s->SetPhiResolution(30);
  s->Update();
  return s->GetOutput();
}

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(SurfaceLocator, SnapsToTheClosestSurfacePointWithBarycentricCoordinates) {
  auto s = sphere(50);
  SurfaceLocator locator(s);
  for (const Vec3& q : std::vector<Vec3>{{80, 3, 7}, {1, -30, 2}, {10, 20, 60}, {-49.9, 0.5, 0.1}}) {
    const SurfacePoint p = locator.closest(q);
    ASSERT_TRUE(p.valid());
    // The faceted sphere is within 0.5 mm of the true one at this resolution.
    EXPECT_NEAR(std::sqrt(p.position[0] * p.position[0] + p.position[1] * p.position[1] + p.position[2] * p.position[2]),
                50.0, 0.5);
    EXPECT_NEAR(p.distance, dist(q, p.position), 1e-9);
    EXPECT_NEAR(p.bary[0] + p.bary[1] + p.bary[2], 1.0, 1e-12);
    for (double b : p.bary) EXPECT_GE(b, -1e-9);
    EXPECT_LT(dist(surfacePosition(s, p.cell, p.bary), p.position), 1e-9);
    // Snapping is idempotent: a surface point stays where it is.
    EXPECT_LT(locator.closest(p.position).distance, 1e-9);
  }
}

TEST(SurfaceLocator, RefusesSurfacesWithoutTrianglesAndBadCells) {
  vtkNew<vtkPolyData> empty;
  EXPECT_THROW(SurfaceLocator{empty}, std::invalid_argument);
  auto s = sphere(10);
  EXPECT_THROW(surfacePosition(s, s->GetNumberOfCells(), {1, 0, 0}), std::out_of_range);
}

TEST(SurfaceLandmarks, TemplatePlaceSkipAndProposeStates) {
  LandmarkTemplate t{"t", "T", "", "", {{"1", "One", "", {}}, {"2", "Two", "", {}}, {"3", "Three", "", {}}}};
  auto node = vtkSmartPointer<MarkupsNode>::New();
  EXPECT_EQ(applyTemplate(*node, t), 3);
  EXPECT_EQ(applyTemplate(*node, t), 0); // idempotent
  EXPECT_EQ(node->attribute(kTemplateAttribute), "t");
  EXPECT_EQ(node->point(1).description, "Two");
  EXPECT_EQ(nextUnplaced(*node), 0);
  auto s = sphere(50);
  SurfaceLocator locator(s);
  placeOnSurface(*node, 0, locator, {70, 0, 0});
  EXPECT_EQ(landmarkState(*node, 0), LandmarkState::Placed);
  setSkipped(*node, "2", true);
  EXPECT_EQ(landmarkState(*node, 1), LandmarkState::Skipped);
  EXPECT_EQ(nextUnplaced(*node), 2);
  placeOnSurface(*node, 2, locator, {0, 0, 70}, /*proposed=*/true);
  EXPECT_EQ(landmarkState(*node, 2), LandmarkState::Proposed);
  EXPECT_EQ(nextUnplaced(*node), 2); // a proposal still waits for confirmation
  placeOnSurface(*node, 1, locator, {0, 70, 0});
  EXPECT_EQ(landmarkState(*node, 1), LandmarkState::Placed); // placing un-skips
  EXPECT_FALSE(isSkipped(*node, "2"));
}

TEST(SurfaceLandmarks, BindingsRoundTripThroughMrkJsonAndSceneBundle) {
  auto s = sphere(50);
  SurfaceLocator locator(s);
  vtkNew<Scene> scene;
  auto* node = scene->addNew<MarkupsNode>("Landmarks");
  applyTemplate(*node, *builtInLandmarkTemplate("hepatectomy-11"));
  const SurfacePoint a = placeOnSurface(*node, 0, locator, {60, 10, -5});
  placeOnSurface(*node, 3, locator, {-3, 55, 20});
  setSkipped(*node, "5", true);
  EXPECT_LT(bindingResidual(*node, s), 1e-9);

  const auto dir = test::tempDir("lm-binding");
  const std::string file = (dir / "lm.mrk.json").string();
  io::writeMarkups(std::vector<MarkupsNode*>{node}, file);
  auto back = io::readMarkups(file).at(0);
  ASSERT_EQ(back->pointCount(), 11);
  const auto b = surfaceBinding(*back, 0);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->cell, a.cell);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b->bary[k], a.bary[k], 1e-12);
  EXPECT_TRUE(surfaceBinding(*back, 3));
  EXPECT_FALSE(surfaceBinding(*back, 1));
  EXPECT_TRUE(isSkipped(*back, "5"));
  EXPECT_EQ(back->attribute(kTemplateAttribute), "hepatectomy-11");
  EXPECT_LT(bindingResidual(*back, s), 1e-9);

  io::saveScene(*scene, (dir / "bundle").string());
  vtkNew<Scene> loaded;
  io::loadScene(*loaded, (dir / "bundle").string());
  auto nodes = loaded->nodesOfType<MarkupsNode>();
  ASSERT_EQ(nodes.size(), 1u);
  EXPECT_EQ(surfaceBinding(*nodes[0], 0)->cell, a.cell);
  EXPECT_TRUE(isSkipped(*nodes[0], "5"));
}

TEST(SurfaceLandmarks, ResidualDetectsPointsMovedOffTheirBinding) {
  auto s = sphere(50);
  SurfaceLocator locator(s);
  auto node = vtkSmartPointer<MarkupsNode>::New();
  applyTemplate(*node, *builtInLandmarkTemplate("shape-model-11"));
  placeOnSurface(*node, 0, locator, {60, 10, -5});
  node->setPointPosition(0, {0, 0, 50}); // moved by another tool
  EXPECT_GT(bindingResidual(*node, s), 10.0);
  clearSurfaceBinding(*node, 0);
  EXPECT_EQ(bindingResidual(*node, s), 0.0);
  node->removePoint(1);
  pruneSurfaceBindings(*node);
  EXPECT_FALSE(node->hasAttribute(kSurfaceAttribute));
}

} // namespace
} // namespace hepatica
