#pragma once
// Plugin entry of the Seeds module: liver seeds for the segmentation.
#include <memory>

#include <QObject>
#include <QPointer>

#include "shell/Module.h"

namespace hepatica {

class SeedsLogic;
class SeedsPanel;

class SeedsModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "seeds.json")
  Q_INTERFACES(hepatica::Module)
public:
  SeedsModule();
  ~SeedsModule() override;
  QString name() const override { return QStringLiteral("Seeds"); }
  QString category() const override { return QStringLiteral("Segmentation"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 40; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;
  void enter() override;
  /// Leaving the module ends place mode, so clicks navigate again.
  void exit() override;

  SeedsLogic* logic() const { return logic_.get(); }

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<SeedsLogic> logic_;
  QPointer<SeedsPanel> panel_;
};

} // namespace hepatica
