#include "LandmarksModule.h"

#include "LandmarksLogic.h"
#include "LandmarksPanel.h"
#include "common/ModuleIcon.h"
#include "common/ViewsAdapter.h"
#include "shell/ModuleContext.h"

namespace hepatica {

LandmarksModule::LandmarksModule() = default;
LandmarksModule::~LandmarksModule() = default;

QIcon LandmarksModule::icon() const { return moduleIcon(QString(), 'L', QColor(200, 80, 60)); }

QString LandmarksModule::helpText() const {
  return tr("<p>The <b>Landmarks</b> module places the named landmarks of a template on a liver surface "
            "(built in: the 11 landmarks of the hepatectomy-correspondence paper and the 11 of the liver "
            "shape-model pipeline; load your own template as JSON).</p>"
            "<p>Choose the model and a template and press <i>New</i>. With <i>Place next</i> on, each click "
            "on the surface in 3D (or in a slice view, snapped to the nearest surface point) places the next "
            "landmark of the table. Select a row to re-place, skip, clear, delete or rename it. "
            "<i>Propose</i> fills the unplaced landmarks from the surface shape (principal axes, extremal "
            "points, concavity); proposals are shown as <i>proposed</i> until you accept or move them. "
            "Every point is stored with its triangle and barycentric coordinates; save as .mrk.json.</p>");
}

void LandmarksModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<LandmarksLogic>(context->scene());
  // Dragged landmarks stay on their surface in every view, whichever module is shown.
  QPointer<LandmarksModule> self(this);
  views::addPointMover(context, [self](MarkupsNode* node, int index, const Vec3& world, const std::string&) {
    return self && self->logic_ && self->logic_->moveDragged(node, index, world);
  });
}

QWidget* LandmarksModule::createPanel(QWidget* parent) {
  auto* panel = new LandmarksPanel(logic_.get(), context_, parent);
  panel_ = panel;
  return panel;
}

void LandmarksModule::exit() {
  if (panel_) panel_->setPlacing(false);
}

} // namespace hepatica
