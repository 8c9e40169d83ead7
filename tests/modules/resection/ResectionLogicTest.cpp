// Resection module logic, headless: the plan from scene nodes (curves,
// segments, replace, undo, refusals), drawn curves on a sphere, virtual
// resection by plane / segments / curves and the report.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ResectionLogic.h"
#include "ResectionTestScene.h"
#include "TestData.h"
#include "mesh/SurfaceLocator.h"
#include "scene/MarkupsNode.h"
#include "scene/UndoStack.h"

using namespace hepatica;

namespace {

PlanParameters planOf(const test::LiverScene& s) {
  PlanParameters p;
  p.liverID = s.liverNode->id();
  p.portalID = s.portalNode->id();
  p.hepaticID = s.hepaticNode->id();
  return p;
}

double distanceTo(const SurfaceLocator& surface, const Vec3& p) { return surface.closest(p).distance; }

} // namespace

TEST(ResectionLogic, PlanAddsFiveNamedCurvesAndEightSegmentsThatSumToTheLiver) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene);
  ResectionLogic logic(scene);
  PlanResult r;
  const PlanNodes ids = logic.runPlan(planOf(s), &r);
  ASSERT_EQ(ids.curveIDs.size(), 5u);
  std::set<std::string> names;
  for (const auto& id : ids.curveIDs) {
    auto* c = MarkupsNode::SafeDownCast(scene->nodeByID(id));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->type(), MarkupsNode::Type::OpenCurve);
    EXPECT_GT(c->pointCount(), 5);
    names.insert(c->name());
  }
  EXPECT_EQ(names, (std::set<std::string>{"LHV", "MHV", "RHV", "LPV", "RPV"}));
  auto* seg = SegmentationNode::SafeDownCast(scene->nodeByID(ids.segmentsID));
  ASSERT_TRUE(seg);
  ASSERT_EQ(seg->segments().size(), 8u);
  std::set<Color> colours;
  double sum = 0;
  for (const Segment& g : seg->segments()) {
    colours.insert(g.color);
    EXPECT_GT(seg->volumeML(g.id), 10.0) << g.name;
    sum += seg->volumeML(g.id);
  }
  EXPECT_EQ(colours.size(), 8u) << "distinct colours";
  const double liverML = countNonZero(s.liver.liver.mask) * s.liver.liver.voxelML();
  EXPECT_NEAR(sum, liverML, 1e-6 * liverML);
  EXPECT_NEAR(r.report["liver_volume_ml"].get<double>(), liverML, 1e-6 * liverML);
}

TEST(ResectionLogic, ComputingAgainReplacesAndUndoRestores) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene);
  ResectionLogic logic(scene);
  const size_t before = scene->nodeCount();
  const PlanNodes first = logic.runPlan(planOf(s));
  const size_t afterFirst = scene->nodeCount();
  PlanParameters planar = planOf(s);
  planar.method = SegmentMethod::Planar;
  const PlanNodes second = logic.runPlan(planar);
  EXPECT_EQ(scene->nodeCount(), afterFirst) << "the second result replaces the first";
  EXPECT_FALSE(scene->nodeByID(first.segmentsID));
  EXPECT_EQ(scene->nodeByID(second.segmentsID)->attribute(resection_attr::Segments), "planar");
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_TRUE(scene->nodeByID(first.segmentsID)) << "undo brings the territory result back";
  EXPECT_FALSE(scene->nodeByID(second.segmentsID));
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(scene->nodeCount(), before);
}

TEST(ResectionLogic, RefusalsNameTheInputAndLeaveTheSceneAlone) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene);
  ResectionLogic logic(scene);
  PlanParameters p = planOf(s);
  p.portalID.clear();
  EXPECT_THROW(logic.gatherPlan(p), std::invalid_argument);
  // Vessels that do not reach the liver: the portal tree moved 300 mm away.
  ImageGeometry far = s.liver.liver.geometry;
  far.origin[0] += 300;
  auto* moved = test::addMaskNode(scene, "Far portal", s.liver.portal, far, {1, 0, 1});
  p = planOf(s);
  p.portalID = moved->id();
  const size_t before = scene->nodeCount();
  try {
    logic.runPlan(p);
    FAIL() << "expected a refusal";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("portal veins"), std::string::npos) << e.what();
  }
  EXPECT_EQ(scene->nodeCount(), before);
  // Cancelled: nothing added either.
  Progress cancelled;
  cancelled.cancel();
  EXPECT_THROW(logic.runPlan(planOf(s), nullptr, cancelled), Cancelled);
  EXPECT_EQ(scene->nodeCount(), before);
}

