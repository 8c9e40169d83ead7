#include "ResectionModule.h"

#include "ResectionLogic.h"
#include "ResectionPanel.h"
#include <QPointer>

#include "common/ModuleIcon.h"
#include "common/ViewsAdapter.h"
#include "shell/ModuleContext.h"

namespace hepatica {

ResectionModule::ResectionModule() = default;
ResectionModule::~ResectionModule() = default;

QIcon ResectionModule::icon() const { return moduleIcon(QString(), 'R', QColor(190, 60, 60)); }

QString ResectionModule::helpText() const {
  return tr("<p>The <b>Resection</b> module plans a hepatectomy (docs/resection.md).</p>"
            "<p><b>Paths and segments:</b> choose the liver, the portal and hepatic veins (models or segmentations) "
            "and optionally the tumours, the method (<i>vessel territory</i>: each voxel to its nearest portal "
            "branch within sectors bounded by surfaces following the hepatic veins; <i>planar</i>: Bismuth's "
            "planes) and the grid spacing of a mesh liver, and press <i>Compute paths and segments</i>. The "
            "resection paths LHV, MHV, RHV, LPV, RPV are added as curves and the Couinaud segments I–VIII as one "
            "segmentation; computing again replaces them (undoable).</p>"
            "<p><b>Drawn resection:</b> <i>New curve</i>, then with <i>Draw</i> on click points on the liver in "
            "3D (or in a slice view: snapped onto the surface, with a warning when farther than the tolerance). "
            "The curve between them follows the surface. Drag points in the slice views, select one in the "
            "table to delete it or to move it with the next click; <i>Closed</i> closes the curve. "
            "<i>New plane</i> adds a resection plane whose three points you drag in the slice views; with "
            "<i>Place plane</i> on, a click on the liver puts the plane through that point, parallel to the slice "
            "(in a slice view) or to the screen (in 3D). <i>New surface</i> turns the plane into a bendable "
            "surface: drag its 3 × 3 handles in the slice views or in 3D and the surface follows. Curves loaded "
            "from files can be snapped onto the liver (<i>Snap</i>); they are checked when chosen.</p>"
            "<p><b>Virtual resection:</b> remove checked segments, the side of a plane, of a bendable surface, or "
            "of a smooth surface through chosen curves (the smaller side unless you pick one). The table gives the volumes "
            "per segment and part and the future liver remnant volume (tumours excluded); <i>Save report</i> "
            "writes the JSON of <tt>hepatica-cli resection --json</tt>.</p>");
}

void ResectionModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<ResectionLogic>(context->scene());
  QPointer<ResectionModule> self(this);
  views::addPointMover(context, [self](MarkupsNode* node, int index, const Vec3& world, const std::string& view) {
    return self && self->logic_ && self->logic_->holdHandleOnOwnSurface(node, index, world, view);
  });
}

QWidget* ResectionModule::createPanel(QWidget* parent) {
  auto* panel = new ResectionPanel(logic_.get(), context_, parent);
  panel_ = panel;
  return panel;
}

void ResectionModule::exit() {
  if (panel_) panel_->setDrawing(false);
}

} // namespace hepatica
