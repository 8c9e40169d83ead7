#pragma once
// Plugin entry of the Resection module.
#include <memory>

#include <QObject>
#include <QPointer>

#include "shell/Module.h"

namespace hepatica {

class ResectionLogic;
class ResectionPanel;

class ResectionModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "resection.json")
  Q_INTERFACES(hepatica::Module)
public:
  ResectionModule();
  ~ResectionModule() override;
  QString name() const override { return QStringLiteral("Resection"); }
  QString category() const override { return QStringLiteral("Planning"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 90; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;
  void exit() override;

  ResectionLogic* logic() const { return logic_.get(); }

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<ResectionLogic> logic_;
  QPointer<ResectionPanel> panel_;
};

} // namespace hepatica
