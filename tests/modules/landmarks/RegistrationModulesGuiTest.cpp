// The Landmarks and Spherical Mapping modules driven through the main
// window with the real plugins (runs under xvfb-run): two demo livers,
// landmarks proposed on one and placed by clicks on the other, mapping run
// through the task runner.
#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cmath>
#include <iostream>
#include <set>

#include <QCheckBox>
#include <QLabel>
#include <QSpinBox>
#include <QStatusBar>
#include <map>

#include "DemoLivers.h"
#include "io/ModelIO.h"
#include "mesh/CgalMeshOps.h"
#include "mesh/MeshTopology.h"
#include "phantom/AbdominalPhantom.h"
#include "scene/SegmentationNode.h"
#include "app/MainWindowTestUtils.h"
#include "app/ViewTestUtils.h"
#include "landmarks/SurfaceLandmarks.h"
#include "mesh/SurfaceLocator.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/VectorMath.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"
#include "scene/UndoStack.h"
#include "views/SliceView.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"
#include <vtkCamera.h>
#include <vtkRenderer.h>

using namespace hepatica;

namespace {

// The widget of the shown module panel (several panels use the same names).
template <class T>
T* shown(QWidget* window, const char* name) {
  for (T* w : window->findChildren<T*>(name))
    if (w->isVisible()) return w;
  return nullptr;
}

using test::selectData;
using test::selectText;

ModelNode* addLiver(Scene* scene, const std::string& name, vtkPolyData* poly) {
  auto* m = scene->addNew<ModelNode>(name);
  m->setPolyData(poly);
  m->ensureDisplayNode();
  return m;
}

// The main window with the real plugins this test drives.
bool showWithModules(MainWindow& window) {
  static const QString plugins =
      test::pluginFolder("registration-gui-modules", {"surface", "landmarks", "spheremapping", "data", "models", "markups"});
  return test::showWithModules(window, plugins);
}

} // namespace

