#include "LiverSegmentationModule.h"

#include "LiverSegmentationLogic.h"
#include "LiverSegmentationPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

LiverSegmentationModule::LiverSegmentationModule() = default;
LiverSegmentationModule::~LiverSegmentationModule() = default;

QIcon LiverSegmentationModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/liversegmentation.svg"), 'L', QColor(220, 117, 51));
}

QString LiverSegmentationModule::helpText() const {
  return tr("<p>The <b>Liver Segmentation</b> module segments the liver of a CT from seed points: seed "
            "probability model, multi-slice relaxation labeling, anisotropy, graph cut, anatomical "
            "post-processing and a surface (docs/segmentation.md).</p>"
            "<p>Choose the CT and a seed list (Seeds module), a preset (<i>best</i>, the default, or "
            "<i>paper</i>) and, if needed, individual parameters, then press <i>Run</i>. The result is a "
            "segmentation \"Liver segmentation\" (segment Liver, label 1) and a model \"Liver surface\"; "
            "running again replaces them, and Undo brings back the previous result. Timings per stage are "
            "listed after the run. Tick <i>Keep the intermediate maps</i> to see the stages as overlays.</p>");
}

void LiverSegmentationModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<LiverSegmentationLogic>(context->scene());
}

QWidget* LiverSegmentationModule::createPanel(QWidget* parent) {
  auto* panel = new LiverSegmentationPanel(logic_.get(), context_, parent);
  panel_ = panel;
  return panel;
}

} // namespace hepatica
