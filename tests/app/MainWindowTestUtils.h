#pragma once
// The main window with module plugins, for the GUI tests of the modules.
#include <filesystem>
#include <initializer_list>
#include <string>

#include <QComboBox>
#include <QString>
#include <QTest>

#include "TestData.h"
#include "scene/Scene.h" // before MainWindow.h, which needs it complete
#include "shell/MainWindow.h"

namespace hepatica::test {

/// A folder of links to only these plugins of the build (names as in
/// libhepatica-module-<name>.so): a plugin of another module left stale in
/// the build tree by parallel work cannot take the test down.
inline QString pluginFolder(const std::string& folder, std::initializer_list<const char*> modules) {
  const std::filesystem::path built = std::filesystem::path(HEPATICA_BINARY_DIR) / "lib/hepatica/modules";
  const std::filesystem::path dir = tempDir(folder);
  for (const char* m : modules) {
    const std::string name = std::string("libhepatica-module-") + m + ".so";
    std::filesystem::create_symlink(built / name, dir / name);
  }
  return QString::fromStdString(dir.string());
}

/// Non-interactive, with the plugins of `pluginDir`, 1400 x 900, shown; true once exposed.
inline bool showWithModules(MainWindow& window, const QString& pluginDir) {
  window.setNonInteractive(true);
  window.loadModules({pluginDir});
  window.resize(1400, 900);
  window.show();
  return QTest::qWaitForWindowExposed(&window);
}

inline bool selectText(QComboBox* combo, const QString& text) {
  const int i = combo ? combo->findText(text) : -1;
  if (i >= 0) combo->setCurrentIndex(i);
  return i >= 0;
}

inline bool selectData(QComboBox* combo, const QString& data) {
  const int i = combo ? combo->findData(data) : -1;
  if (i >= 0) combo->setCurrentIndex(i);
  return i >= 0;
}

} // namespace hepatica::test