TEST(RegistrationModulesGui, PlaceLandmarksOnTwoLiversAndMapThemThroughTheMainWindow) {
  MainWindow window;
  ASSERT_TRUE(showWithModules(window));
  Scene* scene = window.scene();
  auto source = vtkSmartPointer<vtkPolyData>::New();
  source->DeepCopy(test::demoLiver().surface);
  ModelNode* sourceModel = addLiver(scene, "Source liver", source);
  ModelNode* targetModel = addLiver(scene, "Target liver", test::deformedCopy(source));
  scene->setLayout("3dOnly");
  QCoreApplication::processEvents();
  window.views()->resetViews();

  // Source: propose and accept.
  window.selectModule("Landmarks");
  QCoreApplication::processEvents();
  ASSERT_TRUE(selectText(shown<QComboBox>(&window, "modelCombo"), "Source liver"));
  ASSERT_TRUE(selectData(shown<QComboBox>(&window, "templateCombo"), "hepatectomy-11"));
  shown<QPushButton>(&window, "newLandmarksButton")->click();
  shown<QPushButton>(&window, "proposeButton")->click();
  shown<QPushButton>(&window, "acceptAllButton")->click();
  auto sourceLm = std::find_if(scene->nodesOfType<MarkupsNode>().begin(), scene->nodesOfType<MarkupsNode>().end(),
                               [&](MarkupsNode* n) { return n->referenceID(role::LandmarksOf) == sourceModel->id(); });
  std::vector<MarkupsNode*> lists = scene->nodesOfType<MarkupsNode>();
  ASSERT_EQ(lists.size(), 1u);
  MarkupsNode* src = lists[0];
  (void)sourceLm;
  ASSERT_EQ(nextUnplaced(*src), -1) << "all 11 proposed and accepted";

  // Target: "Place next" and clicks. The first is a real click in the 3D
  // view (picked on the surface); the others go through the same signal the
  // views emit after picking, at the deformed source positions.
  ASSERT_TRUE(selectText(shown<QComboBox>(&window, "modelCombo"), "Target liver"));
  shown<QPushButton>(&window, "newLandmarksButton")->click();
  MarkupsNode* tgt = nullptr;
  for (auto* n : scene->nodesOfType<MarkupsNode>())
    if (n->referenceID(role::LandmarksOf) == targetModel->id()) tgt = n;
  ASSERT_TRUE(tgt);
  auto* place = shown<QPushButton>(&window, "placeButton");
  place->click();
  ASSERT_TRUE(place->isChecked());
  ThreeDView* view = window.views()->threeDView();
  ASSERT_TRUE(view && view->isVisible());
  const QPoint centre(view->width() / 2, view->height() / 2);
  Vec3 picked;
  ASSERT_TRUE(view->pickSurface(centre, picked)) << "the livers fill the middle of the 3D view";
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, centre);
  QCoreApplication::processEvents();
  ASSERT_EQ(landmarkState(*tgt, 0), LandmarkState::Placed) << "a click placed landmark 1";
  ASSERT_TRUE(surfaceBinding(*tgt, 0));
  // Re-place landmark 1 where the deformation puts it, then the others.
  auto* table = shown<QTableWidget>(&window, "landmarkTable");
  table->selectRow(0);
  shown<QPushButton>(&window, "replaceButton")->click();
  for (int i = 0; i < src->pointCount(); ++i)
    emit window.views()->pointPlaced(test::deformLiver(src->point(i).position), "3d");
  QCoreApplication::processEvents();
  EXPECT_EQ(nextUnplaced(*tgt), -1);
  EXPECT_FALSE(place->isChecked()) << "place mode ends with the last landmark";
  EXPECT_EQ(table->rowCount(), 11);
  EXPECT_EQ(table->item(10, 2)->text(), "placed");

  // Spherical Mapping.
  window.selectModule("Spherical Mapping");
  QCoreApplication::processEvents();
  ASSERT_TRUE(selectText(shown<QComboBox>(&window, "sourceModelCombo"), "Source liver"));
  ASSERT_TRUE(selectText(shown<QComboBox>(&window, "targetModelCombo"), "Target liver"));
  EXPECT_EQ(shown<QComboBox>(&window, "sourceLandmarksCombo")->currentText().toStdString(), src->name());
  EXPECT_EQ(shown<QComboBox>(&window, "targetLandmarksCombo")->currentText().toStdString(), tgt->name());
  const size_t nodesBefore = scene->nodes().size();
  QElapsedTimer clock;
  clock.start();
  shown<QPushButton>(&window, "runButton")->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  std::cout << "[ mapping ] GUI run on " << source->GetNumberOfPoints() << "-vertex livers: " << clock.elapsed() / 1000.0
            << " s (click to result)\n";
  ASSERT_GT(scene->nodes().size(), nodesBefore);

  int spheres = 0, registered = 0;
  for (auto* m : scene->nodesOfType<ModelNode>()) {
    if (m->hasAttribute("mapping.sphereOf")) {
      ++spheres;
      EXPECT_TRUE(m->polyData()->GetPointData()->GetArray("AngleDistortionVertex")) << m->name();
    }
    if (m->hasAttribute("mapping.registeredOnto")) {
      ++registered;
      EXPECT_TRUE(m->polyData()->GetPointData()->GetArray("DistanceToTarget"));
      EXPECT_EQ(m->modelDisplay()->activeScalars(), "DistanceToTarget");
    }
  }
  EXPECT_EQ(spheres, 2);
  EXPECT_EQ(registered, 1);
  // Shown in two 3D views, each sphere in its own.
  EXPECT_EQ(scene->layout(), "dual3d");
  ASSERT_EQ(window.views()->threeDViews().size(), 2u);
  for (ThreeDView* v : window.views()->threeDViews()) EXPECT_TRUE(v->isVisible()) << v->viewName();
  for (auto* m : scene->nodesOfType<ModelNode>()) {
    if (!m->hasAttribute("mapping.sphereOf")) continue;
    const bool ofSource = m->attribute("mapping.sphereOf") == "Source liver";
    EXPECT_EQ(m->displayNode()->viewNames(), std::set<std::string>{ofSource ? "3d" : "3d2"}) << m->name();
    EXPECT_TRUE(m->referenceID(role::Transform).empty()) << "no placement transforms in two views";
  }
  // The view choices re-assign the second view: the target liver beside the source sphere.
  auto* rightView = shown<QComboBox>(&window, "rightViewCombo");
  ASSERT_TRUE(rightView);
  rightView->setCurrentIndex(rightView->findText("Target liver"));
  EXPECT_TRUE(targetModel->displayNode()->visibleIn("3d2"));
  EXPECT_FALSE(targetModel->displayNode()->visibleIn("3d"));
  if (!qEnvironmentVariableIsEmpty("HEPATICA_SCREENSHOT_DIR")) { // for looking at the result, not a check
    window.views()->resetViews();
    QCoreApplication::processEvents();
    window.grab().save(qEnvironmentVariable("HEPATICA_SCREENSHOT_DIR") + "/spherical-mapping.png");
  }
  auto* report = shown<QTableWidget>(&window, "reportTable");
  ASSERT_TRUE(report);
  bool flippedRow = false;
  for (int r = 0; r < report->rowCount(); ++r)
    if (report->item(r, 0)->text().startsWith("flipped triangles")) {
      flippedRow = true;
      EXPECT_EQ(report->item(r, 1)->text(), "0 / 0");
    }
  EXPECT_TRUE(flippedRow);
}

