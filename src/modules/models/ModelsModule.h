#pragma once
// Plugin entry of the Models module.
#include <memory>

#include <QObject>

#include "shell/Module.h"

namespace hepatica {

class ModelsLogic;

class ModelsModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "models.json")
  Q_INTERFACES(hepatica::Module)
public:
  ModelsModule();
  ~ModelsModule() override;
  QString name() const override { return QStringLiteral("Models"); }
  QString category() const override { return QStringLiteral("Core"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 20; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<ModelsLogic> logic_;
};

} // namespace hepatica
