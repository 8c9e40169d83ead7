#include <QAction>
#include <QColor>
#include <QImage>
#include <QMenuBar>
#include <QProcess>
#include <QTest>
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkDataArray.h>

#include <fstream>

#include "TestData.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "shell/MainWindow.h"
#include "shell/Module.h"
#include "shell/TaskRunner.h"
#include "views/SliceView.h"
#include "views/ViewLayout.h"
#include <QPushButton>

using namespace hepatica;

namespace {
QString moduleDir() { return QString(HEPATICA_BINARY_DIR) + "/lib/hepatica/modules"; }

std::string writeSmallVolume(const std::filesystem::path& dir) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(20, 16, 8);
  image->AllocateScalars(VTK_SHORT, 1);
  image->GetPointData()->GetScalars()->Fill(-1000);
  image->SetScalarComponentFromDouble(10, 8, 4, 0, 300);
  auto volume = vtkSmartPointer<VolumeNode>::New();
  ImageGeometry g;
  g.spacing = {0.7, 0.7, 2.5};
  g.origin = {-7, -5, 10};
  volume->setImageData(image, g);
  std::string path = (dir / "small.nrrd").string();
  io::writeVolume(*volume, path);
  return path;
}

QAction* findAction(QWidget* window, const QString& prefix) {
  for (QAction* a : window->findChildren<QAction*>())
    if (a->text().remove('&').startsWith(prefix)) return a;
  return nullptr;
}
} // namespace

TEST(MainWindow, LoadsTheFoundationModulesAsPlugins) {
  MainWindow window;
  window.setNonInteractive(true);
  window.loadModules({moduleDir()});
  for (const QString& err : window.registry().errors()) ADD_FAILURE() << err.toStdString();
  QStringList names;
  for (Module* m : window.registry().modules()) names << m->name();
  for (const char* expected : {"Data", "Volumes", "Models", "Markups"})
    EXPECT_TRUE(names.contains(expected)) << expected << " not in " << names.join(",").toStdString();
  ASSERT_FALSE(names.isEmpty());
  EXPECT_EQ(names.front(), "Data"); // lowest order first, and selected at start
  EXPECT_EQ(window.currentModuleName(), "Data");
  window.selectModule("Markups");
  EXPECT_EQ(window.currentModuleName(), "Markups");
}

TEST(MainWindow, OpensAFileAndUndoRemovesIt) {
  auto dir = test::tempDir("mainwindow-open");
  const std::string path = writeSmallVolume(dir);
  MainWindow window;
  window.setNonInteractive(true);
  bool done = false;
  window.openFiles({QString::fromStdString(path)}, [&] { done = true; });
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  EXPECT_TRUE(done);
  auto volumes = window.scene()->nodesOfType<VolumeNode>();
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_EQ(volumes.front()->name(), "small");
  EXPECT_NE(volumes.front()->displayNode(), nullptr);

  QAction* undo = findAction(&window, "Undo");
  ASSERT_NE(undo, nullptr);
  EXPECT_EQ(undo->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_Z));
  ASSERT_TRUE(undo->isEnabled());
  undo->trigger();
  EXPECT_TRUE(window.scene()->nodesOfType<VolumeNode>().empty());
  QAction* redo = findAction(&window, "Redo");
  ASSERT_NE(redo, nullptr);
  EXPECT_EQ(redo->shortcut(), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
  redo->trigger();
  EXPECT_EQ(window.scene()->nodesOfType<VolumeNode>().size(), 1u);
}

TEST(MainWindow, ACorruptFileLeavesTheSceneUnchanged) {
  auto dir = test::tempDir("mainwindow-corrupt");
  const std::string good = writeSmallVolume(dir);
  const std::string bad = (dir / "broken.nii.gz").string();
  std::ofstream(bad) << "not a volume";
  MainWindow window;
  window.setNonInteractive(true);
  window.openFiles({QString::fromStdString(good)});
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  const size_t before = window.scene()->nodeCount();
  window.openFiles({QString::fromStdString(bad)});
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  EXPECT_EQ(window.scene()->nodeCount(), before);
}

