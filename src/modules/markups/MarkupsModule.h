#pragma once
// Plugin entry of the Markups module.
#include <memory>

#include <QObject>
#include <QPointer>

#include "shell/Module.h"

namespace hepatica {

class MarkupsLogic;
class MarkupsPanel;

class MarkupsModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "markups.json")
  Q_INTERFACES(hepatica::Module)
public:
  MarkupsModule();
  ~MarkupsModule() override;
  QString name() const override { return QStringLiteral("Markups"); }
  QString category() const override { return QStringLiteral("Core"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 30; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;
  /// Leaving the module ends place mode, so clicks navigate again.
  void exit() override;

  MarkupsLogic* logic() const { return logic_.get(); }

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<MarkupsLogic> logic_;
  QPointer<MarkupsPanel> panel_;
};

} // namespace hepatica
