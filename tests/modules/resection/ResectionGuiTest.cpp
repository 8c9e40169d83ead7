// The Resection module driven through the main window with the real plugin
// (xvfb-run): compute paths and segments on the synthetic liver (cancel
// first), draw a curve by clicks on the 3D surface, resect by a plane and
// read the volume table, undo.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <set>

#include "ResectionTestScene.h"
#include "TestData.h"
#include "io/ModelIO.h"
#include "mesh/SurfaceLocator.h"
#include "resection/LiverGrid.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"
#include "views/SliceView.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

#include <QListWidget>

#include "app/MainWindowTestUtils.h"
#include "app/ViewTestUtils.h"
#include <vtkCamera.h>
#include <vtkRenderer.h>

using namespace hepatica;

namespace {

// The plugins this test drives.
QString moduleDir() {
  static const QString dir = test::pluginFolder("resection-gui-modules", {"resection", "data", "volumes", "models", "markups"});
  return dir;
}

// The widget in the Resection panel (other panels use the same names).
template <class T>
T* inPanel(MainWindow& window, const char* name) {
  QWidget* panel = window.modulePanel("Resection");
  return panel ? panel->findChild<T*>(name) : nullptr;
}

using test::selectText;

std::set<std::string> nodeIDs(Scene* scene) {
  std::set<std::string> ids;
  for (Node* n : scene->nodes()) ids.insert(n->id());
  return ids;
}

struct Window {
  MainWindow window;
  Scene* scene = nullptr;
  Window() {
    window.setNonInteractive(true);
    window.loadModules({moduleDir()});
    window.resize(1400, 900);
    window.show();
    scene = window.scene();
  }
};

} // namespace

TEST(ResectionGui, CancelThenComputeThenResectByPlaneAndUndo) {
  Window w;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w.window));
  Scene* scene = w.scene;
  const auto liver = test::addSyntheticLiver(scene, 1.5);
  w.window.selectModule("Resection");
  QCoreApplication::processEvents();
  ASSERT_TRUE(w.window.modulePanel("Resection")) << "the Resection plugin is loaded";
  EXPECT_EQ(inPanel<QComboBox>(w.window, "liverCombo")->currentText(), "Liver") << "inputs guessed from the names";
  EXPECT_EQ(inPanel<QComboBox>(w.window, "portalCombo")->currentText(), "Portal veins");
  EXPECT_EQ(inPanel<QComboBox>(w.window, "hepaticCombo")->currentText(), "Hepatic veins");

  // Cancel right away: nothing changes.
  const std::set<std::string> before = nodeIDs(scene);
  const size_t undoBefore = scene->undoStack().size();
  inPanel<QPushButton>(w.window, "computeButton")->click();
  ASSERT_TRUE(w.window.tasks()->busy());
  inPanel<QPushButton>(w.window, "cancelButton")->click();
  w.window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  EXPECT_EQ(nodeIDs(scene), before) << "cancel leaves the scene unchanged";
  EXPECT_EQ(scene->undoStack().size(), undoBefore);

  // Compute.
  inPanel<QPushButton>(w.window, "computeButton")->click();
  w.window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  std::set<std::string> paths;
  for (auto* m : scene->nodesOfType<MarkupsNode>())
    if (m->hasAttribute("resection.path")) paths.insert(m->name());
  EXPECT_EQ(paths, (std::set<std::string>{"LHV", "MHV", "RHV", "LPV", "RPV"}))
      << inPanel<QLabel>(w.window, "planStatusLabel")->text().toStdString();
  SegmentationNode* segments = nullptr;
  for (auto* s : scene->nodesOfType<SegmentationNode>())
    if (s->hasAttribute("resection.segments")) segments = s;
  ASSERT_TRUE(segments);
  ASSERT_EQ(segments->segments().size(), 8u);
  double sum = 0;
  for (const Segment& g : segments->segments()) {
    EXPECT_GT(segments->volumeML(g.id), 10) << g.name;
    sum += segments->volumeML(g.id);
  }
  const double liverML = countNonZero(liver.liver.liver.mask) * liver.liver.liver.voxelML();
  EXPECT_NEAR(sum, liverML, 1e-6 * liverML);
  EXPECT_EQ(inPanel<QComboBox>(w.window, "segmentsCombo")->currentText().toStdString(), segments->name());

  // Resect by a plane x = 40 mm (the cap is known).
  auto* plane = scene->addNew<MarkupsNode>("Cut");
  plane->setType(MarkupsNode::Type::Plane);
  plane->addPoint({40, 0, 0});
  plane->addPoint({40, 10, 0});
  plane->addPoint({40, 0, 10});
  QCoreApplication::processEvents();
  inPanel<QComboBox>(w.window, "byCombo")->setCurrentIndex(1);
  ASSERT_TRUE(selectText(inPanel<QComboBox>(w.window, "planeCombo"), "Cut"));
  const size_t nodesBeforeResection = scene->nodeCount();
  inPanel<QPushButton>(w.window, "resectButton")->click();
  w.window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  auto* table = inPanel<QTableWidget>(w.window, "volumeTable");
  ASSERT_GE(table->rowCount(), 9);
  double resected = -1;
  for (int r = 0; r < table->rowCount(); ++r)
    if (table->item(r, 0)->text() == "Liver") resected = table->item(r, 2)->text().toDouble();
  const double cap = test::ellipsoidCapML(40);
  EXPECT_NEAR(resected, cap, 0.02 * cap) << "the table's resected volume is the ellipsoid cap";
  EXPECT_TRUE(inPanel<QLabel>(w.window, "flrvLabel")->text().contains("FLRV"));
  int parts = 0;
  for (Node* n : scene->nodes()) parts += n->attribute("resection.partsOf") == segments->id() ? 1 : 0;
  EXPECT_EQ(parts, 3) << "the parts as a segmentation and as two surface models";

  // Undo removes the resection, then the plan.
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(scene->nodeCount(), nodesBeforeResection);
  ASSERT_TRUE(scene->undoStack().undo()); // the plan (adding the plane by code made no undo step)
  for (auto* m : scene->nodesOfType<MarkupsNode>()) EXPECT_FALSE(m->hasAttribute("resection.path")) << m->name();
  for (auto* s : scene->nodesOfType<SegmentationNode>()) EXPECT_FALSE(s->hasAttribute("resection.segments"));
}

