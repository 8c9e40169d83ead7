#pragma once
// Plugin entry of the Liver Segmentation module (issue 3, docs/segmentation.md).
#include <memory>

#include <QObject>
#include <QPointer>

#include "shell/Module.h"

namespace hepatica {

class LiverSegmentationLogic;
class LiverSegmentationPanel;

class LiverSegmentationModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "liversegmentation.json")
  Q_INTERFACES(hepatica::Module)
public:
  LiverSegmentationModule();
  ~LiverSegmentationModule() override;
  QString name() const override { return QStringLiteral("Liver Segmentation"); }
  QString category() const override { return QStringLiteral("Segmentation"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 45; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

  LiverSegmentationLogic* logic() const { return logic_.get(); }

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<LiverSegmentationLogic> logic_;
  QPointer<LiverSegmentationPanel> panel_;
};

} // namespace hepatica
