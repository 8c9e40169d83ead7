#pragma once
// Plugin entry of the Spherical Mapping module.
#include <memory>

#include <QObject>

#include "shell/Module.h"

namespace hepatica {

class SphereMappingLogic;

class SphereMappingModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "spheremapping.json")
  Q_INTERFACES(hepatica::Module)
public:
  SphereMappingModule();
  ~SphereMappingModule() override;
  QString name() const override { return QStringLiteral("Spherical Mapping"); }
  QString category() const override { return QStringLiteral("Registration"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 81; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<SphereMappingLogic> logic_;
};

} // namespace hepatica