TEST(ResectionGui, ClicksOnTheThreeDSurfaceDrawACurveOnIt) {
  Window w;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w.window));
  Scene* scene = w.scene;
  ModelNode* ball = test::addSphereModel(scene, "Liver", 60);
  scene->setLayout("3dOnly");
  QCoreApplication::processEvents();
  w.window.views()->resetViews();
  w.window.selectModule("Resection");
  QCoreApplication::processEvents();
  ASSERT_EQ(inPanel<QComboBox>(w.window, "liverCombo")->currentText(), "Liver");
  inPanel<QPushButton>(w.window, "newCurveButton")->click();
  auto* draw = inPanel<QPushButton>(w.window, "drawButton");
  ASSERT_TRUE(draw->isChecked()) << "a new curve starts drawing";
  ThreeDView* view = w.window.views()->threeDView();
  ASSERT_TRUE(view && view->isVisible());
  const QPoint centre(view->width() / 2, view->height() / 2);
  for (const QPoint& pos : {centre + QPoint(-60, -40), centre + QPoint(50, -20), centre + QPoint(20, 60)}) {
    Vec3 picked;
    ASSERT_TRUE(view->pickSurface(pos, picked)) << "the ball fills the middle of the view";
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, pos);
    QCoreApplication::processEvents();
  }
  MarkupsNode* points = nullptr;
  MarkupsNode* curve = nullptr;
  for (auto* m : scene->nodesOfType<MarkupsNode>()) {
    if (m->hasAttribute("resection.drawnCurve")) points = m;
    else if (m->hasAttribute("resection.tracedFrom")) curve = m;
  }
  ASSERT_TRUE(points && curve);
  ASSERT_EQ(points->pointCount(), 3) << "three clicks, three control points";
  EXPECT_EQ(inPanel<QTableWidget>(w.window, "pointsTable")->rowCount(), 3);
  SurfaceLocator surface(ball->polyData());
  for (const ControlPoint& p : points->points()) EXPECT_LT(surface.closest(p.position).distance, 1e-3);
  ASSERT_GT(curve->pointCount(), 10);
  for (const ControlPoint& p : curve->points()) EXPECT_LT(surface.closest(p.position).distance, 1e-6);
  inPanel<QCheckBox>(w.window, "closedCheck")->setChecked(true);
  EXPECT_EQ(curve->type(), MarkupsNode::Type::ClosedCurve);
  // Delete the second point through the table.
  auto* table = inPanel<QTableWidget>(w.window, "pointsTable");
  table->selectRow(1);
  inPanel<QPushButton>(w.window, "deletePointButton")->click();
  EXPECT_EQ(points->pointCount(), 2);
  EXPECT_EQ(table->rowCount(), 2);
  EXPECT_EQ(curve->type(), MarkupsNode::Type::OpenCurve);
  draw->setChecked(false);
}

