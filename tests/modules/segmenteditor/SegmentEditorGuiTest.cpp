// The Segment Editor in the main window: the demo case, a brush stroke sent
// as mouse events to the axial view, Ctrl+Z (runs under xvfb-run).
#include <algorithm>
#include <cstdlib>
#include <numeric>

#include <QApplication>
#include <QComboBox>
#include <QTest>
#include <QToolButton>
#include <gtest/gtest.h>

#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"
#include "views/SliceCursor.h"
#include "views/SliceView.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

using namespace hepatica;

namespace {

void sendMouse(QWidget* w, QEvent::Type type, const QPointF& pos, Qt::MouseButton button, Qt::MouseButtons buttons) {
  QMouseEvent ev(type, pos, w->mapToGlobal(pos), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &ev);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

} // namespace

TEST(SegmentEditorGui, StrokeOnTheAxialViewChangesVoxelsAndCtrlZRestoresThem) {
  MainWindow window;
  window.setNonInteractive(true);
  window.loadModules({QString(HEPATICA_BINARY_DIR) + "/lib/hepatica/modules"});
  window.resize(1400, 900);
  window.show();
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window)); // shortcuts need the active window
  bool loaded = false;
  window.openDemoCase([&] { loaded = true; });
  window.tasks()->waitForFinished();
  QApplication::processEvents();
  ASSERT_TRUE(loaded);
  window.selectModule("Segment Editor");
  ASSERT_EQ(window.currentModuleName(), "Segment Editor");

  // The demo's ground-truth liver is the segmentation to edit.
  Scene* scene = window.scene();
  SegmentationNode* liver = nullptr;
  for (auto* s : scene->nodesOfType<SegmentationNode>())
    if (s->segmentByName("Liver")) liver = s;
  ASSERT_NE(liver, nullptr);
  auto* combo = window.findChild<QComboBox*>("segmentationCombo");
  ASSERT_NE(combo, nullptr);
  combo->setCurrentIndex(combo->findData(QString::fromStdString(liver->id())));
  auto* segment = window.findChild<QComboBox*>("segmentCombo");
  segment->setCurrentIndex(segment->findText("Liver"));
  const std::string id = liver->segmentByName("Liver")->id;
  const size_t before = liver->voxelCount(id);
  ASSERT_GT(before, 0u);

  // Move the slices to the first seed (inside the liver) and erase across it.
  auto* seeds = scene->nodesOfType<MarkupsNode>().front();
  const Vec3 seed = seeds->point(0).position;
  window.views()->cursor()->setPosition(seed);
  SliceView* axial = window.views()->sliceView("axial");
  ASSERT_NE(axial, nullptr);
  QApplication::processEvents();
  axial->renderNow();
  auto* erase = window.findChild<QToolButton*>("eraseTool");
  ASSERT_NE(erase, nullptr);
  ASSERT_TRUE(erase->isEnabled());
  erase->click();
  const QPointF start = axial->lpsToWidget(seed);
  sendMouse(axial, QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
  for (int s = 1; s <= 20; ++s) {
    sendMouse(axial, QEvent::MouseMove, start + QPointF(1.5 * s, 0.5 * s), Qt::NoButton, Qt::LeftButton);
    QApplication::processEvents(); // lets the views render between dabs, as a user's drag would
  }
  sendMouse(axial, QEvent::MouseButtonRelease, start + QPointF(30, 10), Qt::LeftButton, Qt::NoButton);
  if (const char* dir = std::getenv("HEPATICA_SAVE_IMAGES")) {
    sendMouse(axial, QEvent::MouseMove, start + QPointF(60, 10), Qt::NoButton, Qt::NoButton); // brush outline
    QApplication::processEvents();
    window.grab().save(QString("%1/segmenteditor_window.png").arg(dir));
  }
  const size_t after = liver->voxelCount(id);
  EXPECT_LT(after, before);
  // A 2D brush: only the seed's slice changed.
  std::array<int, 3> ijk{};
  const Vec3 idx = liver->geometry().physicalToIndex(seed);
  for (int a = 0; a < 3; ++a) ijk[a] = int(std::lround(idx[a]));
  const Segment* s = liver->segmentByName("Liver");
  EXPECT_EQ(*static_cast<unsigned char*>(liver->layer(s->layer)->GetScalarPointer(ijk[0], ijk[1], ijk[2])), 0);

  auto* interactor = window.findChild<QObject*>("sliceEditInteractor");
  ASSERT_NE(interactor, nullptr);
  const QList<double> times = interactor->property("dabTimesMs").value<QList<double>>();
  const std::vector<double> dabs(times.begin(), times.end());
  EXPECT_EQ(dabs.size(), 21u); // press + 20 moves
  std::printf("demo %s: %zu dabs, median %.2f ms per dab (edit + overlay update, no render), erased %zu voxels\n",
              "384x384x120", dabs.size(), median(dabs), before - after);

  // Ctrl+Z through the main window's Edit menu shortcut restores the voxels.
  QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(liver->voxelCount(id), before);
  QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_EQ(liver->voxelCount(id), after);

  // Leaving the module gives the mouse back to the views.
  window.selectModule("Data");
  ASSERT_EQ(window.currentModuleName(), "Data");
  sendMouse(axial, QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
  sendMouse(axial, QEvent::MouseMove, start + QPointF(30, 0), Qt::NoButton, Qt::LeftButton);
  sendMouse(axial, QEvent::MouseButtonRelease, start + QPointF(30, 0), Qt::LeftButton, Qt::NoButton);
  EXPECT_EQ(liver->voxelCount(id), after);
  window.views()->threeDView()->waitForSegmentSurfaces();
}
