// Loads the module plugins the way the application does and drives their
// panels with a mock ModuleContext (runs under xvfb-run).
#include <memory>

#include <gtest/gtest.h>

#include <QAbstractItemModelTester>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QListWidget>
#include <QMimeData>
#include <QPushButton>
#include <QTableWidget>
#include <QTreeView>
#include <QUrl>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkNew.h>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "shell/Module.h"
#include "shell/ModuleContext.h"
#include "shell/ModuleRegistry.h"
#include "shell/TaskRunner.h"
#include "views/SliceCursor.h" // Q_DECLARE_METATYPE(hepatica::Vec3)

using namespace hepatica;

namespace {

QApplication& app() {
  static int argc = 1;
  static char name[] = "test_modules_gui";
  static char* argv[] = {name, nullptr};
  static auto* instance = new QApplication(argc, argv); // never destroyed: plugins outlive tests
  return *instance;
}

class MockContext : public ModuleContext {
public:
  Scene* scene() override { return scene_; }
  ViewLayout* views() override { return nullptr; }
  TaskRunner* tasks() override { return &tasks_; }
  void showError(const QString& title, const QString& message) override { errors << title + ": " + message; }
  void showStatus(const QString& message, int) override { statuses << message; }
  void openFile(const QString& path) override { opened << path; }
  void selectModule(const QString& name) override { selected << name; }

  QStringList errors, statuses, opened, selected;

private:
  vtkNew<Scene> scene_;
  TaskRunner tasks_;
};

struct ModulesGui : ::testing::Test {
  static ModuleRegistry* registry;
  static MockContext* context;

  static void SetUpTestSuite() {
    app();
    registry = new ModuleRegistry;
    registry->loadFrom({QStringLiteral(HEPATICA_BINARY_DIR "/lib/hepatica/modules")});
    context = new MockContext;
    for (Module* m : registry->modules()) m->setup(context);
  }
  void SetUp() override {
    scene()->clear();
    context->errors.clear();
    context->opened.clear();
  }
  Scene* scene() { return context->scene(); }
  std::unique_ptr<QWidget> panel(const char* name) {
    Module* m = registry->find(QString::fromLatin1(name));
    return std::unique_ptr<QWidget>(m ? m->createPanel(nullptr) : nullptr);
  }
  VolumeNode* addVolume(const std::string& name) {
    vtkNew<vtkImageData> image;
    image->SetDimensions(8, 8, 4);
    image->AllocateScalars(VTK_SHORT, 1);
    image->GetPointData()->GetScalars()->Fill(7);
    ImageGeometry g;
    g.spacing = {1, 1, 2};
    auto* v = scene()->addNew<VolumeNode>(name);
    v->setImageData(image, g);
    v->ensureDisplayNode();
    return v;
  }
};
ModuleRegistry* ModulesGui::registry = nullptr;
MockContext* ModulesGui::context = nullptr;

QString text(QAbstractItemModel* m, const QModelIndex& i) { return m->data(i).toString(); }

} // namespace

TEST_F(ModulesGui, FindsTheFourFoundationModules) {
  EXPECT_TRUE(registry->errors().isEmpty()) << registry->errors().join('\n').toStdString();
  struct Expected { const char* name; int order; };
  for (Expected e : {Expected{"Data", 0}, Expected{"Volumes", 10}, Expected{"Models", 20}, Expected{"Markups", 30}}) {
    Module* m = registry->find(QString::fromLatin1(e.name));
    ASSERT_NE(m, nullptr) << e.name;
    EXPECT_EQ(m->name(), QString::fromLatin1(e.name));
    EXPECT_EQ(m->order(), e.order);
    EXPECT_EQ(m->category(), QStringLiteral("Core"));
    EXPECT_FALSE(m->helpText().isEmpty());
    EXPECT_FALSE(m->icon().isNull()) << e.name;
  }
  auto sorted = registry->modules();
  ASSERT_GE(sorted.size(), 4u);
  EXPECT_EQ(sorted.front()->name(), QStringLiteral("Data"));
}

TEST_F(ModulesGui, EveryPanelIsCreated) {
  addVolume("CT");
  for (Module* m : registry->modules()) {
    std::unique_ptr<QWidget> w(m->createPanel(nullptr));
    ASSERT_NE(w, nullptr) << m->name().toStdString();
    w->show();
    QApplication::processEvents();
    m->enter();
    m->exit();
  }
}

