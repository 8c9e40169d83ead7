#pragma once
// Plugin entry of the Resection Projection module.
#include <memory>

#include <QObject>

#include "shell/Module.h"

namespace hepatica {

class ResectionProjectionLogic;

class ResectionProjectionModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "resectionprojection.json")
  Q_INTERFACES(hepatica::Module)
public:
  ResectionProjectionModule();
  ~ResectionProjectionModule() override;
  QString name() const override { return QStringLiteral("Resection Projection"); }
  QString category() const override { return QStringLiteral("Planning"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 91; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<ResectionProjectionLogic> logic_;
};

} // namespace hepatica
