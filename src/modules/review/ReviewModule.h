#pragma once
// Plugin entry of the Review module.
#include <memory>

#include <QObject>
#include <QPointer>

#include "shell/Module.h"

namespace hepatica {

class ReviewLogic;
class ReviewPanel;

class ReviewModule : public QObject, public Module {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID HepaticaModule_iid FILE "review.json")
  Q_INTERFACES(hepatica::Module)
public:
  ReviewModule();
  ~ReviewModule() override;
  QString name() const override { return QStringLiteral("Review"); }
  QString category() const override { return QStringLiteral("Segmentation"); }
  QIcon icon() const override;
  QString helpText() const override;
  int order() const override { return 70; }
  void setup(ModuleContext* context) override;
  QWidget* createPanel(QWidget* parent) override;

private:
  ModuleContext* context_ = nullptr;
  std::unique_ptr<ReviewLogic> logic_;
  QPointer<ReviewPanel> panel_;
};

} // namespace hepatica