TEST(ResectionLogic, DrawnCurveFollowsTheSurfaceAndIsEditable) {
  auto scene = vtkSmartPointer<Scene>::New();
  ModelNode* ball = test::addSphereModel(scene, "Ball", 50);
  ResectionLogic logic(scene);
  const DrawnCurveNodes ids = logic.newDrawnCurve(ball->id());
  auto* points = MarkupsNode::SafeDownCast(scene->nodeByID(ids.pointsID));
  auto* curve = MarkupsNode::SafeDownCast(scene->nodeByID(ids.curveID));
  ASSERT_TRUE(points && curve);
  EXPECT_TRUE(logic.addDrawnPoint(points, {50, 0, 0}).empty());
  EXPECT_TRUE(logic.addDrawnPoint(points, {0, 50, 0}).empty());
  // 10 mm outside: snapped with a warning.
  const auto warnings = logic.addDrawnPoint(points, {0, 0, 60});
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("control point 3"), std::string::npos) << warnings[0];
  EXPECT_NEAR(points->point(2).position[2], 50, 0.2) << "snapped onto the sphere";
  SurfaceLocator surface(ball->polyData());
  ASSERT_GT(curve->pointCount(), 20);
  for (const ControlPoint& p : curve->points()) EXPECT_LT(distanceTo(surface, p.position), 1e-6);
  // Two quarter great circles.
  EXPECT_NEAR(curve->curveLength(), 2 * M_PI * 50 / 2, 0.03 * M_PI * 50);
  logic.setDrawnClosed(points, true);
  EXPECT_EQ(curve->type(), MarkupsNode::Type::ClosedCurve);
  EXPECT_NEAR(curve->curveLength(), 3 * M_PI * 50 / 2, 0.03 * 1.5 * M_PI * 50);
  logic.removeDrawnPoint(points, 2);
  EXPECT_EQ(points->pointCount(), 2);
  EXPECT_EQ(curve->type(), MarkupsNode::Type::OpenCurve) << "two points cannot close";
  // A drag in a slice view (as SliceView does it: one undo step around the
  // move) takes the point off the surface: the scene observer retraces.
  scene->undoStack().beginStep("Move control point");
  scene->undoStack().saveState(points);
  points->setPointPosition(1, {0, -45, 0});
  scene->undoStack().endStep();
  EXPECT_NEAR(points->point(1).position[1], -50, 0.2);
  EXPECT_NEAR(curve->point(curve->pointCount() - 1).position[1], -50, 0.5);
  for (const ControlPoint& p : curve->points()) EXPECT_LT(distanceTo(surface, p.position), 1e-6);
  // Undo of the drag restores both nodes together.
  const Vec3 end = curve->point(curve->pointCount() - 1).position;
  scene->undoStack().undo();
  EXPECT_NEAR(points->point(1).position[1], 50, 0.2);
  EXPECT_GT(std::abs(curve->point(curve->pointCount() - 1).position[1] - end[1]), 50);
}

TEST(ResectionLogic, PlaneThroughTheLiverSplitsTheKnownCap) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene, 1.5);
  ResectionLogic logic(scene);
  const PlanNodes plan = logic.runPlan(planOf(s));
  auto* plane = scene->addNew<MarkupsNode>("Cut");
  plane->setType(MarkupsNode::Type::Plane);
  plane->addPoint({40, 0, 0});
  plane->addPoint({40, 10, 0});
  plane->addPoint({40, 0, 10});
  ResectionParameters p;
  p.segmentsID = plan.segmentsID;
  p.by = ResectBy::Plane;
  p.planeID = plane->id();
  ResectionResult r;
  const ResectionNodes ids = logic.runResection(p, &r);
  const double cap = test::ellipsoidCapML(40);
  EXPECT_NEAR(r.resection.volumes.resectedML, cap, 0.02 * cap);
  EXPECT_NEAR(r.resection.volumes.flrvPercent, 100 * (1 - cap / r.resection.volumes.liverML), 0.5);
  EXPECT_TRUE(scene->nodeByID(ids.partsID));
  ASSERT_TRUE(scene->nodeByID(ids.remnantModelID) && scene->nodeByID(ids.resectedModelID));
  // Per segment: the resected part of each segment sums to the resected volume.
  double resected = 0;
  for (int k = 1; k <= 8; ++k) resected += r.split.resectedML[size_t(k)];
  EXPECT_NEAR(resected, r.resection.volumes.resectedML, 1e-6);
  // A plane outside the liver does not split it.
  for (int i = 0; i < 3; ++i) {
    Vec3 q = plane->point(i).position;
    q[0] = 150;
    plane->setPointPosition(i, q);
  }
  try {
    logic.runResection(p);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not split the liver"), std::string::npos) << e.what();
  }
}

