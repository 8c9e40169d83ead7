#pragma once
// Plugin entry of the Surface module.
#include <memory>

#include <QObject>

#include "shell/Module.h"

namespace hepatica {

class SurfaceLogic;

class SurfaceModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "surface.json")
  Q_INTERFACES(hepatica::Module)
public:
  SurfaceModule();
  ~SurfaceModule() override;
  QString name() const override { return QStringLiteral("Surface"); }
  QString category() const override { return QStringLiteral("Registration"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 79; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<SurfaceLogic> logic_;
};

} // namespace hepatica