TEST_F(ModulesGui, DataTreeFollowsTheScene) {
  auto w = panel("Data");
  ASSERT_NE(w, nullptr);
  auto* tree = w->findChild<QTreeView*>(QStringLiteral("dataTree"));
  ASSERT_NE(tree, nullptr);
  QAbstractItemModel* model = tree->model();
  QAbstractItemModelTester tester(model, QAbstractItemModelTester::FailureReportingMode::Fatal);
  EXPECT_EQ(model->rowCount(), 0);

  VolumeNode* ct = addVolume("CT");
  ASSERT_EQ(model->rowCount(), 1);
  QModelIndex volumes = model->index(0, 0);
  EXPECT_EQ(text(model, volumes), "Volumes");
  ASSERT_EQ(model->rowCount(volumes), 1); // the display node is hidden
  EXPECT_EQ(text(model, model->index(0, 0, volumes)), "CT");
  EXPECT_EQ(text(model, model->index(0, 1, volumes)), "Volume");

  auto* liver = scene()->addNew<ModelNode>("Liver");
  liver->ensureDisplayNode();
  ASSERT_EQ(model->rowCount(), 2);
  QModelIndex models = model->index(1, 0);
  EXPECT_EQ(text(model, models), "Models");

  // Rename and hide through the model: undoable scene edits.
  QModelIndex liverName = model->index(0, 0, models);
  EXPECT_TRUE(model->setData(liverName, QStringLiteral("Liver (whole)")));
  EXPECT_EQ(liver->name(), "Liver (whole)");
  EXPECT_EQ(text(model, liverName), "Liver (whole)");
  QModelIndex eye = model->index(0, 2, models);
  EXPECT_TRUE(model->data(eye, Qt::UserRole + 2).toBool());
  EXPECT_TRUE(model->setData(eye, false, Qt::UserRole + 2));
  EXPECT_FALSE(liver->displayNode()->visible());
  EXPECT_FALSE(model->data(eye, Qt::UserRole + 2).toBool());

  // Removal drops the row, and the group with its last node.
  scene()->removeNodeAndDisplays(ct);
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(text(model, model->index(0, 0)), "Models");

  // Batch: no row changes until the end, then one rebuild.
  scene()->startBatch();
  for (int i = 0; i < 3; ++i) scene()->addNew<MarkupsNode>("Seeds");
  EXPECT_EQ(model->rowCount(), 1);
  scene()->endBatch();
  ASSERT_EQ(model->rowCount(), 2);
  QModelIndex markups = model->index(1, 0);
  EXPECT_EQ(text(model, markups), "Markups");
  EXPECT_EQ(model->rowCount(markups), 3);

  // Undo (batched in the scene) of the hide brings the eye back.
  scene()->undoStack().undo();
  QModelIndex eyeAgain = model->index(0, 2, model->index(0, 0));
  EXPECT_TRUE(model->data(eyeAgain, Qt::UserRole + 2).toBool());
}

TEST_F(ModulesGui, DataTreeDeleteUndoAndDrop) {
  auto w = panel("Data");
  auto* model = w->findChild<QTreeView*>(QStringLiteral("dataTree"))->model();
  auto* liver = scene()->addNew<ModelNode>("Liver");
  liver->ensureDisplayNode();
  const std::string id = liver->id();
  {
    UndoStep step(scene(), "Delete");
    scene()->removeNodeAndDisplays(liver);
  }
  EXPECT_EQ(model->rowCount(), 0);
  scene()->undoStack().undo();
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(model->data(model->index(0, 0, model->index(0, 0)), Qt::UserRole + 1).toString().toStdString(), id);

  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile("/data/ct.nrrd"), QUrl::fromLocalFile("/data/liver.vtp")});
  EXPECT_TRUE(model->canDropMimeData(&mime, Qt::CopyAction, -1, -1, {}));
  EXPECT_TRUE(model->dropMimeData(&mime, Qt::CopyAction, -1, -1, {}));
  EXPECT_EQ(context->opened, (QStringList{"/data/ct.nrrd", "/data/liver.vtp"}));
}

