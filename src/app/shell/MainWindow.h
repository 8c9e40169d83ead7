#pragma once
// The application window: module selector, module panel, views, status
// bar with progress and Cancel, and the File/Edit/View/Modules/Help menus.
#include <functional>
#include <map>
#include <memory>

#include <QMainWindow>
#include <QStringList>
#include <vtkSmartPointer.h>

#include "shell/ModuleContext.h"
#include "shell/ModuleRegistry.h"

class QActionGroup;
class QComboBox;
class QLabel;
class QMenu;
class QProgressBar;
class QPushButton;
class QStackedWidget;
class QTextBrowser;
class QToolBar;

namespace hepatica {

class Progress;
class Scene;
class TaskRunner;
struct Phantom;
class ViewLayout;

class MainWindow : public QMainWindow, public ModuleContext {
  Q_OBJECT
public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads plugins from the default module directories and builds their panels.
  void loadModules(const QStringList& directories = ModuleRegistry::defaultSearchPaths());
  const ModuleRegistry& registry() const { return registry_; }

  // ModuleContext
  Scene* scene() override;  // out of line: Scene is only declared here
  ViewLayout* views() override { return views_; }
  TaskRunner* tasks() override { return tasks_; }
  void showError(const QString& title, const QString& message) override;
  void showStatus(const QString& message, int timeoutMs = 4000) override;
  void openFile(const QString& path) override;
  void selectModule(const QString& name) override;

  /// Opens files one after the other (background); `done` runs at the end.
  void openFiles(const QStringList& paths, std::function<void()> done = {});
  void openDemoCase(std::function<void()> done = {});
  /// Where openDemoCase gets its phantom (it shows the CT, the liver label and
  /// the seeds); empty: generated with the default options. GUI tests install a cache.
  static void setDemoCaseSource(std::function<Phantom(Progress&)> source);
  void openScene(const QString& path);
  void saveScene(const QString& path);
  QString currentModuleName() const;
  /// The panel of a loaded module (null when no such module is loaded).
  QWidget* modulePanel(const QString& name) const;
  /// Errors are logged instead of shown in a dialog (tests, --screenshot).
  void setNonInteractive(bool on) { nonInteractive_ = on; }
  QStringList recentFiles() const;

protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

private:
  void buildMenus();
  void buildStatusBar();
  void addRecentFile(const QString& path);
  void updateRecentMenu();
  void updateUndoActions();
  void syncLayoutActions();
  void onTaskStarted(const QString& title);
  void onTaskFinished(bool ok, const QString& title, const QString& message);
  void openNext();

  vtkSmartPointer<Scene> scene_;
  TaskRunner* tasks_ = nullptr;
  ViewLayout* views_ = nullptr;
  ModuleRegistry registry_;
  QComboBox* moduleSelector_ = nullptr;
  QToolBar* moduleToolBar_ = nullptr;
  QStackedWidget* panels_ = nullptr;
  QTextBrowser* help_ = nullptr;
  QMenu* modulesMenu_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;
  QProgressBar* progressBar_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QLabel* taskLabel_ = nullptr;
  std::map<QString, QWidget*> panelByModule_;
  Module* current_ = nullptr;
  QStringList openQueue_;
  std::function<void()> openDone_;
  bool nonInteractive_ = false;
  unsigned long undoObserver_ = 0;
  unsigned long layoutObserver_ = 0;
  QActionGroup* layoutGroup_ = nullptr;
};

} // namespace hepatica
