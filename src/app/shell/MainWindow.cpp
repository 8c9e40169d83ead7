#include "shell/MainWindow.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDebug>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTextBrowser>
#include <QToolBar>
#include <QVBoxLayout>

#include "io/DataLoader.h"
#include "io/SceneBundle.h"
#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomScene.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "shell/Module.h"
#include "shell/TaskRunner.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

namespace hepatica {

namespace {
constexpr int kMaxRecent = 10;

const std::vector<std::pair<QString, QString>>& layoutChoices() {
  static const std::vector<std::pair<QString, QString>> layouts = {
      {"conventional", QObject::tr("Conventional")}, {"fourUp", QObject::tr("Four-up")},
      {"3dOnly", QObject::tr("3D only")},            {"singleSlice", QObject::tr("Single slice (axial)")},
      {"dual3d", QObject::tr("Two 3D views")},       {"dual3dOnly", QObject::tr("Two 3D views only")}};
  return layouts;
}

std::function<Phantom(Progress&)>& demoCaseSource() {
  static std::function<Phantom(Progress&)> source;
  return source;
}
} // namespace

void MainWindow::setDemoCaseSource(std::function<Phantom(Progress&)> source) { demoCaseSource() = std::move(source); }

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), scene_(vtkSmartPointer<Scene>::New()), tasks_(new TaskRunner(this)) {
  setWindowTitle(tr("Hepatica"));
  setAcceptDrops(true);
  resize(1500, 950);

  views_ = new ViewLayout(scene_, this);
  panels_ = new QStackedWidget;
  help_ = new QTextBrowser;
  help_->setMaximumHeight(160);
  help_->setOpenExternalLinks(true);

  auto* left = new QWidget;
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->setContentsMargins(4, 4, 4, 4);
  leftLayout->addWidget(help_);
  leftLayout->addWidget(panels_, 1);
  left->setMinimumWidth(340);

  auto* splitter = new QSplitter;
  splitter->addWidget(left);
  splitter->addWidget(views_);
  splitter->setStretchFactor(1, 1);
  splitter->setSizes({400, 1100});
  setCentralWidget(splitter);

  moduleToolBar_ = addToolBar(tr("Modules"));
  moduleToolBar_->setObjectName("ModuleToolBar");
  moduleSelector_ = new QComboBox;
  moduleSelector_->setMinimumWidth(180);
  moduleSelector_->setToolTip(tr("Module selector"));
  moduleToolBar_->addWidget(new QLabel(tr(" Module: ")));
  moduleToolBar_->addWidget(moduleSelector_);
  moduleToolBar_->addSeparator();
  connect(moduleSelector_, &QComboBox::currentTextChanged, this, &MainWindow::selectModule);

  buildMenus();
  buildStatusBar();
  connect(tasks_, &TaskRunner::started, this, &MainWindow::onTaskStarted);
  connect(tasks_, &TaskRunner::finished, this, &MainWindow::onTaskFinished);
  connect(tasks_, &TaskRunner::progressChanged, this, [this](double f, const QString& msg) {
    progressBar_->setValue(int(f * 1000));
    if (!msg.isEmpty()) taskLabel_->setText(tasks_->currentTitle() + ": " + msg);
  });
  undoObserver_ = scene_->AddObserver(Scene::UndoStackChangedEvent, this, &MainWindow::updateUndoActions);
  updateUndoActions();
}

MainWindow::~MainWindow() {
  tasks_->cancel();
  tasks_->waitForFinished();
  scene_->RemoveObserver(undoObserver_);
  scene_->RemoveObserver(layoutObserver_);
}

