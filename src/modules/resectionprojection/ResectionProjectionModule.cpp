#include "ResectionProjectionModule.h"

#include "ResectionProjectionLogic.h"
#include "ResectionProjectionPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

ResectionProjectionModule::ResectionProjectionModule() = default;
ResectionProjectionModule::~ResectionProjectionModule() = default;

QIcon ResectionProjectionModule::icon() const { return moduleIcon(QString(), 'P', QColor(200, 110, 40)); }

QString ResectionProjectionModule::helpText() const {
  return tr("<p>The <b>Resection Projection</b> module carries the resection curves planned on a target liver "
            "onto a source liver through their landmark-aligned spherical maps, directly or through a "
            "reference liver, and compares them with the source's own curves (maximum, minimum, mean and RMS "
            "distance, as the paper's Table 4; bar chart as its Figure 10).</p>"
            "<p>Both livers (and the reference) must be closed genus-0 surfaces (Surface module) with "
            "landmarks placed (Landmarks module; matched by label). Enter one or more landmark subsets "
            "separated by ';', e.g. <i>all; 1,2,3,4,10</i>, and press <i>Run</i>. Optionally the target's "
            "functional segments are carried onto the source liver's label (volumes per segment).</p>");
}

void ResectionProjectionModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<ResectionProjectionLogic>(context->scene());
}

QWidget* ResectionProjectionModule::createPanel(QWidget* parent) {
  return new ResectionProjectionPanel(logic_.get(), context_, parent);
}

} // namespace hepatica
