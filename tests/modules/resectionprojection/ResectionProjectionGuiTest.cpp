// The Resection Projection module through the main window with the real
// plugin (xvfb-run): a liver and its rotated copy with landmarks and curves;
// Run on the task runner -> projected curves on the source (mean < 1 mm),
// the table filled, the chart drawn; a cancelled run leaves the scene as it was;
// 'Anchor on the umbilical notch' puts the named curve's end on the source's notch.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "ProjectionScene.h"
#include "TestData.h"
#include "app/MainWindowTestUtils.h"
#include "resection/projection/CurveProjection.h"
#include "resection/projection/NotchAnchoredCurve.h"
#include "scene/VectorMath.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "shell/MainWindow.h"
#include "shell/TaskRunner.h"

using namespace hepatica;

namespace {

/// The main window with only this module's plugin, shown and exposed.
bool showWithPlugin(MainWindow& window) {
  static const QString plugins = test::pluginFolder("resectionprojection-plugin", {"resectionprojection"});
  return test::showWithModules(window, plugins);
}

template <class T>
T* inPanel(MainWindow& window, const char* name) {
  QWidget* panel = window.modulePanel("Resection Projection");
  return panel ? panel->findChild<T*>(name) : nullptr;
}

using test::selectText;

void check(QListWidget* list, const std::vector<MarkupsNode*>& nodes) {
  for (int i = 0; i < list->count(); ++i)
    for (auto* n : nodes)
      if (list->item(i)->data(Qt::UserRole).toString().toStdString() == n->id()) list->item(i)->setCheckState(Qt::Checked);
}

std::vector<Vec3> pointsOf(const MarkupsNode& n) {
  std::vector<Vec3> out;
  for (const auto& p : n.points()) out.push_back(p.position);
  return out;
}

} // namespace

TEST(ResectionProjectionGui, ProjectsCurvesFillsTheTableDrawsTheChartAndCancelChangesNothing) {
  MainWindow window;
  ASSERT_TRUE(showWithPlugin(window));
  Scene* scene = window.scene();
  const test::ProjectionScene s = test::buildProjectionScene(scene, 20); // 4002 vertices
  window.selectModule("Resection Projection");
  QCoreApplication::processEvents();
  ASSERT_TRUE(window.modulePanel("Resection Projection"));
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "sourceModelCombo"), "Source liver"));
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "targetModelCombo"), "Target liver"));
  // The landmark lists of each liver are picked by their LandmarksOf reference.
  EXPECT_EQ(inPanel<QComboBox>(window, "sourceLandmarksCombo")->currentText(), "Source liver landmarks");
  EXPECT_EQ(inPanel<QComboBox>(window, "targetLandmarksCombo")->currentText(), "Target liver landmarks");
  auto* targetCurves = inPanel<QListWidget>(window, "targetCurvesList");
  auto* sourceCurves = inPanel<QListWidget>(window, "sourceCurvesList");
  ASSERT_TRUE(targetCurves && sourceCurves);
  EXPECT_EQ(targetCurves->count(), 4); // every curve is offered, with the liver it lies on
  EXPECT_EQ(targetCurves->item(0)->text(), "LHV (on Target liver)");
  EXPECT_EQ(targetCurves->item(2)->text(), "LHV (on Source liver)");
  check(targetCurves, s.targetCurves);
  check(sourceCurves, s.sourceCurves);
  inPanel<QLineEdit>(window, "subsetsEdit")->setText("all; 1,2,3,5");
  auto* refine = inPanel<QCheckBox>(window, "refineByShapeCheck");
  ASSERT_TRUE(refine);
  EXPECT_FALSE(refine->isChecked()); // seconds per alignment: opt-in
  EXPECT_FALSE(refine->toolTip().isEmpty());

  // Cancel right after Run: the scene stays as it was.
  const size_t nodes = scene->nodeCount(), steps = scene->undoStack().size();
  auto* run = inPanel<QPushButton>(window, "runButton");
  run->click();
  ASSERT_TRUE(window.tasks()->busy());
  inPanel<QPushButton>(window, "cancelButton")->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  EXPECT_EQ(scene->nodeCount(), nodes);
  EXPECT_EQ(scene->undoStack().size(), steps);
  EXPECT_EQ(inPanel<QTableWidget>(window, "distanceTable")->rowCount(), 0);
  EXPECT_TRUE(run->isEnabled());

  // A full run.
  run->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  std::vector<MarkupsNode*> projected;
  for (auto* n : scene->nodesOfType<MarkupsNode>())
    if (n->hasAttribute("projection.subset")) projected.push_back(n);
  ASSERT_EQ(projected.size(), 4u) << inPanel<QLabel>(window, "notesLabel")->text().toStdString();
  for (auto* n : projected) {
    const MarkupsNode* own = n->name() == "LHV" ? s.sourceCurves[0] : s.sourceCurves[1];
    const double mean = curveDistance(pointsOf(*n), pointsOf(*own)).mean;
    EXPECT_LT(mean, 1.0) << n->name() << " " << n->attribute("projection.subset");
  }
  auto* table = inPanel<QTableWidget>(window, "distanceTable");
  ASSERT_EQ(table->rowCount(), 6); // (LHV, RHV, Average) x 2 subsets
  EXPECT_EQ(table->item(2, 1)->text(), "Average");
  EXPECT_EQ(table->item(5, 0)->text(), "1,2,3,5");
  EXPECT_LT(table->item(2, 4)->text().toDouble(), 1.0);
  auto* chart = inPanel<QLabel>(window, "chartLabel");
  ASSERT_FALSE(chart->pixmap().isNull());
  const QImage image = chart->pixmap().toImage();
  EXPECT_GT(image.width(), 100);
  // Non-empty: more than background and axis colours.
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3) colours.insert(image.pixel(x, y));
  EXPECT_GT(colours.size(), 5u);
  EXPECT_TRUE(inPanel<QPushButton>(window, "saveChartButton")->isEnabled());
  // The projected curves are outputs, not offered as inputs again.
  EXPECT_EQ(targetCurves->count(), 4);
  if (!qEnvironmentVariableIsEmpty("HEPATICA_SCREENSHOT_DIR")) // for looking at the panel, not a check
    window.grab().save(qEnvironmentVariable("HEPATICA_SCREENSHOT_DIR") + "/resection-projection.png");
}