Scene* MainWindow::scene() { return scene_; }

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open data…"), QKeySequence::Open, this, [this] {
    QStringList paths = QFileDialog::getOpenFileNames(
        this, tr("Open data"), QString(),
        tr("Data (*.nii *.nii.gz *.nrrd *.nhdr *.mha *.mhd *.seg.nrrd *.vtk *.vtp *.stl *.obj *.ply *.mrk.json "
           "*.json *.csv *.dcm);;All files (*)"));
    if (!paths.isEmpty()) openFiles(paths);
  });
  file->addAction(tr("Open &DICOM folder…"), this, [this] {
    QString dir = QFileDialog::getExistingDirectory(this, tr("Open DICOM folder"));
    if (!dir.isEmpty()) openFile(dir);
  });
  file->addAction(tr("Open d&emo case"), this, [this] { openDemoCase(); });
  recentMenu_ = file->addMenu(tr("&Recent files"));
  updateRecentMenu();
  file->addSeparator();
  file->addAction(tr("Open &scene…"), this, [this] {
    QString path = QFileDialog::getExistingDirectory(this, tr("Open scene folder"));
    if (!path.isEmpty()) openScene(path);
  });
  file->addAction(tr("Open scene &archive…"), this, [this] {
    QString path = QFileDialog::getOpenFileName(this, tr("Open scene"), QString(), tr("Scene (*.hepatica *.zip)"));
    if (!path.isEmpty()) openScene(path);
  });
  file->addAction(tr("Sa&ve scene…"), QKeySequence::Save, this, [this] {
    QString path = QFileDialog::getSaveFileName(this, tr("Save scene"), QStringLiteral("scene.hepatica"),
                                                tr("Scene archive (*.hepatica *.zip);;Scene folder (*)"));
    if (!path.isEmpty()) saveScene(path);
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  undoAction_ = edit->addAction(tr("&Undo"), this, [this] { scene_->undoStack().undo(); });
  undoAction_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Z));
  redoAction_ = edit->addAction(tr("&Redo"), this, [this] { scene_->undoStack().redo(); });
  redoAction_->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});

  QMenu* view = menuBar()->addMenu(tr("&View"));
  layoutGroup_ = new QActionGroup(this);
  for (const auto& [id, label] : layoutChoices()) {
    QAction* a = view->addAction(label, this, [this, id = id] { scene_->setLayout(id.toStdString()); });
    a->setCheckable(true);
    a->setChecked(scene_->layout() == id.toStdString());
    a->setData(id);
    layoutGroup_->addAction(a);
  }
  layoutObserver_ = scene_->AddObserver(Scene::LayoutChangedEvent, this, &MainWindow::syncLayoutActions);
  view->addSeparator();
  view->addAction(tr("Reset &views"), QKeySequence(Qt::Key_R | Qt::CTRL), this, [this] { views_->resetViews(); });
  QMenu* camera = view->addMenu(tr("3D &camera"));
  using Preset = ThreeDView::CameraPreset;
  const std::vector<std::pair<QString, Preset>> presets = {
      {tr("&Anterior"), Preset::Anterior}, {tr("&Posterior"), Preset::Posterior}, {tr("&Left"), Preset::Left},
      {tr("&Right"), Preset::Right},       {tr("&Superior"), Preset::Superior},   {tr("&Inferior"), Preset::Inferior}};
  for (const auto& [label, preset] : presets)
    camera->addAction(label, this, [this, preset = preset] { views_->threeDView()->setCameraPreset(preset); });
  camera->addSeparator();
  camera->addAction(tr("Reset 3D camera"), this, [this] { views_->threeDView()->resetCamera(); });
  QAction* planes = view->addAction(tr("Slice planes in 3D"));
  planes->setCheckable(true);
  connect(planes, &QAction::toggled, this, [this](bool on) { views_->threeDView()->setSlicePlanesVisible(on); });

  modulesMenu_ = menuBar()->addMenu(tr("&Modules"));
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About Hepatica"), this, [this] {
    QMessageBox::about(this, tr("About Hepatica"),
                       tr("<b>Hepatica</b> %1<br>Liver surgery planning workbench.<br>GPL-3.0-or-later.")
                           .arg(QApplication::applicationVersion()));
  });
}