TEST(MainWindow, DemoCaseHasCtLiverAndSeeds) {
  MainWindow window;
  window.setNonInteractive(true);
  window.openDemoCase();
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  ASSERT_EQ(window.scene()->nodesOfType<VolumeNode>().size(), 1u);
  auto segs = window.scene()->nodesOfType<SegmentationNode>();
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs.front()->referencedNode(role::SegmentationOf), window.scene()->nodesOfType<VolumeNode>().front());
  auto seeds = window.scene()->nodesOfType<MarkupsNode>();
  ASSERT_EQ(seeds.size(), 1u);
  EXPECT_EQ(seeds.front()->pointCount(), 2);
}

TEST(MainWindow, ApplicationScreenshotShowsTheDemoCase) {
  auto dir = test::tempDir("app-screenshot");
  const QString png = QString::fromStdString((dir / "window.png").string());
  QProcess app;
  app.start(HEPATICA_APP, {"--demo", "--screenshot", png});
  ASSERT_TRUE(app.waitForFinished(180000)) << "application did not quit";
  EXPECT_EQ(app.exitCode(), 0) << app.readAllStandardError().toStdString();
  QImage image(png);
  ASSERT_FALSE(image.isNull());
  EXPECT_GT(image.width(), 800);
  // A real window with views and panels has many distinct colours.
  QSet<QRgb> colours;
  for (int y = 0; y < image.height(); y += 7)
    for (int x = 0; x < image.width(); x += 7) colours.insert(image.pixel(x, y));
  EXPECT_GT(colours.size(), 50);
  // The 3D view (upper right of the default layout) shows the liver
  // segmentation's surface, which is meshed in the background: a shot taken
  // before it arrived showed only the seeds (they cover < 1 % of the view).
  int liverLike = 0, sampled = 0;
  for (int y = image.height() * 6 / 100; y < image.height() * 58 / 100; y += 3)
    for (int x = image.width() * 30 / 100; x < image.width(); x += 3, ++sampled) {
      const QColor c(image.pixel(x, y));
      if (c.red() > 120 && c.red() - c.blue() > 50 && c.green() > c.blue()) ++liverLike;
    }
  EXPECT_GT(liverLike, sampled / 12) << liverLike << " of " << sampled << " samples liver-coloured";
}

// The whole path a user takes: Markups module, Place, click in the axial view.
TEST(MainWindow, ClickingInTheAxialViewInPlaceModeAddsAMarkupThere) {
  auto dir = test::tempDir("mainwindow-place");
  const std::string path = writeSmallVolume(dir);
  MainWindow window;
  window.setNonInteractive(true);
  window.loadModules({moduleDir()});
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.openFiles({QString::fromStdString(path)});
  window.tasks()->waitForFinished();
  QCoreApplication::processEvents();
  window.scene()->setLayout("singleSlice");
  QCoreApplication::processEvents();

  window.selectModule("Markups");
  // Other modules (Landmarks, Seeds) have place buttons of their own.
  QWidget* panel = window.modulePanel("Markups");
  ASSERT_NE(panel, nullptr);
  auto* place = panel->findChild<QPushButton*>("placeButton");
  ASSERT_NE(place, nullptr);
  place->click();
  ASSERT_TRUE(place->isChecked());

  SliceView* axial = window.views()->sliceView("axial");
  ASSERT_NE(axial, nullptr);
  ASSERT_TRUE(axial->isVisible());
  const QPoint click(axial->width() / 2 + 13, axial->height() / 2 - 7);
  const Vec3 expected = axial->widgetToLPS(click);
  QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, click);
  QCoreApplication::processEvents();

  auto markups = window.scene()->nodesOfType<MarkupsNode>();
  ASSERT_EQ(markups.size(), 1u);
  ASSERT_EQ(markups.front()->pointCount(), 1);
  const Vec3 placed = markups.front()->point(0).position;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(placed[a], expected[a], 1e-6) << "axis " << a;
  // On the axial plane shown, and inside the volume's footprint.
  EXPECT_NEAR(placed[2], axial->sliceOffset(), 1e-6);
  auto* volume = window.scene()->nodesOfType<VolumeNode>().front();
  auto b = volume->physicalBounds();
  EXPECT_GT(placed[0], b[0] - 1);
  EXPECT_LT(placed[0], b[1] + 1);

  // Undo takes the point away again.
  window.scene()->undoStack().undo();
  EXPECT_EQ(markups.front()->pointCount(), 0);
}
