#pragma once
// Plugin entry of the Volumes module.
#include <memory>

#include <QObject>

#include "shell/Module.h"

namespace hepatica {

class VolumesLogic;

class VolumesModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "volumes.json")
  Q_INTERFACES(hepatica::Module)
public:
  VolumesModule();
  ~VolumesModule() override;
  QString name() const override { return QStringLiteral("Volumes"); }
  QString category() const override { return QStringLiteral("Core"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 10; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<VolumesLogic> logic_;
};

} // namespace hepatica
