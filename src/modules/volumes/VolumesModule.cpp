#include "VolumesModule.h"

#include "VolumesLogic.h"
#include "VolumesPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

VolumesModule::VolumesModule() = default;
VolumesModule::~VolumesModule() = default;

QIcon VolumesModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/volumes.svg"), 'V', QColor(90, 90, 90));
}

QString VolumesModule::helpText() const {
  return tr("<p>The <b>Volumes</b> module shows the geometry of a scalar volume (dimensions, "
            "spacing, origin and direction in LPS mm, voxel type, value range and memory size) "
            "and how it is displayed.</p>"
            "<p>Adjust window/level with the sliders or the CT presets (abdomen, liver, bone, lung), "
            "choose a colour map and interpolation. <i>Resample</i> creates a new volume "
            "\"&lt;name&gt;_resampled\" with the chosen spacing covering the same region; it runs "
            "in the background and can be cancelled.</p>");
}

void VolumesModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<VolumesLogic>(context->scene());
}

QWidget* VolumesModule::createPanel(QWidget* parent) { return new VolumesPanel(logic_.get(), context_, parent); }

} // namespace hepatica
