#include "shell/ModuleRegistry.h"

#include <algorithm>

#include <QCoreApplication>
#include <QDir>
#include <QLibrary>
#include <QPluginLoader>

#include "shell/Module.h"

namespace hepatica {

QStringList ModuleRegistry::defaultSearchPaths() {
  QString env = qEnvironmentVariable("HEPATICA_MODULE_PATH");
  if (!env.isEmpty()) return env.split(':', Qt::SkipEmptyParts);
  QDir app(QCoreApplication::applicationDirPath());
  return {app.absoluteFilePath(QStringLiteral("../lib/hepatica/modules")),
          app.absoluteFilePath(QStringLiteral("../" HEPATICA_MODULE_INSTALL_SUBDIR))};
}

int ModuleRegistry::loadFrom(const QStringList& directories) {
  int loaded = 0;
  QStringList seen;
  for (const QString& dirPath : directories) {
    QDir dir(dirPath);
    if (!dir.exists()) continue;
    for (const QString& file : dir.entryList(QDir::Files, QDir::Name)) {
      const QString path = dir.absoluteFilePath(file);
      if (!QLibrary::isLibrary(path) || seen.contains(file)) continue;
      seen << file;
      QPluginLoader loader(path);
      QObject* instance = loader.instance();
      if (!instance) {
        errors_ << path + ": " + loader.errorString();
        continue;
      }
      auto* module = qobject_cast<Module*>(instance);
      if (!module) {
        errors_ << path + ": not a Hepatica module (" HepaticaModule_iid " not implemented)";
        continue;
      }
      if (find(module->name())) continue; // same module found twice
      modules_.push_back(module);
      ++loaded;
    }
  }
  return loaded;
}

void ModuleRegistry::add(Module* module) {
  if (module && !find(module->name())) modules_.push_back(module);
}

std::vector<Module*> ModuleRegistry::modules() const {
  std::vector<Module*> sorted = modules_;
  std::stable_sort(sorted.begin(), sorted.end(), [](Module* a, Module* b) {
    return a->order() != b->order() ? a->order() < b->order() : a->name() < b->name();
  });
  return sorted;
}

Module* ModuleRegistry::find(const QString& name) const {
  for (Module* m : modules_)
    if (m->name().compare(name, Qt::CaseInsensitive) == 0) return m;
  return nullptr;
}

} // namespace hepatica