TEST(ResectionProjectionGui, ALiverWithoutLandmarksIsRefusedWithWhatToDo) {
  MainWindow window;
  ASSERT_TRUE(showWithPlugin(window));
  Scene* scene = window.scene();
  const test::ProjectionScene s = test::buildProjectionScene(scene, 8);
  s.targetLandmarks->clearPoints();
  window.selectModule("Resection Projection");
  QCoreApplication::processEvents();
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "sourceModelCombo"), "Source liver"));
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "targetModelCombo"), "Target liver"));
  check(inPanel<QListWidget>(window, "targetCurvesList"), s.targetCurves);
  const size_t nodes = scene->nodeCount();
  inPanel<QPushButton>(window, "runButton")->click();
  QCoreApplication::processEvents();
  EXPECT_FALSE(window.tasks()->busy());
  EXPECT_EQ(scene->nodeCount(), nodes);
  EXPECT_TRUE(inPanel<QLabel>(window, "notesLabel")->text().contains("Landmarks module")) 
      << inPanel<QLabel>(window, "notesLabel")->text().toStdString();
}

TEST(ResectionProjectionGui, ProjectsTheTargetsSegmentsOntoTheSourceLabel) {
  MainWindow window;
  ASSERT_TRUE(showWithPlugin(window));
  Scene* scene = window.scene();
  const test::ProjectionScene s = test::buildProjectionScene(scene, 12);
  const test::SegmentInputs inputs = test::addSegmentInputs(scene, s);
  window.selectModule("Resection Projection");
  QCoreApplication::processEvents();
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "sourceModelCombo"), "Source liver"));
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "targetModelCombo"), "Target liver"));
  inPanel<QCheckBox>(window, "projectSegmentsCheck")->setChecked(true);
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "targetSegmentsCombo"), "Target segments"));
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "sourceLabelCombo"), "Source liver label"));
  check(inPanel<QListWidget>(window, "targetCurvesList"), s.targetCurves);
  inPanel<QPushButton>(window, "runButton")->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  SegmentationNode* projected = nullptr;
  for (auto* n : scene->nodesOfType<SegmentationNode>())
    if (n->hasAttribute("projection.onto")) projected = n;
  ASSERT_TRUE(projected) << inPanel<QLabel>(window, "notesLabel")->text().toStdString();
  EXPECT_EQ(projected->attribute("projection.onto"), "Source liver");
  auto* table = inPanel<QTableWidget>(window, "segmentTable");
  ASSERT_TRUE(table && table->isVisible());
  ASSERT_EQ(table->rowCount(), 2);
  EXPECT_EQ(table->item(0, 0)->text(), "left");
  EXPECT_NEAR(table->item(0, 1)->text().toDouble(), inputs.expectedLeftML, 0.03 * inputs.expectedLeftML);
}

