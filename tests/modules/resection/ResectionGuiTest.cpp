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
#include "landmarks/SurfaceLocator.h"
#include "resection/LiverGrid.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

using namespace hepatica;

namespace {

// The plugins this test drives, linked into a folder of their own: a plugin
// of another module left stale in the build tree by parallel work must not
// take this test down.
QString moduleDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path built = std::filesystem::path(HEPATICA_BINARY_DIR) / "lib/hepatica/modules";
    const std::filesystem::path d = test::tempDir("resection-gui-modules");
    for (const char* m : {"resection", "data", "volumes", "models", "markups"}) {
      const std::string name = std::string("libhepatica-module-") + m + ".so";
      std::filesystem::create_symlink(built / name, d / name);
    }
    return d;
  }();
  return QString::fromStdString(dir.string());
}

// The widget in the Resection panel (other panels use the same names).
template <class T>
T* inPanel(MainWindow& window, const char* name) {
  QWidget* panel = window.modulePanel("Resection");
  return panel ? panel->findChild<T*>(name) : nullptr;
}

bool selectText(QComboBox* combo, const QString& text) {
  const int i = combo ? combo->findText(text) : -1;
  if (i >= 0) combo->setCurrentIndex(i);
  return i >= 0;
}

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
