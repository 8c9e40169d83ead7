#pragma once
// What the application offers a module: the shared scene, the views, a
// runner for long operations, and the ways to talk to the user.
#include <QString>

namespace hepatica {

class Scene;
class ViewLayout;
class TaskRunner;

class ModuleContext {
public:
  virtual ~ModuleContext() = default;
  virtual Scene* scene() = 0;
  /// The view area (slice and 3D views); may be null in headless tests.
  virtual ViewLayout* views() = 0;
  virtual TaskRunner* tasks() = 0;
  /// Shows an error dialog (GUI) or logs it (tests).
  virtual void showError(const QString& title, const QString& message) = 0;
  virtual void showStatus(const QString& message, int timeoutMs = 4000) = 0;
  /// Loads a file into the scene in the background (as File > Open).
  virtual void openFile(const QString& path) = 0;
  /// Switches the main window to a module by name.
  virtual void selectModule(const QString& name) = 0;
};

} // namespace hepatica
