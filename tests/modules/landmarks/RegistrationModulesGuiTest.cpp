// The Landmarks and Spherical Mapping modules driven through the main
// window with the real plugins (runs under xvfb-run): two demo livers,
// landmarks proposed on one and placed by clicks on the other, mapping run
// through the task runner.
#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <iostream>

#include "DemoLivers.h"
#include "landmarks/SurfaceLandmarks.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

using namespace hepatica;

namespace {

QString moduleDir() { return QString(HEPATICA_BINARY_DIR) + "/lib/hepatica/modules"; }

// The widget of the shown module panel (several panels use the same names).
template <class T>
T* shown(QWidget* window, const char* name) {
  for (T* w : window->findChildren<T*>(name))
    if (w->isVisible()) return w;
  return nullptr;
}

bool selectText(QComboBox* combo, const QString& text) {
  const int i = combo ? combo->findText(text) : -1;
  if (i >= 0) combo->setCurrentIndex(i);
  return i >= 0;
}

bool selectData(QComboBox* combo, const QString& data) {
  const int i = combo ? combo->findData(data) : -1;
  if (i >= 0) combo->setCurrentIndex(i);
  return i >= 0;
}

ModelNode* addLiver(Scene* scene, const std::string& name, vtkPolyData* poly) {
  auto* m = scene->addNew<ModelNode>(name);
  m->setPolyData(poly);
  m->ensureDisplayNode();
  return m;
}

} // namespace

TEST(RegistrationModulesGui, PlaceLandmarksOnTwoLiversAndMapThemThroughTheMainWindow) {
  MainWindow window;
  window.setNonInteractive(true);
  window.loadModules({moduleDir()});
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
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
