#pragma once
// Plugin entry of the Landmarks module.
#include <memory>

#include <QObject>
#include <QPointer>

#include "shell/Module.h"

namespace hepatica {

class LandmarksLogic;
class LandmarksPanel;

class LandmarksModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "landmarks.json")
  Q_INTERFACES(hepatica::Module)
public:
  LandmarksModule();
  ~LandmarksModule() override;
  QString name() const override { return QStringLiteral("Landmarks"); }
  QString category() const override { return QStringLiteral("Registration"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 80; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;
  void exit() override;

  LandmarksLogic* logic() const { return logic_.get(); }

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<LandmarksLogic> logic_;
  QPointer<LandmarksPanel> panel_;
};

} // namespace hepatica