TEST(RegistrationModulesGui, LandmarkPlacedByAnAxialClickDraggedInSliceAnd3DViewsLabelledInSlices) {
  MainWindow window;
  ASSERT_TRUE(showWithModules(window));
  Scene* scene = window.scene();
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->DeepCopy(test::demoLiver().surface);
  ModelNode* liver = addLiver(scene, "Liver", poly);
  scene->setLayout("conventional");
  QCoreApplication::processEvents();
  window.views()->resetViews();
  window.selectModule("Landmarks");
  QCoreApplication::processEvents();
  ASSERT_TRUE(selectText(shown<QComboBox>(&window, "modelCombo"), "Liver"));
  ASSERT_TRUE(selectData(shown<QComboBox>(&window, "templateCombo"), "hepatectomy-11"));
  shown<QPushButton>(&window, "newLandmarksButton")->click();
  ASSERT_EQ(scene->nodesOfType<MarkupsNode>().size(), 1u);
  MarkupsNode* lm = scene->nodesOfType<MarkupsNode>().front();
  const SurfaceLocator locator(poly);

  // A liver boundary point on the axial slice through the liver's middle,
  // well inside the axial view: that is where the user clicks.
  SliceView* axial = window.views()->sliceView("axial");
  ASSERT_TRUE(axial && axial->isVisible());
  double b[6];
  poly->GetBounds(b);
  const double zMid = 0.5 * (b[4] + b[5]);
  Vec3 target{0, 0, 1e9};
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    Vec3 p;
    poly->GetPoint(i, p.data());
    const QPointF w = axial->lpsToWidget(p);
    const bool inside = w.x() > 30 && w.y() > 30 && w.x() < axial->width() - 30 && w.y() < axial->height() - 30;
    if (inside && std::abs(p[2] - zMid) < std::abs(target[2] - zMid)) target = p;
  }
  ASSERT_LT(std::abs(target[2] - zMid), 5.0) << "a liver vertex in the axial view";
  axial->jumpTo(target);
  auto* place = shown<QPushButton>(&window, "placeButton");
  place->click();
  const QPoint click = axial->lpsToWidget(target).toPoint();
  const Vec3 clicked = axial->widgetToLPS(click);
  QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, click);
  QCoreApplication::processEvents();
  ASSERT_EQ(landmarkState(*lm, 0), LandmarkState::Placed) << "the axial click placed landmark 1";
  const Vec3 p0 = lm->point(0).position;
  EXPECT_LT(locator.closest(p0).distance, 1e-6) << "on the surface";
  EXPECT_LE(distance(p0, clicked), 0.75) << "within one voxel (0.75 x 0.75 x 3 mm) of the click";
  ASSERT_TRUE(surfaceBinding(*lm, 0));
  place->click(); // place mode off: clicks navigate, drags move points
  ASSERT_FALSE(place->isChecked());

  // The label is drawn beside the point in the slice view.
  axial->jumpTo(p0);
  auto* display = MarkupsDisplayNode::SafeDownCast(lm->displayNode());
  ASSERT_TRUE(display && display->labelsVisible());
  const QImage withLabels = axial->grabFramebuffer();
  display->setLabelsVisible(false);
  QCoreApplication::processEvents();
  const QImage without = axial->grabFramebuffer();
  display->setLabelsVisible(true);
  const double dpr = axial->devicePixelRatioF();
  const QPointF at = axial->lpsToWidget(p0) * dpr;
  int changed = 0;
  for (int y = int(at.y()) - 30; y <= int(at.y()) + 5; ++y)
    for (int x = int(at.x()); x <= int(at.x()) + 40; ++x)
      if (x >= 0 && y >= 0 && x < withLabels.width() && y < withLabels.height())
        changed += withLabels.pixel(x, y) != without.pixel(x, y);
  EXPECT_GT(changed, 10) << "the label '1' is drawn to the upper right of its point";

  // Drag in the axial view: the landmark follows, re-snapped to the surface; one undo step.
  const size_t steps = scene->undoStack().size();
  const QPointF from = axial->lpsToWidget(p0), to = from + QPointF(12, 8);
  test::drag(axial, from, to);
  const Vec3 expected = locator.closest(axial->widgetToLPS(to)).position;
  const Vec3 p1 = lm->point(0).position;
  EXPECT_LT(distance(p1, expected), 1e-6) << "the surface point nearest the drop point";
  EXPECT_GT(distance(p1, p0), 1.0);
  EXPECT_LT(bindingResidual(*lm, poly), 1e-9);
  ASSERT_EQ(scene->undoStack().size(), steps + 1);
  scene->undoStack().undo();
  lm = scene->nodesOfType<MarkupsNode>().front();
  EXPECT_LT(distance(lm->point(0).position, p0), 1e-9) << "undo restores the landmark";

  // Drag in the 3D view onto the liver under the view's centre.
  ThreeDView* view = window.views()->threeDView();
  view->resetCamera();
  view->renderNow();
  const QPointF start = view->worldToWidget(lm->point(0).position);
  const QPointF centre(view->width() / 2.0, view->height() / 2.0);
  Vec3 onSurface;
  ASSERT_TRUE(view->pickSurface(centre, onSurface));
  ASSERT_GT(std::hypot(start.x() - centre.x(), start.y() - centre.y()), 10.0);
  double dop[3];
  view->renderer()->GetActiveCamera()->GetDirectionOfProjection(dop);
  test::drag(view, start, centre);
  const Vec3 p2 = lm->point(0).position;
  EXPECT_LT(distance(p2, locator.closest(onSurface).position), 1e-6) << "snapped where the mouse let go";
  EXPECT_LT(bindingResidual(*lm, poly), 1e-9);
  double after[3];
  view->renderer()->GetActiveCamera()->GetDirectionOfProjection(after);
  EXPECT_NEAR(after[0], dop[0], 1e-12) << "the drag did not rotate the camera";
  EXPECT_NEAR(after[2], dop[2], 1e-12);
  ASSERT_EQ(scene->undoStack().size(), steps + 1);
  scene->undoStack().undo();
  lm = scene->nodesOfType<MarkupsNode>().front();
  EXPECT_LT(distance(lm->point(0).position, p0), 1e-9);
  EXPECT_EQ(liver->referenceID(role::Transform), lm->referenceID(role::Transform));
}