TEST(ResectionLogic, SegmentRemovalAndReportMatchTheCliKeys) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene);
  ResectionLogic logic(scene);
  PlanResult plan;
  const PlanNodes ids = logic.runPlan(planOf(s), &plan);
  ResectionParameters p;
  p.segmentsID = ids.segmentsID;
  p.removedSegments = {2, 3};
  ResectionResult r;
  logic.runResection(p, &r);
  const double ii3 = plan.plan.segments.volumeML[2] + plan.plan.segments.volumeML[3];
  EXPECT_NEAR(r.resection.volumes.resectedML, ii3, 1e-6);
  const auto rows = ResectionLogic::volumeRows(r);
  EXPECT_EQ(rows[1].name, "Segment II");
  EXPECT_NEAR(rows[1].resectedML, plan.plan.segments.volumeML[2], 1e-6);
  EXPECT_NEAR(rows[3].remnantML, plan.plan.segments.volumeML[4], 1e-6);
  const auto dir = test::tempDir("resection-logic");
  const std::string path = (dir / "report.json").string();
  logic.saveReport(ids.segmentsID, path);
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"liver_volume_ml", "segments", "paths", "method", "path_details", "portal_bifurcation_lps",
                          "hepatic_confluence_lps", "grid_spacing_mm", "unreached_voxels", "warnings", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j.contains("virtual_resection"));
  EXPECT_EQ(j["virtual_resection"]["removed_segments"], nlohmann::json::array({"II", "III"}));
  EXPECT_NEAR(j["virtual_resection"]["flrv_ml"].get<double>(), r.resection.volumes.flrvML, 1e-9);
  EXPECT_EQ(j["segments"].size(), 8u);
  // A surface through the MHV path: a right/left split (both parts non-empty).
  ResectionParameters byCurve;
  byCurve.segmentsID = ids.segmentsID;
  byCurve.by = ResectBy::Curves;
  for (const auto& id : ids.curveIDs)
    if (scene->nodeByID(id)->name() == "MHV") byCurve.curveIDs.push_back(id);
  ResectionResult rc;
  logic.runResection(byCurve, &rc);
  EXPECT_GT(rc.resection.volumes.resectedML, 0.2 * rc.resection.volumes.liverML);
}

namespace {

ModelNode* modelOf(Scene* scene, const SurfaceNodes& ids) { return ModelNode::SafeDownCast(scene->nodeByID(ids.modelID)); }

/// Largest distance from a handle to the model's vertices' nearest one.
double farthestHandleFromModel(const MarkupsNode& handles, vtkPolyData* model) {
  SurfaceLocator onModel(model);
  double worst = 0;
  for (const ControlPoint& h : handles.points()) worst = std::max(worst, onModel.closest(h.position).distance);
  return worst;
}

/// A slice-view drag as the view does it: one undo step around the moves.
void drag(Scene* scene, MarkupsNode* node, int index, const std::vector<Vec3>& path) {
  scene->undoStack().beginStep("Move control point");
  scene->undoStack().saveState(node);
  for (const Vec3& p : path) node->setPointPosition(index, p);
  scene->undoStack().endStep();
}

} // namespace