TEST_F(ModulesGui, VolumesPanelResamplesInTheBackground) {
  VolumeNode* ct = addVolume("CT");
  auto w = panel("Volumes");
  auto* combo = w->findChild<QComboBox*>(QStringLiteral("volumeCombo"));
  ASSERT_NE(combo, nullptr);
  EXPECT_EQ(combo->currentText(), "CT");
  EXPECT_TRUE(w->findChild<QLabel*>(QStringLiteral("volumeInfo"))->text().contains("8 × 8 × 4"));
  size_t before = scene()->nodeCount();
  bool started = false;
  ASSERT_TRUE(QMetaObject::invokeMethod(w.get(), "startResample", Q_RETURN_ARG(bool, started)));
  ASSERT_TRUE(started);
  context->tasks()->waitForFinished();
  EXPECT_EQ(scene()->nodeCount(), before + 2);
  ASSERT_EQ(scene()->nodesByName("CT_resampled").size(), 1u);
  EXPECT_EQ(combo->currentText(), "CT_resampled");
  EXPECT_TRUE(context->errors.isEmpty());
  // Window/level spin boxes edit the display node (undoably).
  combo->setCurrentIndex(combo->findText("CT"));
  w->findChild<QDoubleSpinBox*>(QStringLiteral("windowSpin"))->setValue(321);
  EXPECT_DOUBLE_EQ(ct->volumeDisplay()->window(), 321);
  scene()->undoStack().undo();
  EXPECT_DOUBLE_EQ(ct->volumeDisplay()->window(), 400);
}

TEST_F(ModulesGui, ModelsAndMarkupsPanelsFollowTheScene) {
  auto models = panel("Models");
  auto markups = panel("Markups");
  auto* modelList = models->findChild<QListWidget*>(QStringLiteral("modelList"));
  auto* markupsList = markups->findChild<QListWidget*>(QStringLiteral("markupsList"));
  auto* table = markups->findChild<QTableWidget*>(QStringLiteral("pointTable"));
  ASSERT_TRUE(modelList && markupsList && table);

  scene()->addNew<ModelNode>("Liver")->ensureDisplayNode();
  EXPECT_EQ(modelList->count(), 1);
  auto* seeds = scene()->addNew<MarkupsNode>("Seeds");
  seeds->ensureDisplayNode();
  ASSERT_EQ(markupsList->count(), 1);
  EXPECT_EQ(markupsList->currentItem()->text(), "Seeds");
  seeds->addPoint({1, 2, 3});
  seeds->addPoint({4, 5, 6});
  ASSERT_EQ(table->rowCount(), 2);
  EXPECT_EQ(table->item(1, 1)->text(), "4.00");

  // Editing a coordinate cell moves the point (undoably).
  table->item(1, 1)->setText("40");
  EXPECT_EQ(seeds->point(1).position, (Vec3{40, 5, 6}));
  scene()->undoStack().undo();
  EXPECT_EQ(seeds->point(1).position, (Vec3{4, 5, 6}));
  EXPECT_EQ(table->item(1, 1)->text(), "4.00");

  scene()->removeNodeAndDisplays(seeds);
  EXPECT_EQ(markupsList->count(), 0);
  EXPECT_EQ(table->rowCount(), 0);
}

TEST_F(ModulesGui, DataSaveErrorsNameTheFile) {
  auto w = panel("Data");
  auto* seeds = scene()->addNew<MarkupsNode>("Seeds");
  seeds->addPoint({1, 2, 3});
  bool ok = true;
  const QString bad = QStringLiteral("/nonexistent-dir/seeds.mrk.json");
  ASSERT_TRUE(QMetaObject::invokeMethod(w.get(), "saveNodeByID", Q_RETURN_ARG(bool, ok),
                                        Q_ARG(QString, QString::fromStdString(seeds->id())), Q_ARG(QString, bad)));
  EXPECT_FALSE(ok);
  ASSERT_EQ(context->errors.size(), 1);
  EXPECT_TRUE(context->errors.front().contains(bad)) << context->errors.front().toStdString();
}

TEST_F(ModulesGui, MarkupsPlacesPointsUndoably) {
  auto w = panel("Markups");
  auto* place = w->findChild<QPushButton*>(QStringLiteral("placeButton"));
  ASSERT_NE(place, nullptr);
  place->click();
  EXPECT_TRUE(place->isChecked());
  for (double x : {1.0, 2.0})
    ASSERT_TRUE(QMetaObject::invokeMethod(w.get(), "placePoint", Q_ARG(hepatica::Vec3, (Vec3{x, 0, 0})),
                                          Q_ARG(QString, QStringLiteral("axial"))));
  auto lists = scene()->nodesOfType<MarkupsNode>();
  ASSERT_EQ(lists.size(), 1u); // a point list was created for the first point
  EXPECT_EQ(lists[0]->pointCount(), 2);
  EXPECT_EQ(w->findChild<QTableWidget*>(QStringLiteral("pointTable"))->rowCount(), 2);
  scene()->undoStack().undo();
  EXPECT_EQ(lists[0]->pointCount(), 1);
  registry->find("Markups")->exit(); // leaving the module ends place mode
  EXPECT_FALSE(place->isChecked());
}