// The "done when" on the real patient, as a new user would: the
// meshes loaded under their file names, inputs guessed, compute, remove II
// and III with the tumours excluded, and the FLRV the CLI reports.
TEST(ResectionGui, SksurgeryPatientFromMeshesToTheFLRV) {
  HEPATICA_REQUIRE_SHARED(dir, "sksurgery-liver/patient_liver_models");
  Window w;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w.window));
  Scene* scene = w.scene;
  for (const char* name : {"liver", "portal_vein", "hepatic_veins", "liver_tumours"}) {
    vtkSmartPointer<ModelNode> m = io::readModel((dir / (std::string(name) + ".vtk")).string());
    m->setName(name);
    scene->addNode(m);
    m->ensureDisplayNode();
  }
  w.window.selectModule("Resection");
  QCoreApplication::processEvents();
  EXPECT_EQ(inPanel<QComboBox>(w.window, "liverCombo")->currentText(), "liver");
  EXPECT_EQ(inPanel<QComboBox>(w.window, "portalCombo")->currentText(), "portal_vein");
  EXPECT_EQ(inPanel<QComboBox>(w.window, "hepaticCombo")->currentText(), "hepatic_veins");
  EXPECT_EQ(inPanel<QComboBox>(w.window, "tumourCombo")->currentText(), "liver_tumours");
  EXPECT_TRUE(inPanel<QCheckBox>(w.window, "tumourCheck")->isChecked());
  inPanel<QPushButton>(w.window, "computeButton")->click();
  w.window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  SegmentationNode* segments = nullptr;
  for (auto* s : scene->nodesOfType<SegmentationNode>())
    if (s->hasAttribute("resection.segments")) segments = s;
  ASSERT_TRUE(segments) << inPanel<QLabel>(w.window, "planStatusLabel")->text().toStdString();
  inPanel<QComboBox>(w.window, "byCombo")->setCurrentIndex(0);
  inPanel<QCheckBox>(w.window, "segmentCheck_II")->setChecked(true);
  inPanel<QCheckBox>(w.window, "segmentCheck_III")->setChecked(true);
  inPanel<QPushButton>(w.window, "resectButton")->click();
  w.window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  const QString flrv = inPanel<QLabel>(w.window, "flrvLabel")->text();
  std::cout << "[ patient ] " << flrv.toStdString() << "\n";
  // hepatica-cli resection ... --remove-segments II,III --tumours liver_tumours.vtk (docs/resection.md): 71.2 %.
  EXPECT_TRUE(flrv.contains("= 71.2 %")) << flrv.toStdString();
  EXPECT_TRUE(flrv.contains("tumours 96.6 ml")) << flrv.toStdString();
  if (!qEnvironmentVariableIsEmpty("HEPATICA_SCREENSHOT_DIR")) { // for looking at the result, not a check
    scene->setLayout("3dOnly");
    QCoreApplication::processEvents();
    w.window.views()->resetViews();
    w.window.views()->threeDView()->waitForSegmentSurfaces();
    QCoreApplication::processEvents();
    w.window.grab().save(qEnvironmentVariable("HEPATICA_SCREENSHOT_DIR") + "/resection-patient.png");
  }
}

