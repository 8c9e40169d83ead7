// The path a new user takes, through the main window and the real plugins
// (runs under xvfb-run): demo case, Seeds module, two clicks in the axial
// view, Liver Segmentation, Run; then a cancelled re-run.
#include <chrono>
#include <iostream>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QCursor>
#include <QImage>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <gtest/gtest.h>
#include <vtkPolyData.h>

#include "LiverSegmentationLogic.h"
#include "SeedsLogic.h"
#include "evaluation/SegmentationMetrics.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"
#include "views/SliceView.h"
#include "views/ViewLayout.h"

using namespace hepatica;

namespace {
QString moduleDir() { return QString(HEPATICA_BINARY_DIR) + "/lib/hepatica/modules"; }

// Looks in the current module's panel first: other modules' panels use the
// same object names ("runButton", "placeButton").
template <class T> T* child(MainWindow& w, const char* name) {
  QWidget* panel = w.modulePanel(w.currentModuleName());
  T* c = panel ? panel->findChild<T*>(QString::fromLatin1(name)) : nullptr;
  if (!c) c = w.findChild<T*>(QString::fromLatin1(name));
  if (!c) ADD_FAILURE() << "no widget " << name;
  return c;
}

Node* result(Scene* scene, const char* kind) {
  for (Node* n : scene->nodes())
    if (n->attribute(LiverSegmentationLogic::kResultAttribute) == kind) return n;
  return nullptr;
}

void click(SliceView* view, const Vec3& lps) {
  view->jumpTo(lps);
  QCoreApplication::processEvents();
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, view->lpsToWidget(lps).toPoint());
  QCoreApplication::processEvents();
}
} // namespace