TEST(ResectionProjectionGui, CurveListsFollowAddRemoveAndRenameButNotPointMoves) {
  MainWindow window;
  ASSERT_TRUE(showWithPlugin(window));
  Scene* scene = window.scene();
  const test::ProjectionScene s = test::buildProjectionScene(scene, 10);
  window.selectModule("Resection Projection");
  QCoreApplication::processEvents();
  auto* targetCurves = inPanel<QListWidget>(window, "targetCurvesList");
  ASSERT_TRUE(targetCurves && targetCurves->count() == 4);
  // A mark only the item made by the last refill carries (item addresses may be reused).
  constexpr int kMark = Qt::UserRole + 7;
  targetCurves->item(0)->setData(kMark, "before");
  MarkupsNode* curve = s.targetCurves.front();
  // A drag moves points many times: the lists stay as they are (same items).
  for (int i = 0; i < 5; ++i) {
    Vec3 p = curve->point(0).position;
    p[0] += 0.1;
    curve->setPointPosition(0, p);
  }
  EXPECT_EQ(targetCurves->item(0)->data(kMark).toString(), "before") << "no refill while points move";
  curve->setName("Renamed LHV");
  EXPECT_FALSE(targetCurves->item(0)->data(kMark).isValid()) << "a rename refills";
  EXPECT_TRUE(targetCurves->item(0)->text().startsWith("Renamed LHV"));
  auto added = vtkSmartPointer<MarkupsNode>::New();
  added->setName("Another curve");
  added->setType(MarkupsNode::Type::OpenCurve);
  added->addPoint({0, 0, 0});
  scene->addNode(added);
  EXPECT_EQ(targetCurves->count(), 5);
  added->setType(MarkupsNode::Type::PointList); // no longer a curve
  EXPECT_EQ(targetCurves->count(), 4);
  scene->removeNode(s.targetCurves.back());
  EXPECT_EQ(targetCurves->count(), 3);
}

TEST(ResectionProjectionGui, AnchorOnTheNotchPutsTheNamedCurvesEndOnTheSourcesProposedNotch) {
  MainWindow window;
  ASSERT_TRUE(showWithPlugin(window));
  Scene* scene = window.scene();
  const test::ProjectionScene s = test::buildProjectionScene(scene);
  window.selectModule("Resection Projection");
  QCoreApplication::processEvents();
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "sourceModelCombo"), "Source liver"));
  ASSERT_TRUE(selectText(inPanel<QComboBox>(window, "targetModelCombo"), "Target liver"));
  check(inPanel<QListWidget>(window, "targetCurvesList"), s.targetCurves);
  auto* anchor = inPanel<QCheckBox>(window, "anchorNotchCheck");
  auto* names = inPanel<QLineEdit>(window, "anchorCurvesEdit");
  ASSERT_TRUE(anchor && names && inPanel<QCheckBox>(window, "anchorSuperiorCheck"));
  EXPECT_FALSE(anchor->isChecked()); // opt-in
  anchor->setChecked(true);
  names->setText("LHV");
  inPanel<QPushButton>(window, "runButton")->click();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  const Vec3 notch = proposedLigamentEnds(s.sourceMesh).notch;
  MarkupsNode* lhv = nullptr;
  for (auto* n : scene->nodesOfType<MarkupsNode>())
    if (n->hasAttribute("projection.subset") && n->name() == "LHV") lhv = n;
  ASSERT_TRUE(lhv) << inPanel<QLabel>(window, "notesLabel")->text().toStdString();
  const std::vector<Vec3> pts = pointsOf(*lhv);
  EXPECT_LT(std::min(distance(pts.front(), notch), distance(pts.back(), notch)), 1e-6);
}