// As a new user would: the demo case's liver segmentation and a raw second
// liver file (with a hole), both prepared in the Surface module (a cancelled
// run and a refused one first), landmarks proposed and accepted on both in
// the Landmarks module, then the Spherical Mapping module.
TEST(RegistrationModulesGui, NewUserPreparesTwoLiversProposesLandmarksAndMapsThem) {
  // File > Open demo case, with the phantom of the demo livers (no noise or tumours).
  MainWindow::setDemoCaseSource([](Progress& progress) {
    PhantomOptions o;
    o.size = {384, 384, 80};
    o.spacing = {0.75, 0.75, 3.0};
    o.noiseSigma = 0;
    o.tumourCount = 0;
    return generatePhantom(o, progress);
  });
  MainWindow window;
  ASSERT_TRUE(showWithModules(window));
  Scene* scene = window.scene();
  window.openDemoCase();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  MainWindow::setDemoCaseSource({});
  ASSERT_EQ(scene->nodesOfType<SegmentationNode>().size(), 1u);

  // The second liver: a raw export with a hole, opened from a file.
  TriangleSoup soup = soupFromPolyData(test::deformedCopy(test::rawDemoLiver().surface));
  soup.triangles.resize(soup.triangles.size() - 30);
  const std::string file = (test::tempDir("new-user-livers") / "second-liver.vtk").string();
  {
    auto m = vtkSmartPointer<ModelNode>::Take(ModelNode::New());
    m->setPolyData(polyDataFromSoup(soup));
    io::writeModel(*m, file);
  }
  window.openFiles({QString::fromStdString(file)});
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  ASSERT_EQ(scene->nodesOfType<ModelNode>().size(), 1u);
  ModelNode* raw = scene->nodesOfType<ModelNode>().front();

  // Surface module: the segmentation's liver segment.
  window.selectModule("Surface");
  QCoreApplication::processEvents();
  auto* input = shown<QComboBox>(&window, "inputCombo");
  ASSERT_TRUE(input);
  ASSERT_TRUE(selectText(input, "Liver (ground truth)"));
  auto* segment = shown<QComboBox>(&window, "segmentCombo");
  ASSERT_TRUE(segment && segment->isEnabled());
  EXPECT_EQ(segment->currentText(), "Liver") << "the liver segment is chosen";
  EXPECT_EQ(shown<QSpinBox>(&window, "verticesSpin")->value(), 12000);
  auto* run = shown<QPushButton>(&window, "runButton");
  run->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  ModelNode* first = nullptr;
  for (auto* m : scene->nodesOfType<ModelNode>())
    if (m->hasAttribute("surface.preparedFrom")) first = m;
  ASSERT_TRUE(first) << window.statusBar()->currentMessage().toStdString();
  EXPECT_EQ(first->name(), "Liver (ground truth) Liver prepared") << "named after the segmentation and its segment";
  EXPECT_EQ(analyzeTopology(first->polyData()).genus(), 0);
  EXPECT_GT(shown<QTableWidget>(&window, "reportTable")->rowCount(), 3);

  // The raw file: Check lists the hole; a run without repair is refused
  // saying what to do; a cancelled run leaves the scene as it was.
  ASSERT_TRUE(selectText(input, "second-liver"));
  EXPECT_FALSE(segment->isEnabled());
  shown<QPushButton>(&window, "checkButton")->click();
  auto* report = shown<QTableWidget>(&window, "reportTable");
  ASSERT_GE(report->rowCount(), 1);
  EXPECT_TRUE(report->item(0, 1)->text().contains("boundary edges")) << report->item(0, 1)->text().toStdString();
  const size_t nodes = scene->nodes().size(), steps = scene->undoStack().size();
  auto* repair = shown<QCheckBox>(&window, "repairCheck");
  repair->setChecked(false);
  run->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  EXPECT_TRUE(window.statusBar()->currentMessage().contains("tick 'Repair defects'"))
      << window.statusBar()->currentMessage().toStdString();
  EXPECT_EQ(scene->nodes().size(), nodes);
  repair->setChecked(true);
  run->click();
  ASSERT_TRUE(window.tasks()->busy());
  shown<QPushButton>(&window, "cancelButton")->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  EXPECT_EQ(scene->nodes().size(), nodes);
  EXPECT_EQ(scene->undoStack().size(), steps);
  EXPECT_TRUE(raw->displayNode()->visible());
  EXPECT_TRUE(run->isEnabled());
  run->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  ModelNode* second = nullptr;
  for (auto* m : scene->nodesOfType<ModelNode>())
    if (m->attribute("surface.preparedFrom") == "second-liver") second = m;
  ASSERT_TRUE(second) << window.statusBar()->currentMessage().toStdString();
  EXPECT_FALSE(raw->displayNode()->visible()) << "the raw input is hidden";
  const MeshTopology t = analyzeTopology(second->polyData());
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
  EXPECT_NEAR(double(t.vertices), 12000.0, 600.0);

  // Landmarks module: propose and accept on both prepared livers.
  window.selectModule("Landmarks");
  QCoreApplication::processEvents();
  // The two livers of the pair are proposed in one frame (automatic, chosen for the pair).
  shown<QCheckBox>(&window, "pairFrameCheck")->setChecked(true);
  for (ModelNode* liver : {first, second}) {
    ModelNode* otherLiver = liver == first ? second : first;
    ASSERT_TRUE(selectText(shown<QComboBox>(&window, "modelCombo"), QString::fromStdString(liver->name())));
    ASSERT_TRUE(selectText(shown<QComboBox>(&window, "pairModelCombo"), QString::fromStdString(otherLiver->name())));
    ASSERT_TRUE(selectData(shown<QComboBox>(&window, "templateCombo"), "hepatectomy-11"));
    shown<QPushButton>(&window, "newLandmarksButton")->click();
    shown<QPushButton>(&window, "proposeButton")->click();
    EXPECT_NE(window.statusBar()->currentMessage().toStdString().find("the other liver of the pair too"), std::string::npos)
        << window.statusBar()->currentMessage().toStdString();
    shown<QPushButton>(&window, "acceptAllButton")->click();
  }
  std::map<std::string, MarkupsNode*> landmarksOf;
  for (auto* n : scene->nodesOfType<MarkupsNode>())
    if (!n->referenceID(role::LandmarksOf).empty()) landmarksOf[n->referenceID(role::LandmarksOf)] = n;
  ASSERT_TRUE(landmarksOf.count(first->id()) && landmarksOf.count(second->id()));
  EXPECT_EQ(nextUnplaced(*landmarksOf[first->id()]), -1);
  EXPECT_EQ(nextUnplaced(*landmarksOf[second->id()]), -1);

  // Spherical Mapping: the prepared livers are offered, their landmarks picked.
  window.selectModule("Spherical Mapping");
  QCoreApplication::processEvents();
  ASSERT_TRUE(selectText(shown<QComboBox>(&window, "sourceModelCombo"), QString::fromStdString(first->name())));
  ASSERT_TRUE(selectText(shown<QComboBox>(&window, "targetModelCombo"), QString::fromStdString(second->name())));
  EXPECT_EQ(shown<QComboBox>(&window, "sourceLandmarksCombo")->currentText().toStdString(),
            landmarksOf[first->id()]->name());
  EXPECT_EQ(shown<QComboBox>(&window, "targetLandmarksCombo")->currentText().toStdString(),
            landmarksOf[second->id()]->name());
  auto* histogram = shown<QWidget>(&window, "histogramWidget");
  ASSERT_TRUE(histogram);
  const QImage emptyHistogram = histogram->grab().toImage();
  shown<QPushButton>(&window, "runButton")->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  int spheres = 0, registered = 0;
  for (auto* m : scene->nodesOfType<ModelNode>()) {
    spheres += m->hasAttribute("mapping.sphereOf");
    registered += m->hasAttribute("mapping.registeredOnto");
  }
  ASSERT_EQ(spheres, 2) << window.statusBar()->currentMessage().toStdString();
  EXPECT_EQ(registered, 1);
  const QImage drawn = histogram->grab().toImage();
  int changed = 0;
  for (int y = 0; y < std::min(drawn.height(), emptyHistogram.height()); ++y)
    for (int x = 0; x < std::min(drawn.width(), emptyHistogram.width()); ++x)
      changed += drawn.pixel(x, y) != emptyHistogram.pixel(x, y);
  EXPECT_GT(changed, 200) << "the angle-distortion histogram is drawn";
  auto* mapReport = shown<QTableWidget>(&window, "reportTable");
  bool flippedRow = false;
  for (int r = 0; r < mapReport->rowCount(); ++r)
    if (mapReport->item(r, 0)->text().startsWith("flipped triangles")) {
      flippedRow = true;
      EXPECT_EQ(mapReport->item(r, 1)->text(), "0 / 0");
    }
  EXPECT_TRUE(flippedRow);
  // Each 3D view is framed on its sphere, not on the seeds and livers (mm)
  // that the other views show too.
  for (ThreeDView* v : window.views()->threeDViews()) {
    v->renderNow();
    double focal[3];
    v->renderer()->GetActiveCamera()->GetFocalPoint(focal);
    EXPECT_LT(std::hypot(focal[0], focal[1], focal[2]), 0.5) << v->viewName() << ": looks at the unit sphere";
    EXPECT_LT(v->renderer()->GetActiveCamera()->GetDistance(), 20.0) << v->viewName();
  }
  std::cout << "[ new user ] notes: " << shown<QLabel>(&window, "notesLabel")->text().toStdString() << "\n";
  if (!qEnvironmentVariableIsEmpty("HEPATICA_SCREENSHOT_DIR")) { // for looking at the result, not a check
    QCoreApplication::processEvents();
    window.grab().save(qEnvironmentVariable("HEPATICA_SCREENSHOT_DIR") + "/new-user-mapping.png");
  }
}
