#include "SphereMappingModule.h"

#include "SphereMappingLogic.h"
#include "SphereMappingPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

SphereMappingModule::SphereMappingModule() = default;
SphereMappingModule::~SphereMappingModule() = default;

QIcon SphereMappingModule::icon() const { return moduleIcon(QString(), 'S', QColor(60, 120, 200)); }

QString SphereMappingModule::helpText() const {
  return tr("<p>The <b>Spherical Mapping</b> module registers a source liver onto a target liver through "
            "landmark-aligned spherical conformal maps (FLASH), g = f<sub>2</sub><sup>-1</sup> ∘ f<sub>1</sub>.</p>"
            "<p>Pick both models (closed genus-0 surfaces: prepare them in the Surface module) and their "
            "landmark sets (Landmarks module; matched by label), optionally a subset such as 1,2,3,4,10 and "
            "the landmark weight γ, and press <i>Run</i>. The result: both spheres coloured by angle "
            "distortion, with their landmarks, each in its own 3D view (layout <i>Two 3D views</i>; choose "
            "what the left and right views show, e.g. a sphere and its liver) or beside their livers in one "
            "view; the registered source coloured by its distance to the target; the angle-distortion "
            "histogram and the quality figures.</p>");
}

void SphereMappingModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<SphereMappingLogic>(context->scene());
}

QWidget* SphereMappingModule::createPanel(QWidget* parent) { return new SphereMappingPanel(logic_.get(), context_, parent); }

} // namespace hepatica