TEST(LiverSegmentationGui, ClickTwoSeedsRunAndGetTheLiverAndItsSurface) {
  MainWindow window;
  window.setNonInteractive(true);
  window.loadModules({moduleDir()});
  for (const char* name : {"Seeds", "Liver Segmentation"})
    ASSERT_NE(window.registry().find(QString::fromLatin1(name)), nullptr) << window.registry().errors().join('\n').toStdString();
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.openDemoCase();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  Scene* scene = window.scene();
  ASSERT_EQ(scene->nodesOfType<VolumeNode>().size(), 1u);
  SegmentationNode* truth = scene->nodesOfType<SegmentationNode>().front();
  // Where to click: the demo's own seeds lie well inside the liver.
  const MarkupsNode* demoSeeds = scene->nodesOfType<MarkupsNode>().front();
  ASSERT_EQ(demoSeeds->pointCount(), 2);
  scene->setLayout("singleSlice");
  QCoreApplication::processEvents();

  // Seeds module: a new list, place mode, two clicks on two slices.
  window.selectModule("Seeds");
  ASSERT_EQ(window.currentModuleName(), "Seeds");
  child<QPushButton>(window, "newSeedList")->click();
  auto* place = child<QPushButton>(window, "placeSeedsButton");
  place->click();
  ASSERT_TRUE(place->isChecked());
  SliceView* axial = window.views()->sliceView("axial");
  ASSERT_TRUE(axial && axial->isVisible());
  for (int i = 0; i < 2; ++i) click(axial, demoSeeds->point(i).position);
  std::vector<MarkupsNode*> lists = SeedsLogic(scene).seedLists();
  MarkupsNode* seeds = nullptr;
  for (MarkupsNode* m : lists)
    if (m != demoSeeds) seeds = m;
  ASSERT_NE(seeds, nullptr);
  ASSERT_EQ(seeds->pointCount(), 2);
  const double mmPerPx = axial->widgetToLPS({1, 0})[0] - axial->widgetToLPS({0, 0})[0];
  for (int i = 0; i < 2; ++i)
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(seeds->point(i).position[a], demoSeeds->point(i).position[a], std::abs(mmPerPx) + 1e-6);
  EXPECT_EQ(child<QTableWidget>(window, "seedTable")->rowCount(), 2);
  EXPECT_EQ(child<QTableWidget>(window, "seedTable")->item(0, 5)->text(), "ok");

  // Dragging a seed in place mode moves it (one undo step) and adds none.
  const Vec3 before = seeds->point(1).position;
  const QPoint at = axial->lpsToWidget(before).toPoint();
  QTest::mousePress(axial, Qt::LeftButton, Qt::NoModifier, at);
  QTest::mouseMove(axial, at + QPoint(3, 2));
  QTest::mouseMove(axial, at + QPoint(6, 4));
  QTest::mouseRelease(axial, Qt::LeftButton, Qt::NoModifier, at + QPoint(6, 4));
  QCoreApplication::processEvents();
  ASSERT_EQ(seeds->pointCount(), 2);
  EXPECT_NEAR(seeds->point(1).position[0], axial->widgetToLPS(at + QPoint(6, 4))[0], 1e-6);
  EXPECT_EQ(scene->undoStack().undoLabel(), "Move point");
  scene->undoStack().undo();
  EXPECT_EQ(seeds->point(1).position, before);

  // Delete over a seed in the view removes it (a third seed, then gone).
  const QPoint spare = axial->lpsToWidget(seeds->point(1).position).toPoint() + QPoint(12, 0);
  QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, spare);
  ASSERT_EQ(seeds->pointCount(), 3);
  QCursor::setPos(axial->mapToGlobal(spare));
  QCoreApplication::processEvents();
  if (axial->mapFromGlobal(QCursor::pos()) == spare) { // the X server moved the pointer
    QTest::keyClick(axial, Qt::Key_Delete);
    EXPECT_EQ(seeds->pointCount(), 2);
  } else {
    std::cout << "pointer could not be moved: Delete-key step skipped\n";
    seeds->removePoint(2);
  }
  EXPECT_EQ(seeds->point(1).position, before);

  // Liver Segmentation: the new list is chosen; Run.
  window.selectModule("Liver Segmentation");
  QCoreApplication::processEvents();
  ASSERT_EQ(window.currentModuleName(), "Liver Segmentation");
  EXPECT_FALSE(place->isChecked()); // leaving Seeds ends place mode
  EXPECT_EQ(child<QComboBox>(window, "seedsCombo")->currentText().toStdString(), seeds->name());
  EXPECT_EQ(child<QComboBox>(window, "presetCombo")->currentText(), "best");
  child<QCheckBox>(window, "keepMapsCheck")->setChecked(true);
  auto* overlay = child<QComboBox>(window, "overlayCombo");
  EXPECT_EQ(overlay->currentData().toString(), LiverSegmentationLogic::kMRL);
  const auto t0 = std::chrono::steady_clock::now();
  child<QPushButton>(window, "runButton")->click();
  ASSERT_TRUE(window.tasks()->busy());
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  auto* seg = SegmentationNode::SafeDownCast(result(scene, LiverSegmentationLogic::kSegmentation));
  auto* surface = ModelNode::SafeDownCast(result(scene, LiverSegmentationLogic::kSurface));
  ASSERT_NE(seg, nullptr) << child<QLabel>(window, "stageLabel")->text().toStdString();
  ASSERT_NE(surface, nullptr);
  ASSERT_EQ(seg->segments().size(), 1u);
  EXPECT_EQ(seg->segments()[0].name, "Liver");
  EXPECT_EQ(seg->attribute("LiverSegmentation.Seeds"), seeds->id());
  EXPECT_GT(seg->voxelCount(seg->segments()[0].id), 100000u);
  const double voe = evaluateSegmentation(*seg, seg->segments()[0].id, *truth, truth->segments()[0].id).voe;
  EXPECT_LT(voe, 20.0);
  EXPECT_GT(surface->polyData()->GetNumberOfPoints(), 1000);
  auto* timings = child<QTableWidget>(window, "timingTable");
  EXPECT_GE(timings->rowCount(), 6); // the stages and the total
  for (int row = 0; row < timings->rowCount(); ++row)
    std::cout << "  " << timings->item(row, 0)->text().toStdString() << ": " << timings->item(row, 1)->text().toStdString()
              << " s\n";
  std::cout << "demo phantom in the GUI: Run -> result " << seconds << " s (panel: "
            << child<QLabel>(window, "resultSummary")->text().toStdString() << "), VOE " << voe << " %\n";
  RecordProperty("RunToResultSeconds", std::to_string(seconds));

  // The chosen map is drawn over the CT; "None" takes it away.
  auto* mrl = VolumeNode::SafeDownCast(result(scene, LiverSegmentationLogic::kMRL));
  ASSERT_NE(mrl, nullptr);
  EXPECT_TRUE(mrl->displayNode()->visible());
  for (const char* kind : {LiverSegmentationLogic::kProbability, LiverSegmentationLogic::kAnisotropy,
                           LiverSegmentationLogic::kGraphCut})
    EXPECT_FALSE(DisplayableNode::SafeDownCast(result(scene, kind))->displayNode()->visible()) << kind;
  // (The ground truth, added before the map, would cover it: hidden here.)
  truth->displayNode()->setVisible(false);
  axial->jumpTo(seeds->point(0).position);
  axial->renderNow();
  const QImage withMap = axial->grabFramebuffer();
  overlay->setCurrentIndex(overlay->findData(QString()));
  EXPECT_FALSE(mrl->displayNode()->visible());
  axial->renderNow();
  const QImage without = axial->grabFramebuffer();
  if (!qEnvironmentVariableIsEmpty("HEPATICA_SAVE_IMAGES")) {
    withMap.save(qEnvironmentVariable("HEPATICA_SAVE_IMAGES") + "/liverseg-mrl.png");
    without.save(qEnvironmentVariable("HEPATICA_SAVE_IMAGES") + "/liverseg-none.png");
  }
  // Beside the seed (its glyph is drawn the same either way), in the liver.
  const QPoint in = (axial->lpsToWidget(seeds->point(0).position).toPoint() + QPoint(-20, 0)) *
                    withMap.devicePixelRatio();
  double mrlAtSeed = -1;
  mrl->valueAt(seeds->point(0).position, mrlAtSeed);
  EXPECT_NE(withMap.pixel(in), without.pixel(in)) << "the MRL overlay changes nothing in the liver; MRL there "
                                                  << mrlAtSeed;

  // Cancel right after Run: the scene stays as it was.
  const size_t nodes = scene->nodeCount(), steps = scene->undoStack().size();
  const size_t voxels = seg->voxelCount(seg->segments()[0].id);
  child<QPushButton>(window, "runButton")->click();
  ASSERT_TRUE(window.tasks()->busy());
  child<QPushButton>(window, "cancelButton")->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  EXPECT_EQ(scene->nodeCount(), nodes);
  EXPECT_EQ(scene->undoStack().size(), steps);
  EXPECT_EQ(seg->voxelCount(seg->segments()[0].id), voxels);
  EXPECT_TRUE(child<QLabel>(window, "stageLabel")->text().startsWith("Cancelled"));
  EXPECT_TRUE(child<QPushButton>(window, "runButton")->isEnabled());
}