TEST(ResectionLogic, BendableSurfaceThroughItsHandlesSplitsKnownVolumes) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene, 1.5);
  ResectionLogic logic(scene);
  const PlanNodes plan = logic.runPlan(planOf(s));
  const SurfaceNodes ids = logic.newResectionSurface(s.liverNode->id());
  auto* handles = MarkupsNode::SafeDownCast(scene->nodeByID(ids.handlesID));
  ModelNode* model = modelOf(scene, ids);
  ASSERT_TRUE(handles && model);
  EXPECT_EQ(handles->pointCount(), 9);
  EXPECT_EQ(logic.surfaceHandles(model), handles);
  ASSERT_GT(model->polyData()->GetNumberOfPolys(), 100);
  EXPECT_LT(farthestHandleFromModel(*handles, model->polyData()), 0.5);
  double b[6];
  model->polyData()->GetBounds(b);
  EXPECT_GT(b[2], -70 - 2 - 1e-6); // clipped to the liver's bounding box (semi-axes 100, 70, 60 mm) + 2 mm
  EXPECT_LT(b[5], 60 + 2 + 1e-6);

  // Flat: the default plane's result, voxel for voxel.
  ResectionParameters bySurface;
  bySurface.segmentsID = plan.segmentsID;
  bySurface.by = ResectBy::Surface;
  bySurface.surfaceID = ids.modelID; // the model names the surface as well as its handles
  bySurface.side = ResectedSide::Positive;
  ResectionResult flat, planar;
  logic.runResection(bySurface, &flat);
  ResectionParameters byPlane = bySurface;
  byPlane.by = ResectBy::Plane;
  byPlane.planeID = logic.newResectionPlane(s.liverNode->id());
  logic.runResection(byPlane, &planar);
  EXPECT_EQ(flat.resection.parts.mask.data, planar.resection.parts.mask.data);
  EXPECT_EQ(flat.report["virtual_resection"]["by"], "surface");

  // Every handle dragged to x = 40 (one step each): the analytic cap x >= 40.
  const size_t steps = scene->undoStack().size();
  for (int i = 0; i < handles->pointCount(); ++i) {
    Vec3 q = handles->point(i).position;
    q[0] = 40;
    drag(scene, handles, i, {q});
  }
  EXPECT_EQ(scene->undoStack().size(), steps + 9) << "one undo step per drag, the model's update included";
  ResectionResult cap;
  logic.runResection(bySurface, &cap);
  EXPECT_NEAR(cap.resection.volumes.resectedML, test::ellipsoidCapML(40), 0.02 * test::ellipsoidCapML(40));

  // Bend: the centre handle 25 mm further out; the model follows it, the cut shrinks.
  const Vec3 centre = handles->point(4).position;
  drag(scene, handles, 4, {{centre[0] + 10, centre[1], centre[2]}, {centre[0] + 25, centre[1], centre[2]}});
  EXPECT_LT(farthestHandleFromModel(*handles, model->polyData()), 0.5);
  ResectionResult bent;
  logic.runResection(bySurface, &bent);
  EXPECT_LT(bent.resection.volumes.resectedML, cap.resection.volumes.resectedML - 5);
  // Undo of the drag restores the handle and the model together.
  scene->undoStack().undo(); // the resection
  scene->undoStack().undo(); // the drag
  EXPECT_NEAR(handles->point(4).position[0], 40, 1e-9);
  model->polyData()->GetBounds(b);
  EXPECT_NEAR(b[0], 40, 1e-6);
  EXPECT_NEAR(b[1], 40, 1e-6);

  // Two handles on one line across the surface: refused, the model stays.
  const vtkIdType before = model->polyData()->GetNumberOfPoints();
  Vec3 q = handles->point(4).position;
  q[0] += 30;
  handles->setPointPosition(3, {q[0], handles->point(4).position[1], handles->point(4).position[2]});
  EXPECT_FALSE(logic.lastWarnings().empty());
  EXPECT_NE(logic.lastWarnings().front().find("fold"), std::string::npos) << logic.lastWarnings().front();
  EXPECT_EQ(model->polyData()->GetNumberOfPoints(), before);
}

