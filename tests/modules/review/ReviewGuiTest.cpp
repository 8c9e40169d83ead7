// The Review module in the main window on the demo phantom: its ground
// truth against a perturbed copy (runs under xvfb-run).
#include <cstdlib>

#include <QApplication>
#include <QComboBox>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <gtest/gtest.h>

#include "editing/SegmentEditing.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"
#include "views/SliceCursor.h"
#include "views/ViewLayout.h"

using namespace hepatica;

namespace {
void select(QComboBox* combo, const std::string& data) {
  const int i = combo->findData(QString::fromStdString(data));
  ASSERT_GE(i, 0) << data;
  combo->setCurrentIndex(i);
}
} // namespace

TEST(ReviewGui, DemoGroundTruthAgainstAPerturbedCopyShowsMetrics) {
  MainWindow window;
  window.setNonInteractive(true);
  window.loadModules({QString(HEPATICA_BINARY_DIR) + "/lib/hepatica/modules"});
  window.resize(1400, 900);
  window.show();
  bool loaded = false;
  window.openDemoCase([&] { loaded = true; });
  window.tasks()->waitForFinished();
  QApplication::processEvents();
  ASSERT_TRUE(loaded);
  Scene* scene = window.scene();
  SegmentationNode* truth = nullptr;
  for (auto* s : scene->nodesOfType<SegmentationNode>())
    if (s->segmentByName("Liver")) truth = s;
  ASSERT_NE(truth, nullptr);

  // The perturbed copy: a ball around the first seed erased, one grown at the second.
  auto copy = vtkSmartPointer<SegmentationNode>::New();
  copy->copyFrom(*truth);
  copy->setName("Perturbed");
  scene->addNode(copy);
  copy->ensureDisplayNode();
  const std::string id = copy->segmentByName("Liver")->id;
  const auto* seeds = scene->nodesOfType<MarkupsNode>().front();
  paintBrush(*copy, id, seeds->point(0).position, 12, BrushShape::Sphere, {0, 0, 1}, EditAction::Erase);
  paintBrush(*copy, id, seeds->point(1).position, 30, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);

  window.selectModule("Review");
  ASSERT_EQ(window.currentModuleName(), "Review");
  select(window.findChild<QComboBox*>("reviewSegmentation"), copy->id());
  select(window.findChild<QComboBox*>("reviewSegment"), id);
  select(window.findChild<QComboBox*>("reviewReference"), truth->id());
  select(window.findChild<QComboBox*>("reviewReferenceLabel"), truth->segmentByName("Liver")->id);
  window.findChild<QPushButton*>("reviewCompute")->click();
  window.tasks()->waitForFinished();
  QApplication::processEvents();

  auto* table = window.findChild<QTableWidget*>("reviewMetrics");
  ASSERT_NE(table, nullptr);
  bool ok = false;
  const double voe = table->item(0, 0)->text().toDouble(&ok);
  ASSERT_TRUE(ok) << table->item(0, 0)->text().toStdString();
  EXPECT_GT(voe, 0.5);
  EXPECT_GT(table->item(4, 0)->text().toDouble(), 5); // MSD: the erased ball is 12 mm deep
  const double total = table->item(5, 2)->text().toDouble(&ok);
  ASSERT_TRUE(ok);
  EXPECT_GT(total, 0);
  EXPECT_LT(total, 100);
  std::printf("demo liver vs perturbed copy: VOE %s %%, RVD %s %%, ASD %s mm, RMSD %s mm, MSD %s mm, score %s\n",
              qPrintable(table->item(0, 0)->text()), qPrintable(table->item(1, 0)->text()),
              qPrintable(table->item(2, 0)->text()), qPrintable(table->item(3, 0)->text()),
              qPrintable(table->item(4, 0)->text()), qPrintable(table->item(5, 2)->text()));

  // The distance map is in the scene; the jump moves the cursor to its worst point.
  bool model = false;
  for (auto* m : scene->nodesOfType<ModelNode>()) model |= m->modelDisplay() && m->modelDisplay()->scalarBarVisible();
  EXPECT_TRUE(model);
  auto* jump = window.findChild<QPushButton*>("reviewJump");
  ASSERT_TRUE(jump->isEnabled());
  jump->click();
  ASSERT_TRUE(window.views()->cursor()->isSet());
  const Vec3 c = window.views()->cursor()->position();
  // The largest error is where the copy was grown or eroded: near a seed.
  double nearest = 1e9;
  for (int s = 0; s < 2; ++s) {
    const Vec3 p = seeds->point(s).position;
    nearest = std::min(nearest, std::sqrt((c[0] - p[0]) * (c[0] - p[0]) + (c[1] - p[1]) * (c[1] - p[1]) +
                                          (c[2] - p[2]) * (c[2] - p[2])));
  }
  EXPECT_LT(nearest, 40);
  if (const char* dir = std::getenv("HEPATICA_SAVE_IMAGES")) {
    QApplication::processEvents();
    window.grab().save(QString("%1/review_window.png").arg(dir));
  }
  window.findChild<QPushButton*>("reviewClear")->click();
  EXPECT_TRUE(truth->displayNode()->visible());
}