namespace {

/// A left-button drag through the midpoint, as the mouse does it.
/// Volume (ml) of the cap z >= h of the synthetic ellipsoid (semi-axes 100, 70, 60 mm).
double zCapML(double h) { return M_PI * 100 * 70 * (60 - h) * (60 - h) * (120 + h) / (3 * 60 * 60) / 1000.0; }

double liverResectedCell(MainWindow& window) {
  auto* table = inPanel<QTableWidget>(window, "volumeTable");
  for (int r = 0; table && r < table->rowCount(); ++r)
    if (table->item(r, 0)->text() == "Liver") return table->item(r, 2)->text().toDouble();
  return -1;
}

void resect(Window& w) {
  inPanel<QPushButton>(w.window, "resectButton")->click();
  w.window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
}

} // namespace

TEST(ResectionGui, APlanePlacedByClicksThenBentByDraggingAHandle) {
  Window w;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w.window));
  Scene* scene = w.scene;
  test::addSyntheticLiver(scene, 2.0);
  scene->setLayout("fourUp");
  QCoreApplication::processEvents();
  w.window.views()->resetViews();
  w.window.selectModule("Resection");
  QCoreApplication::processEvents();
  inPanel<QPushButton>(w.window, "computeButton")->click();
  w.window.tasks()->waitForFinished();
  QCoreApplication::processEvents();

  // An axial click with Place plane on: the horizontal plane through the clicked point.
  SliceView* axial = w.window.views()->sliceView("axial");
  ASSERT_TRUE(axial && axial->isVisible());
  axial->jumpTo({0, 0, 20.5});
  auto* place = inPanel<QPushButton>(w.window, "placePlaneButton");
  place->click();
  ASSERT_TRUE(place->isChecked());
  const QPoint click = axial->lpsToWidget({10, 5, 20.5}).toPoint();
  const Vec3 clicked = axial->widgetToLPS(click);
  QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, click);
  QCoreApplication::processEvents();
  auto* planeCombo = inPanel<QComboBox>(w.window, "planeCombo");
  MarkupsNode* plane = nullptr;
  for (auto* m : scene->nodesOfType<MarkupsNode>())
    if (m->type() == MarkupsNode::Type::Plane) plane = m;
  ASSERT_TRUE(plane) << "the click made a plane";
  EXPECT_EQ(planeCombo->currentText().toStdString(), plane->name());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(plane->point(0).position[a], clicked[a], 1e-9);
  for (const ControlPoint& p : plane->points()) EXPECT_NEAR(p.position[2], clicked[2], 1e-9) << "normal: the axial view's";
  EXPECT_EQ(inPanel<QComboBox>(w.window, "byCombo")->currentIndex(), 1);
  inPanel<QComboBox>(w.window, "sideCombo")->setCurrentIndex(1); // the side the normal points to: superior
  resect(w);
  const double cap = zCapML(clicked[2]);
  const double planeCut = liverResectedCell(w.window);
  EXPECT_NEAR(planeCut, cap, 0.03 * cap) << "the table's resected volume is the cap above the clicked height";

  // In 3D the plane faces the viewer through the picked point.
  ThreeDView* view = w.window.views()->threeDView();
  view->waitForSegmentSurfaces();
  view->resetCamera();
  view->renderNow();
  const QPoint centre(view->width() / 2, view->height() / 2);
  Vec3 picked;
  ASSERT_TRUE(view->pickSurface(centre, picked));
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, centre);
  QCoreApplication::processEvents();
  double dop[3];
  view->renderer()->GetActiveCamera()->GetDirectionOfProjection(dop);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(plane->point(0).position[a], picked[a], 1e-6);
  for (int i = 1; i < 3; ++i) {
    double along = 0;
    for (int a = 0; a < 3; ++a) along += (plane->point(i).position[a] - picked[a]) * dop[a];
    EXPECT_NEAR(along, 0, 1e-6) << "the plane is perpendicular to the view direction";
  }
  ASSERT_TRUE(scene->undoStack().undo()); // back to the axial placement
  for (const ControlPoint& p : plane->points()) EXPECT_NEAR(p.position[2], clicked[2], 1e-9);
  place->click();
  ASSERT_FALSE(place->isChecked());

  // New surface from that plane; bend it by dragging the centre handle up 15 mm in the coronal view.
  inPanel<QPushButton>(w.window, "newSurfaceButton")->click();
  QCoreApplication::processEvents();
  MarkupsNode* handles = nullptr;
  for (auto* m : scene->nodesOfType<MarkupsNode>())
    if (m->hasAttribute("resection.surfaceModel")) handles = m;
  ASSERT_TRUE(handles);
  auto* model = ModelNode::SafeDownCast(scene->nodeByID(handles->attribute("resection.surfaceModel")));
  ASSERT_TRUE(model && model->polyData()->GetNumberOfPolys() > 100);
  EXPECT_EQ(inPanel<QComboBox>(w.window, "byCombo")->currentIndex(), 3);
  resect(w);
  EXPECT_NEAR(liverResectedCell(w.window), planeCut, 1e-9) << "a flat surface cuts as its plane";
  SliceView* coronal = w.window.views()->sliceView("coronal");
  ASSERT_TRUE(coronal && coronal->isVisible());
  const Vec3 h4 = handles->point(4).position;
  coronal->jumpTo(h4);
  QCoreApplication::processEvents();
  const QPointF from = coronal->lpsToWidget(h4), to = coronal->lpsToWidget({h4[0], h4[1], h4[2] + 15});
  const size_t steps = scene->undoStack().size();
  test::drag(coronal, from, to);
  const Vec3 dropped = coronal->widgetToLPS(to);
  EXPECT_NEAR(handles->point(4).position[2], dropped[2], 1e-6) << "the handle followed the mouse";
  EXPECT_GT(handles->point(4).position[2], h4[2] + 10);
  EXPECT_EQ(scene->undoStack().size(), steps + 1) << "one undo step for the drag and the surface's update";
  EXPECT_LT(SurfaceLocator(model->polyData()).closest(handles->point(4).position).distance, 0.5) << "the model follows";
  resect(w);
  EXPECT_LT(liverResectedCell(w.window), planeCut - 5) << "the bump takes volume from the upper part";
  ASSERT_TRUE(scene->undoStack().undo()); // the resection
  ASSERT_TRUE(scene->undoStack().undo()); // the drag
  EXPECT_NEAR(handles->point(4).position[2], h4[2], 1e-9);
}

