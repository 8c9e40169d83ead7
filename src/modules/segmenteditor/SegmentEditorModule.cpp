#include "SegmentEditorModule.h"

#include "SegmentEditorLogic.h"
#include "SegmentEditorPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

SegmentEditorModule::SegmentEditorModule() = default;
SegmentEditorModule::~SegmentEditorModule() = default;

QIcon SegmentEditorModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/segmenteditor.svg"), 'E', QColor(200, 110, 80));
}

QString SegmentEditorModule::helpText() const {
  return tr("<p>The <b>Segment Editor</b> corrects a segmentation by hand on the slice views.</p>"
            "<ul><li><b>Paint</b> / <b>Erase</b>: drag with the left button; the brush is a disc on the "
            "slice (2D) or a ball (3D) of the given diameter in mm.</li>"
            "<li><b>Scissors</b>: drag an outline; the voxels inside (or outside) it are erased or filled on "
            "this slice or through all slices along the view's normal.</li>"
            "<li><b>Islands</b>: click a piece of the segment to remove it, or keep only the largest piece.</li>"
            "<li><b>Re-apply anatomical constraints</b>: after erasing a wrongly included structure (typically the "
            "inferior vena cava) on a few slices, re-runs the inter-slice constraint, hole filling and the largest "
            "component, as in the paper.</li></ul>"
            "<p>Every stroke is one undo step (Ctrl+Z / Ctrl+Shift+Z). The right and middle buttons, the wheel "
            "and shift-move keep navigating.</p>");
}

void SegmentEditorModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<SegmentEditorLogic>(context->scene());
}

QWidget* SegmentEditorModule::createPanel(QWidget* parent) {
  auto* panel = new SegmentEditorPanel(logic_.get(), context_, parent);
  panel_ = panel;
  return panel;
}

void SegmentEditorModule::enter() {
  if (panel_) panel_->activate();
}

void SegmentEditorModule::exit() {
  if (panel_) panel_->deactivate();
}

} // namespace hepatica
