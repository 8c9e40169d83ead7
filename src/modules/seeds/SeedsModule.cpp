#include "SeedsModule.h"

#include "SeedsLogic.h"
#include "SeedsPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

SeedsModule::SeedsModule() = default;
SeedsModule::~SeedsModule() = default;

QIcon SeedsModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/seeds.svg"), 'S', QColor(40, 160, 70));
}

QString SeedsModule::helpText() const {
  return tr("<p>The <b>Seeds</b> module places the liver seeds the <i>Liver Segmentation</i> module starts "
            "from: one or two points well inside the liver parenchyma, away from vessels and tumours.</p>"
            "<p>Pick the CT, press <i>Place seeds</i> and click in a slice view to add a seed; drag a seed "
            "to move it; press Delete over a seed (or select rows and press <i>Delete</i>) to remove it. "
            "Every edit can be undone. Each seed is checked as the segmentation will check it: inside the "
            "volume, and a 9×9 mean between −100 and 300 HU. Seed lists are point-list markups saved as "
            ".mrk.json.</p>");
}

void SeedsModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<SeedsLogic>(context->scene());
}

QWidget* SeedsModule::createPanel(QWidget* parent) {
  auto* panel = new SeedsPanel(logic_.get(), context_, parent);
  panel_ = panel;
  return panel;
}

void SeedsModule::enter() {
  if (panel_) panel_->setActive(true);
}

void SeedsModule::exit() {
  if (panel_) panel_->setActive(false);
}

} // namespace hepatica
