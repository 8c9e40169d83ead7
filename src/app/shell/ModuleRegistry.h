#pragma once
// Finds and loads module plugins (QPluginLoader) from the module directory.
#include <vector>

#include <QString>
#include <QStringList>

namespace hepatica {

class Module;

class ModuleRegistry {
public:
  /// <application dir>/../lib/hepatica/modules, or $HEPATICA_MODULE_PATH
  /// (colon-separated) when set. The build tree has the same layout.
  static QStringList defaultSearchPaths();

  /// Loads every plugin in the directories; returns how many loaded.
  int loadFrom(const QStringList& directories);
  /// Registers a module that is not a plugin (tests); not owned.
  void add(Module* module);

  /// Loaded modules, sorted by order() then name().
  std::vector<Module*> modules() const;
  Module* find(const QString& name) const;
  /// One line per plugin that failed to load: "<file>: <reason>".
  const QStringList& errors() const { return errors_; }

private:
  std::vector<Module*> modules_;
  QStringList errors_;
};

} // namespace hepatica