TEST(ResectionGui, ALoadedCurveIsCheckedWhenChosenAndSnappedByTheButton) {
  Window w;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w.window));
  Scene* scene = w.scene;
  ModelNode* ball = test::addSphereModel(scene, "Liver", 50);
  w.window.selectModule("Resection");
  QCoreApplication::processEvents();
  // As a .mrk.json reader adds it: complete before it enters the scene.
  auto loaded = vtkSmartPointer<MarkupsNode>::New();
  loaded->setName("Loaded curve");
  loaded->setType(MarkupsNode::Type::OpenCurve);
  for (const Vec3& p : std::vector<Vec3>{{50, 0, 0}, {0, 50, 0}, {0, 0, 58}}) loaded->addPoint(p);
  scene->addNode(loaded);
  MarkupsNode* curve = loaded;
  QCoreApplication::processEvents();
  auto* list = inPanel<QListWidget>(w.window, "curvesList");
  ASSERT_TRUE(list);
  QListWidgetItem* item = nullptr;
  for (int i = 0; i < list->count(); ++i)
    if (list->item(i)->text() == "Loaded curve") item = list->item(i);
  ASSERT_TRUE(item);
  item->setCheckState(Qt::Checked);
  const QString status = inPanel<QLabel>(w.window, "curvesStatusLabel")->text();
  for (const char* part : {"Loaded curve", "point 3", "8.0 mm"}) EXPECT_TRUE(status.contains(part)) << status.toStdString();
  inPanel<QPushButton>(w.window, "snapCurvesButton")->click();
  EXPECT_TRUE(inPanel<QLabel>(w.window, "curvesStatusLabel")->text().contains("Snapped 1"));
  SurfaceLocator surface(ball->polyData());
  for (const ControlPoint& p : curve->points()) EXPECT_LT(surface.closest(p.position).distance, 1e-6);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_NEAR(curve->point(2).position[2], 58, 1e-12);
}
