#pragma once
// Plugin entry of the Data module.
#include <memory>

#include <QObject>

#include "shell/Module.h"

namespace hepatica {

class DataLogic;

class DataModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "data.json")
  Q_INTERFACES(hepatica::Module)
public:
  DataModule();
  ~DataModule() override;
  QString name() const override { return QStringLiteral("Data"); }
  QString category() const override { return QStringLiteral("Core"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 0; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<DataLogic> logic_;
};

} // namespace hepatica
