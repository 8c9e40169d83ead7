#pragma once
// The plugin interface every Hepatica module implements.
//
// A module is a shared library in <prefix>/lib/hepatica/modules exporting a
// QObject that implements hepatica::Module (Q_PLUGIN_METADATA with
// HepaticaModule_iid). The main window discovers it through ModuleRegistry;
// adding a module never touches the main window's code.
#include <QIcon>
#include <QString>
#include <QtPlugin>

class QWidget;

namespace hepatica {

class ModuleContext;

class Module {
public:
  virtual ~Module() = default;

  /// Shown in the module selector ("Data", "Volumes", ...).
  virtual QString name() const = 0;
  /// Groups modules in the Modules menu ("Core", "Segmentation", ...).
  virtual QString category() const = 0;
  virtual QIcon icon() const { return {}; }
  /// Rich text shown in the module's help box.
  virtual QString helpText() const = 0;
  /// Position in the selector; lower comes first.
  virtual int order() const { return 100; }

  /// Called once after loading, before createPanel(): the module creates
  /// its logic object on the shared scene here.
  virtual void setup(ModuleContext* context) = 0;
  /// The module's panel; the main window owns it afterwards.
  virtual QWidget* createPanel(QWidget* parent) = 0;
  /// The user switched to / away from this module.
  virtual void enter() {}
  virtual void exit() {}
};

} // namespace hepatica

#define HepaticaModule_iid "org.hepatica.Module/1.0"
Q_DECLARE_INTERFACE(hepatica::Module, HepaticaModule_iid)