TEST(ResectionLogic, PlacingThePlaneAtAPointUsesTheViewNormal) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene, 1.5);
  ResectionLogic logic(scene);
  const PlanNodes plan = logic.runPlan(planOf(s));
  // A sagittal click at x = 40: normal +x; no plane yet, so one is made.
  const std::string planeID = logic.placeResectionPlane(s.liverNode->id(), "", {40, 5, -3}, {2, 0, 0});
  auto* plane = MarkupsNode::SafeDownCast(scene->nodeByID(planeID));
  ASSERT_TRUE(plane);
  for (const ControlPoint& p : plane->points()) EXPECT_NEAR(p.position[0], 40, 1e-9);
  EXPECT_NEAR(plane->point(0).position[1], 5, 1e-9);
  ResectionParameters p;
  p.segmentsID = plan.segmentsID;
  p.by = ResectBy::Plane;
  p.planeID = planeID;
  p.side = ResectedSide::Positive;
  ResectionResult r;
  logic.runResection(p, &r);
  EXPECT_NEAR(r.resection.volumes.resectedML, test::ellipsoidCapML(40), 0.02 * test::ellipsoidCapML(40));
  // An axial click moves that plane (one undo step): horizontal through z = 20.
  const size_t steps = scene->undoStack().size();
  EXPECT_EQ(logic.placeResectionPlane(s.liverNode->id(), planeID, {0, 0, 20}, {0, 0, 1}), planeID);
  EXPECT_EQ(scene->undoStack().size(), steps + 1);
  for (const ControlPoint& q : plane->points()) EXPECT_NEAR(q.position[2], 20, 1e-9);
  logic.runResection(p, &r);
  EXPECT_GT(r.resection.volumes.resectedML, 0); // the upper part
  scene->undoStack().undo();
  scene->undoStack().undo();
  for (const ControlPoint& q : plane->points()) EXPECT_NEAR(q.position[0], 40, 1e-9);
  EXPECT_THROW(logic.placeResectionPlane(s.liverNode->id(), planeID, {0, 0, 0}, {0, 0, 0}), std::invalid_argument);
  for (const ControlPoint& q : plane->points()) EXPECT_NEAR(q.position[0], 40, 1e-9);
}

TEST(ResectionLogic, ImportedCurvesAreCheckedAndSnappedOntoTheLiver) {
  auto scene = vtkSmartPointer<Scene>::New();
  ModelNode* ball = test::addSphereModel(scene, "Ball", 50);
  ResectionLogic logic(scene);
  auto* curve = scene->addNew<MarkupsNode>("Imported cut");
  curve->setType(MarkupsNode::Type::OpenCurve);
  for (const Vec3& p : std::vector<Vec3>{{50, 0, 0}, {0, 50, 0}, {-50, 0, 0}, {0, 0, 60}}) curve->addPoint(p);
  const std::vector<std::string> found = logic.checkCurveOnSurface(*curve, ball->id());
  ASSERT_EQ(found.size(), 1u);
  for (const char* part : {"Imported cut", "point 4", "10.0 mm"}) EXPECT_NE(found[0].find(part), std::string::npos) << found[0];
  EXPECT_NEAR(curve->point(3).position[2], 60, 1e-12) << "checking does not move anything";
  const size_t steps = scene->undoStack().size();
  const std::vector<std::string> snapped = logic.snapCurve(curve, ball->id());
  ASSERT_EQ(snapped.size(), 1u);
  EXPECT_NE(snapped[0].find("snapped onto it"), std::string::npos) << snapped[0];
  EXPECT_EQ(scene->undoStack().size(), steps + 1);
  SurfaceLocator surface(ball->polyData());
  for (const ControlPoint& p : curve->points()) EXPECT_LT(distanceTo(surface, p.position), 1e-6);
  EXPECT_NEAR(curve->point(3).position[2], 50, 0.2);
  EXPECT_TRUE(logic.checkCurveOnSurface(*curve, ball->id()).empty());
  scene->undoStack().undo();
  EXPECT_NEAR(curve->point(3).position[2], 60, 1e-12);
}

TEST(ResectionLogic, ACurveOffTheLiverChosenForResectionIsReported) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene);
  ResectionLogic logic(scene);
  const PlanNodes plan = logic.runPlan(planOf(s));
  auto* curve = scene->addNew<MarkupsNode>("Loaded curve");
  curve->setType(MarkupsNode::Type::OpenCurve);
  for (const Vec3& p : std::vector<Vec3>{{40, -60, 0}, {40, 0, 48}, {40, 60, 0}, {40, 0, -80}}) curve->addPoint(p);
  ResectionParameters p;
  p.segmentsID = plan.segmentsID;
  p.by = ResectBy::Curves;
  p.curveIDs = {curve->id()};
  const ResectionInput in = logic.gatherResection(p);
  ASSERT_FALSE(in.warnings.empty());
  EXPECT_NE(in.warnings.back().find("curve 'Loaded curve': point 4"), std::string::npos) << in.warnings.back();
  // The paths (derived from the surface) are not checked.
  p.curveIDs = plan.curveIDs;
  EXPECT_TRUE(logic.gatherResection(p).warnings.empty());
}