void MainWindow::buildStatusBar() {
  taskLabel_ = new QLabel;
  progressBar_ = new QProgressBar;
  progressBar_->setRange(0, 1000);
  progressBar_->setMaximumWidth(220);
  progressBar_->setTextVisible(false);
  cancelButton_ = new QPushButton(tr("Cancel"));
  cancelButton_->setObjectName("CancelTaskButton");
  connect(cancelButton_, &QPushButton::clicked, tasks_, &TaskRunner::cancel);
  statusBar()->addPermanentWidget(taskLabel_);
  statusBar()->addPermanentWidget(progressBar_);
  statusBar()->addPermanentWidget(cancelButton_);
  progressBar_->hide();
  cancelButton_->hide();
}

void MainWindow::loadModules(const QStringList& directories) {
  registry_.loadFrom(directories);
  for (const QString& err : registry_.errors()) qWarning().noquote() << "module not loaded:" << err;
  QSignalBlocker block(moduleSelector_);
  std::map<QString, QMenu*> categories;
  for (Module* m : registry_.modules()) {
    if (panelByModule_.count(m->name())) continue;
    m->setup(this);
    QWidget* panel = m->createPanel(panels_);
    panels_->addWidget(panel);
    panelByModule_[m->name()] = panel;
    moduleSelector_->addItem(m->icon(), m->name());
    QAction* tool = moduleToolBar_->addAction(m->icon(), m->name(), this, [this, name = m->name()] { selectModule(name); });
    tool->setToolTip(m->name());
    QMenu*& cat = categories[m->category()];
    if (!cat) cat = modulesMenu_->addMenu(m->category());
    cat->addAction(m->icon(), m->name(), this, [this, name = m->name()] { selectModule(name); });
  }
  if (!current_ && !registry_.modules().empty()) selectModule(registry_.modules().front()->name());
}

void MainWindow::selectModule(const QString& name) {
  Module* m = registry_.find(name);
  if (!m || m == current_) return;
  if (current_) current_->exit();
  current_ = m;
  panels_->setCurrentWidget(panelByModule_.at(m->name()));
  help_->setHtml(QStringLiteral("<h3>%1</h3>%2").arg(m->name().toHtmlEscaped(), m->helpText()));
  QSignalBlocker block(moduleSelector_);
  moduleSelector_->setCurrentText(m->name());
  m->enter();
}

QString MainWindow::currentModuleName() const { return current_ ? current_->name() : QString(); }

QWidget* MainWindow::modulePanel(const QString& name) const {
  auto it = panelByModule_.find(name);
  return it == panelByModule_.end() ? nullptr : it->second;
}

void MainWindow::showError(const QString& title, const QString& message) {
  qWarning().noquote() << title + ":" << message;
  statusBar()->showMessage(title + ": " + message, 8000);
  if (!nonInteractive_) QMessageBox::critical(this, title, message);
}

void MainWindow::showStatus(const QString& message, int timeoutMs) { statusBar()->showMessage(message, timeoutMs); }

void MainWindow::openFile(const QString& path) { openFiles({path}); }

void MainWindow::openFiles(const QStringList& paths, std::function<void()> done) {
  openQueue_ << paths;
  if (done) openDone_ = std::move(done);
  if (!tasks_->busy()) openNext();
}

void MainWindow::openNext() {
  if (openQueue_.isEmpty()) {
    if (auto done = std::exchange(openDone_, {})) done();
    return;
  }
  const QString path = openQueue_.takeFirst();
  if (io::detectFileKind(path.toStdString()) == io::FileKind::SceneBundle) {
    openScene(path);
    return;
  }
  const std::string file = path.toStdString();
  tasks_->run(tr("Loading %1").arg(QFileInfo(path).fileName()), [this, file, path](Progress& progress) {
    auto nodes = std::make_shared<std::vector<vtkSmartPointer<Node>>>(io::loadDataFile(file, progress));
    return TaskRunner::Apply([this, nodes, path] {
      UndoStep step(scene_, "Load " + path.toStdString());
      io::addLoadedNodes(*scene_, *nodes);
      addRecentFile(path);
      views_->resetViews();
    });
  });
}

