#pragma once
// Plugin entry of the Segment Editor module.
#include <memory>

#include <QObject>
#include <QPointer>

#include "shell/Module.h"

namespace hepatica {

class SegmentEditorLogic;
class SegmentEditorPanel;

class SegmentEditorModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "segmenteditor.json")
  Q_INTERFACES(hepatica::Module)
public:
  SegmentEditorModule();
  ~SegmentEditorModule() override;
  QString name() const override { return QStringLiteral("Segment Editor"); }
  QString category() const override { return QStringLiteral("Segmentation"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 60; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;
  /// The tools act on the slice views only while the module is shown.
  void enter() override;
  void exit() override;

  SegmentEditorLogic* logic() const { return logic_.get(); }

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<SegmentEditorLogic> logic_;
  QPointer<SegmentEditorPanel> panel_;
};

} // namespace hepatica
