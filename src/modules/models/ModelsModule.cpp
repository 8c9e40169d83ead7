#include "ModelsModule.h"

#include "ModelsLogic.h"
#include "ModelsPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

ModelsModule::ModelsModule() = default;
ModelsModule::~ModelsModule() = default;

QIcon ModelsModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/models.svg"), 'M', QColor(170, 80, 50));
}

QString ModelsModule::helpText() const {
  return tr("<p>The <b>Models</b> module controls how surface models (liver, vessels, tumours) "
            "are displayed: colour, opacity, visibility, mesh edges and the outline where the model "
            "cuts the slice views.</p>"
            "<p>Models can be coloured by a point or cell array (distance maps, curvature) with a "
            "colour map and range. The information box gives point and cell counts, bounds, surface "
            "area and, for closed surfaces, the enclosed volume.</p>");
}

void ModelsModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<ModelsLogic>(context->scene());
}

QWidget* ModelsModule::createPanel(QWidget* parent) { return new ModelsPanel(logic_.get(), context_, parent); }

} // namespace hepatica