void MainWindow::openDemoCase(std::function<void()> done) {
  auto started = tasks_->run(tr("Generating demo case"), [this](Progress& progress) {
    const auto& source = demoCaseSource();
    auto phantom = std::make_shared<Phantom>(source ? source(progress) : generatePhantom(PhantomOptions{}, progress));
    return TaskRunner::Apply([this, phantom] {
      scene_->startBatch();
      addPhantomToScene(*scene_, *phantom);
      scene_->endBatch();
      views_->resetViews();
    });
  });
  if (started && done) openDone_ = std::move(done);
}

void MainWindow::openScene(const QString& path) {
  const std::string file = path.toStdString();
  tasks_->run(tr("Opening scene %1").arg(QFileInfo(path).fileName()), [this, file, path](Progress& progress) {
    // Load into a scene of its own so that a failure leaves ours untouched.
    auto loaded = vtkSmartPointer<Scene>::New();
    io::loadScene(*loaded, file, progress);
    return TaskRunner::Apply([this, loaded, path] {
      scene_->takeContentFrom(*loaded);
      addRecentFile(path);
      views_->resetViews();
    });
  });
}

void MainWindow::saveScene(const QString& path) {
  try {
    io::saveScene(*scene_, path.toStdString());
    showStatus(tr("Scene saved to %1").arg(path));
    addRecentFile(path);
  } catch (const std::exception& e) {
    showError(tr("Could not save the scene"), QString::fromStdString(e.what()));
  }
}

void MainWindow::onTaskStarted(const QString& title) {
  taskLabel_->setText(title);
  progressBar_->setValue(0);
  progressBar_->show();
  cancelButton_->show();
}

void MainWindow::onTaskFinished(bool ok, const QString& title, const QString& message) {
  progressBar_->hide();
  cancelButton_->hide();
  taskLabel_->clear();
  if (ok) showStatus(tr("%1: done").arg(title));
  else if (message == tr("cancelled")) showStatus(tr("%1: cancelled").arg(title));
  else {
    openQueue_.clear();
    showError(title, message);
  }
  // Files dropped or given on the command line load one after the other.
  if (!openQueue_.isEmpty() || openDone_) openNext();
}

QStringList MainWindow::recentFiles() const {
  return QSettings().value("recentFiles").toStringList();
}

void MainWindow::addRecentFile(const QString& path) {
  QStringList recent = recentFiles();
  QString absolute = QFileInfo(path).absoluteFilePath();
  recent.removeAll(absolute);
  recent.prepend(absolute);
  while (recent.size() > kMaxRecent) recent.removeLast();
  QSettings().setValue("recentFiles", recent);
  updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
  recentMenu_->clear();
  for (const QString& path : recentFiles()) recentMenu_->addAction(path, this, [this, path] { openFile(path); });
  recentMenu_->setEnabled(!recentMenu_->isEmpty());
}

void MainWindow::updateUndoActions() {
  const UndoStack& undo = scene_->undoStack();
  undoAction_->setEnabled(undo.canUndo());
  redoAction_->setEnabled(undo.canRedo());
  undoAction_->setText(undo.canUndo() ? tr("&Undo %1").arg(QString::fromStdString(undo.undoLabel())) : tr("&Undo"));
  redoAction_->setText(undo.canRedo() ? tr("&Redo %1").arg(QString::fromStdString(undo.redoLabel())) : tr("&Redo"));
}

void MainWindow::syncLayoutActions() {
  for (QAction* a : layoutGroup_->actions()) a->setChecked(a->data().toString().toStdString() == scene_->layout());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  tasks_->cancel();
  tasks_->waitForFinished();
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  if (!paths.isEmpty()) openFiles(paths);
}

} // namespace hepatica