TEST(ResectionLogic, RemovingALiverDropsItsCachedSurface) {
  auto scene = vtkSmartPointer<Scene>::New();
  ModelNode* ball = test::addSphereModel(scene, "Ball", 50);
  ModelNode* other = test::addSphereModel(scene, "Other", 30);
  ResectionLogic logic(scene);
  logic.newDrawnCurve(ball->id());
  logic.newResectionPlane(other->id());
  EXPECT_EQ(logic.cachedSurfaceCount(), 2u);
  scene->removeNode(ball);
  EXPECT_EQ(logic.cachedSurfaceCount(), 1u);
}

TEST(ResectionLogic, ResectingAnUncachedLiverLeavesItsSurfaceToTheTask) {
  auto scene = vtkSmartPointer<Scene>::New();
  const auto s = test::addSyntheticLiver(scene);
  ResectionLogic logic(scene);
  const PlanNodes plan = logic.runPlan(planOf(s));
  ResectionParameters p;
  p.segmentsID = plan.segmentsID;
  p.removedSegments = {2, 3};
  const ResectionInput uncached = logic.gatherResection(p);
  EXPECT_EQ(logic.cachedSurfaceCount(), 0u) << "nothing extracted on the gathering (GUI) thread";
  EXPECT_EQ(uncached.surface.faceCount(), 0);
  ASSERT_GT(uncached.surfaceSource.mask.mask.size(), 0u) << "the liver segmentation, for the task to extract";
  const ResectionResult fromSource = ResectionLogic::computeResection(uncached);
  ASSERT_TRUE(fromSource.surfaces[0] && fromSource.surfaces[1]);

  // Once cached (a plane only needs the mesh, not the path graph), the same parts from the copy.
  logic.newResectionPlane(s.liverNode->id());
  EXPECT_EQ(logic.cachedSurfaceCount(), 1u);
  EXPECT_EQ(logic.cachedTracingCount(), 0u);
  const ResectionInput cached = logic.gatherResection(p);
  EXPECT_GT(cached.surface.faceCount(), 0);
  EXPECT_FALSE(cached.surfaceSource.isMesh());
  EXPECT_EQ(cached.surfaceSource.mask.mask.size(), 0u);
  const ResectionResult fromCache = ResectionLogic::computeResection(cached);
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(fromCache.surfaces[size_t(k)]);
    EXPECT_EQ(fromCache.surfaces[size_t(k)]->GetNumberOfPoints(), fromSource.surfaces[size_t(k)]->GetNumberOfPoints());
    EXPECT_EQ(fromCache.surfaces[size_t(k)]->GetNumberOfPolys(), fromSource.surfaces[size_t(k)]->GetNumberOfPolys());
  }
  logic.newDrawnCurve(s.liverNode->id());
  EXPECT_EQ(logic.cachedTracingCount(), 1u);
}

TEST(ResectionLogic, AHandleIsHeldOnlyOnTheSurfaceThroughItsCurrentPositions) {
  auto scene = vtkSmartPointer<Scene>::New();
  ModelNode* ball = test::addSphereModel(scene, "Ball", 50);
  ResectionLogic logic(scene);
  const SurfaceNodes ids = logic.newResectionSurface(ball->id());
  auto* handles = MarkupsNode::SafeDownCast(scene->nodeByID(ids.handlesID));
  ASSERT_TRUE(handles);
  const Vec3 old = handles->point(4).position;
  EXPECT_TRUE(logic.holdHandleOnOwnSurface(handles, 4, old, "3D"));
  EXPECT_FALSE(logic.holdHandleOnOwnSurface(handles, 4, old, "axial")) << "slice views place the point themselves";
  EXPECT_FALSE(logic.holdHandleOnOwnSurface(handles, 4, {old[0] + 5, old[1], old[2]}, "3D"));
  const Vec3 moved{old[0] + 15, old[1], old[2]};
  drag(scene, handles, 4, {moved});
  EXPECT_TRUE(logic.holdHandleOnOwnSurface(handles, 4, moved, "3D"));
  EXPECT_FALSE(logic.holdHandleOnOwnSurface(handles, 4, old, "3D")) << "the fit follows the handles";
}
